// The coupled-step benchmark (see coupled_bench.hpp).
#include "perf/coupled_bench.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "scene/simulation.hpp"
#include "scene/two_disk.hpp"
#include "scene/two_disk_knobs.hpp"

namespace settler::perf {

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class T>
void bench(const CoupledBenchOptions& o, CoupledBenchReport& r) {
  // The thin pair of Fig 12 as a campaign builds it, assembled by scene::Simulation: what is
  // timed is the step production runs, with every effect the scene calls for.
  scene::TwoDiskParameters p;
  p.deq = o.deq;
  p.fidelity.precision = o.precision;
  scene::resolve_low_viscosity(p);
  scene::Simulation<T> sim(scene::two_disk_scene(p));
  auto& fluid = sim.fluid();
  r.shape = fluid.config().shape;
  const auto coupled = [&] { sim.step(); };
  // The fluid's own step: the walls' pass and the sweep, as the walls and collide_stream effects
  // run them.
  const auto fluid_only = [&] {
    fluid.apply_domain_boundaries();
    fluid.collide_stream();
  };
  for (int s = 0; s < 3; ++s) coupled();  // warm-up, bodies in place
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
    fl_pass.push_back(time_ms(fluid_only));
    fluid.set_walls_in_sweep(true);
    fl.push_back(time_ms(fluid_only));
    cp.push_back(time_ms(coupled));
  }
  r.sweep_only_ms = median(sw);
  r.fluid_step_pass_ms = median(fl_pass);
  r.links_in_sweep = fluid.links_in_sweep();
  r.fluid_step_ms = median(fl);
  r.coupled_step_ms = median(cp);
  r.ratio = r.coupled_step_ms / r.fluid_step_ms;
  r.effects = sim.loop().timings();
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
