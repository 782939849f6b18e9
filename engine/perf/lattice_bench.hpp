// `settler bench lattice`: speed of the fluid sweep against the memory-bandwidth ceiling
// measured in the same run, on the same arrays.
//
// The compute limit: the same sweep on a lattice small enough to stay in cache (kComputeShape:
// 254 x 16 x 16 cells, rows of 256 with the ghosts; 1.25 MB of populations per thread in 16
// bits, 2.5 MB in float, in L2 and L3), timed in the same rounds: what the kernel does per
// second when memory is not the limit, so a fraction of it says how close to compute-bound the
// big lattice is. Rows are long on purpose: with short rows (62 x 12 x 12) the per-row set-up
// of 38 pointers, not the arithmetic, limited the rate (390 against 790 MLUPS in float).
//
// Bandwidth on the 2-core machine swings between levels over minutes, so kernel and ceiling
// runs alternate and medians are reported: a fraction computed from numbers taken minutes
// apart would measure the machine, not the kernel.
#pragma once

#include <string>
#include <vector>

#include "lattice/collision.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::perf {

struct LatticeBenchOptions {
  int size = 200;  // cube edge, cells
  lattice::CollisionKind collision = lattice::CollisionKind::mrt;
  lattice::Precision precision = lattice::Precision::double_;
  int threads = 0;       // 0: OpenMP default
  int repeats = 7;       // alternating kernel / ceiling rounds
  double seconds = 0.6;  // target duration of each timed round
};

inline constexpr lattice::GridShape kComputeShape{254, 16, 16};

struct LatticeBenchReport {
  LatticeBenchOptions options;
  int threads = 0;
  std::string simd_target;
  std::size_t simd_lanes = 0;
  double cells = 0;
  double bytes_per_cell_update = 0;        // assumed by the model: 2 x 19 x sizeof(T)
  double memory_bytes_per_cell = 0;        // held per interior cell
  double sweep_mlups = 0, step_mlups = 0;  // medians
  double inplace19_gbs = 0;                // median ceiling
  double fraction_of_inplace = 0;
  double compute_mlups = 0;  // median sweep on kComputeShape (in cache)
  std::vector<double> sweep_samples, step_samples, inplace_samples, compute_samples;
  std::string to_json() const;
  std::string to_text() const;
};

LatticeBenchReport run_lattice_bench(const LatticeBenchOptions& options);

}  // namespace settler::perf
