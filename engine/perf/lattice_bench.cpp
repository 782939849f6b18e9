// The lattice benchmark (see lattice_bench.hpp).
#include "perf/lattice_bench.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "lattice/stream_collide.hpp"
#include "perf/bandwidth.hpp"

namespace settler::perf {

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <class T>
void bench(const LatticeBenchOptions& o, LatticeBenchReport& r) {
  lattice::FluidConfig cfg;
  cfg.shape = {o.size, o.size, o.size};
  cfg.collision.kind = o.collision;
  cfg.collision.tau = 0.6;
  lattice::FluidLattice<T> lat(cfg);
  const auto flow = [](int n) {
    const double k = 2 * M_PI / n;
    return [k](int x, int y, int z) {
      return std::array<double, 4>{0.0, 0.02 * std::sin(k * y) * std::cos(k * z),
                                   0.02 * std::sin(k * z) * std::cos(k * x),
                                   0.02 * std::sin(k * x) * std::cos(k * y)};
    };
  };
  lat.initialize(flow(o.size));
  lattice::FluidConfig small_cfg = cfg;
  small_cfg.shape = kComputeShape;
  lattice::FluidLattice<T> small(small_cfg);
  small.initialize(flow(small_cfg.shape.ny));
  const double small_cells = double(small_cfg.shape.cells());
  r.cells = double(cfg.shape.cells());
  r.bytes_per_cell_update = double(lattice::FluidLattice<T>::kBytesPerUpdate);
  r.memory_bytes_per_cell = lat.bytes_per_cell();
  r.simd_lanes = lattice::simd_lanes<T>();

  // Calibrate the number of steps per round from a short warm-up.
  for (int s = 0; s < 2; ++s) lat.step();
  auto t0 = Clock::now();
  lat.step();
  const double one = std::max(since(t0), 1e-6);
  const int steps = std::max(3, static_cast<int>(o.seconds / one));
  for (int s = 0; s < 20; ++s) small.collide_stream();
  t0 = Clock::now();
  for (int s = 0; s < 20; ++s) small.collide_stream();
  const int small_steps =
      std::max(20, static_cast<int>(o.seconds / 2 / std::max(since(t0) / 20, 1e-7)));

  for (int rep = 0; rep < o.repeats; ++rep) {
    double t_bound = 0, t_sweep = 0;
    for (int s = 0; s < steps; ++s) {
      t0 = Clock::now();
      lat.apply_domain_boundaries();
      const auto t1 = Clock::now();
      lat.collide_stream();
      t_sweep += since(t1);
      t_bound += std::chrono::duration<double>(t1 - t0).count();
    }
    r.sweep_samples.push_back(r.cells * steps / t_sweep * 1e-6);
    r.step_samples.push_back(r.cells * steps / (t_sweep + t_bound) * 1e-6);

    // The ceiling runs on the sweep's own arrays. It overwrites the flow with bounded values
    // (a -> a/2 + 1e-3), which is harmless: the sweep's speed does not depend on the data.
    // The ceiling is the better of the pass with and without prefetching.
    double best = 0;
    for (bool prefetch : {false, true}) {
      double bytes = 0;
      t0 = Clock::now();
      for (int s = 0; s < steps; ++s)
        bytes += prefetch ? inplace19_pass<T, true>(lat.arrays(), lat.layout())
                          : inplace19_pass<T, false>(lat.arrays(), lat.layout());
      best = std::max(best, bytes / since(t0) * 1e-9);
    }
    r.inplace_samples.push_back(best);

    t0 = Clock::now();
    for (int s = 0; s < small_steps; ++s) small.collide_stream();
    r.compute_samples.push_back(small_cells * small_steps / since(t0) * 1e-6);
  }
  if (!lat.check_health(1.0).ok) throw std::runtime_error("benchmark lattice went unstable");
}

}  // namespace

LatticeBenchReport run_lattice_bench(const LatticeBenchOptions& o) {
  if (o.size < 8 || o.size > 1024)
    throw std::invalid_argument(fmt::format("--size {} must be within 8..1024", o.size));
  if (o.repeats < 1 || o.repeats > 1000)
    throw std::invalid_argument(fmt::format("--repeat {} must be within 1..1000", o.repeats));
  if (o.threads < 0) throw std::invalid_argument("--threads must be positive");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  LatticeBenchReport r;
  r.options = o;
  r.threads = omp_get_max_threads();
  r.simd_target = lattice::simd_target();
  lattice::with_storage_type(o.precision, [&](auto storage) { bench<decltype(storage)>(o, r); });
  r.sweep_mlups = median(r.sweep_samples);
  r.step_mlups = median(r.step_samples);
  r.inplace19_gbs = median(r.inplace_samples);
  r.compute_mlups = median(r.compute_samples);
  r.fraction_of_inplace = r.sweep_mlups * 1e6 * r.bytes_per_cell_update / (r.inplace19_gbs * 1e9);
  return r;
}

std::string LatticeBenchReport::to_json() const {
  nlohmann::json j;
  j["size"] = options.size;
  j["collision"] = name_of(options.collision);
  j["precision"] = name_of(options.precision);
  j["threads"] = threads;
  j["simd"] = {{"target", simd_target}, {"lanes", simd_lanes}};
  j["cells"] = cells;
  j["bytes_per_cell_update"] = bytes_per_cell_update;
  j["memory_bytes_per_cell"] = memory_bytes_per_cell;
  j["mlups"] = {{"sweep", sweep_mlups}, {"step", step_mlups}};
  j["bandwidth_gbs"] = inplace19_gbs;
  j["fraction_of_ceiling"] = fraction_of_inplace;
  j["compute_mlups"] = compute_mlups;
  j["compute_cells"] = {kComputeShape.nx, kComputeShape.ny, kComputeShape.nz};
  j["samples"] = {{"sweep_mlups", sweep_samples},
                  {"step_mlups", step_samples},
                  {"ceiling_gbs", inplace_samples},
                  {"compute_mlups", compute_samples}};
  return j.dump(2);
}

std::string LatticeBenchReport::to_text() const {
  return fmt::format(
      "lattice {}^3, {} {}, {} threads, SIMD {} x{}\n"
      "  sweep           {:8.1f} MLUPS   (whole step with boundaries {:.1f} MLUPS)\n"
      "  ceiling         {:8.1f} GB/s (19 arrays updated in place, kernel layout, same run)\n"
      "  model           {:8.0f} B per cell update -> sweep moves {:.1f} GB/s\n"
      "  fraction        {:8.3f} of the ceiling\n"
      "  compute limit   {:8.1f} MLUPS   (the same sweep on {} x {} x {} cells, in cache; the step "
      "is at {:.2f} "
      "of it)\n"
      "  memory          {:8.1f} B per cell held\n"
      "  (medians of {} alternating rounds)\n",
      options.size, name_of(options.collision), name_of(options.precision), threads, simd_target,
      simd_lanes, sweep_mlups, step_mlups, inplace19_gbs, bytes_per_cell_update,
      sweep_mlups * bytes_per_cell_update * 1e-3, fraction_of_inplace, compute_mlups,
      kComputeShape.nx, kComputeShape.ny, kComputeShape.nz, step_mlups / compute_mlups,
      memory_bytes_per_cell, sweep_samples.size());
}

}  // namespace settler::perf
