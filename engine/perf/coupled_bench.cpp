// The coupled-step benchmark (see coupled_bench.hpp).
#include "perf/coupled_bench.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include <fmt/format.h>

#include "lattice/stream_collide.hpp"
#include "scene/effects.hpp"

namespace settler::perf {

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class T>
void bench(const CoupledBenchOptions& o, CoupledBenchReport& r) {
  const double deq = o.deq;
  lattice::FluidConfig cfg;
  cfg.shape = {int(std::lround(9.4 * deq)), int(std::lround(37.6 * deq)),
               int(std::lround(9.4 * deq))};
  cfg.collision.kind = lattice::CollisionKind::mrt;
  cfg.collision.tau = 0.52;
  for (int f : {lattice::x_lo, lattice::x_hi, lattice::z_lo, lattice::z_hi})
    cfg.boundaries.faces[f].kind = lattice::FaceKind::wall;
  r.shape = cfg.shape;
  lattice::FluidLattice<T> fluid(cfg);
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });

  // Two AR = 0.1 disks of the paper's set-up, axes 60 degrees from y towards z.
  const double ar = 0.1, dc = deq * std::cbrt(2.0 / (3.0 * ar)), lc = ar * dc;
  const double theta0 = 60.0 * std::numbers::pi / 180.0;
  const double lx = cfg.shape.nx, ly = cfg.shape.ny, lz = cfg.shape.nz;
  std::vector<body::RigidBody> bodies;
  for (double y : {ly - 6.27 * deq, ly - 6.27 * deq - 2.82 * deq}) {
    body::Pose p;
    p.position = body::Vec3(0.5 * lx, y, 0.5 * lz);
    p.orientation =
        body::Quat(Eigen::AngleAxisd(theta0 - 0.5 * std::numbers::pi, body::Vec3::UnitX()));
    bodies.emplace_back(std::make_shared<body::Cylinder>(dc, lc), 1.2, p);
  }
  const double g = 2e-4;  // disks start moving at once, so every step updates the geometry

  scene::StepLoop<T> fluid_only(fluid, bodies);
  fluid_only.add(scene::make_walls<T>());
  fluid_only.add(scene::make_collide_stream<T>());
  scene::StepLoop<T> coupled(fluid, bodies);
  coupled.add(scene::make_bounce_back<T>(fluid, coupling::Interpolation::quadratic,
                                         coupling::MomentumExchange::galilean));
  coupled.add(scene::make_walls<T>());
  coupled.add(scene::make_collide_stream<T>());
  coupled.add(scene::make_gravity_buoyancy<T>(body::Vec3(0, -g, 0), 1.0));
  coupled.add(scene::make_integrate_bodies<T>(false));

  for (int s = 0; s < 3; ++s) coupled.step();  // warm-up, bodies in place
  std::vector<double> fl, fl_pass, cp, sw;
  const auto time_ms = [&](auto&& one_step) {
    const auto t0 = Clock::now();
    for (int s = 0; s < o.steps; ++s) one_step();
    return std::chrono::duration<double>(Clock::now() - t0).count() / o.steps * 1e3;
  };
  for (int rep = 0; rep < o.repeats; ++rep) {
    // The sweep alone on the same box, with no wall work at all (neither the pass nor the
    // sweep's patches): the floor of the fluid step. Then the fluid-only step with the x walls
    // in the boundary pass (as before issue 16) and in the sweep, and the coupled step.
    fluid.set_walls_in_sweep(false);
    sw.push_back(time_ms([&] { fluid.collide_stream(); }));
    fl_pass.push_back(time_ms([&] { fluid_only.step(); }));
    fluid.set_walls_in_sweep(true);
    fl.push_back(time_ms([&] { fluid_only.step(); }));
    cp.push_back(time_ms([&] { coupled.step(); }));
  }
  r.sweep_only_ms = median(sw);
  r.fluid_step_pass_ms = median(fl_pass);
  r.links_in_sweep = fluid.links_in_sweep();
  r.fluid_step_ms = median(fl);
  r.coupled_step_ms = median(cp);
  r.ratio = r.coupled_step_ms / r.fluid_step_ms;
  r.effects = coupled.timings();
  const auto h = fluid.check_health(0.3);
  if (!h.ok) throw std::runtime_error("coupled benchmark went unstable: " + h.message());
}

}  // namespace

CoupledBenchReport run_coupled_bench(const CoupledBenchOptions& o) {
  if (!(o.deq >= 6 && o.deq <= 32))
    throw std::invalid_argument(fmt::format("--deq {} must be within 6..32", o.deq));
  if (o.repeats < 1 || o.steps < 1)
    throw std::invalid_argument("--repeat and --steps must be >= 1");
  if (o.threads < 0) throw std::invalid_argument("--threads must be positive");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  CoupledBenchReport r;
  r.options = o;
  r.threads = omp_get_max_threads();
  lattice::with_storage_type(o.precision, [&](auto storage) { bench<decltype(storage)>(o, r); });
  return r;
}

std::string CoupledBenchReport::to_json() const {
  nlohmann::json j;
  j["deq"] = options.deq;
  j["precision"] = name_of(options.precision);
  j["threads"] = threads;
  j["simd"] = {{"target", lattice::simd_target()}};
  j["cells"] = {shape.nx, shape.ny, shape.nz};
  j["sweep_only_ms"] = sweep_only_ms;
  j["fluid_step_ms"] = fluid_step_ms;
  j["fluid_over_sweep"] = fluid_step_ms / sweep_only_ms;
  j["fluid_step_pass_ms"] = fluid_step_pass_ms;
  j["walls_factor"] = fluid_step_pass_ms / fluid_step_ms;
  j["links_in_sweep"] = links_in_sweep;
  j["bodies_ms"] = coupled_step_ms - fluid_step_ms;
  j["coupled_step_ms"] = coupled_step_ms;
  j["ratio"] = ratio;
  for (const auto& e : effects) j["effects"][e.name] = e.seconds;
  return j.dump(2);
}

std::string CoupledBenchReport::to_text() const {
  std::string s = fmt::format(
      "paper set-up at d_eq = {}: {} x {} x {} cells, two AR 0.1 disks, {} {} threads, {}\n"
      "  sweep alone       {:8.2f} ms   (no wall work)\n"
      "  fluid-only step   {:8.2f} ms   ({:.3f} x the sweep: x walls in the sweep, {} links)\n"
      "  the same, x walls in the pass {:8.2f} ms ({:.3f} x)\n"
      "  coupled step      {:8.2f} ms   (the disks' own work {:.2f} ms)\n  ratio             "
      "{:8.3f}\n"
      "  seconds per effect over the coupled rounds:\n",
      options.deq, shape.nx, shape.ny, shape.nz, name_of(options.precision), threads,
      lattice::simd_target(), sweep_only_ms, fluid_step_ms, fluid_step_ms / sweep_only_ms,
      links_in_sweep, fluid_step_pass_ms, fluid_step_pass_ms / sweep_only_ms, coupled_step_ms,
      coupled_step_ms - fluid_step_ms, ratio);
  for (const auto& e : effects) s += fmt::format("    {:<18} {:8.3f}\n", e.name, e.seconds);
  return s;
}

}  // namespace settler::perf
