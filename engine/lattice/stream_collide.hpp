// The fused stream-collide sweep, in place (AA pattern of Bailey et al. 2009): the hot loop.
//
// The 19 arrays are updated in place and two sweeps alternate:
//   even sweep  each cell reads its own 19 slots (the populations that streamed in), collides,
//               and writes the results back swapped: f*_q(x) -> slot (qbar, x). Aligned.
//   odd sweep   each cell reads slot (qbar, x - e_q) for every q, collides, and writes
//               f*_q(x) -> slot (q, x + e_q): the same 19 slots it read, so no two cells ever
//               touch one slot and the sweep is race-free. Unaligned.
// Either way a cell update moves 2 x 19 x sizeof(T) bytes with no write-allocate and half the
// memory of a two-grid scheme. Rows are processed as whole SIMD vectors from their 64-byte
// aligned start: no scalar edge cells. Lanes whose fluid bit is clear write zeros, except the
// ghost and padding lanes of a row's first and last vector, which write nothing (masked stores):
// so the slots a ghost cell owns keep what the cells next to it wrote, and the links of the
// x faces that copy from those slots (WallPatch) are applied by the sweep, row by row. Every
// other slot a fluid cell reads from a non-fluid neighbour is rewritten by the boundary pass
// before the sweep.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lattice/collision.hpp"
#include "lattice/d3q19.hpp"
#include "lattice/half.hpp"

namespace settler::lattice {

enum class ForceMode { none, uniform, field };

// A boundary link of an x face applied by the sweep: just before a row, its thread writes
// *src + add into the slot the row's lane of x = 1 (or x = nx) loads for direction q, exactly as
// the boundary pass would have, but with the slot's cache line about to be loaded anyway: the
// pass's strided links cost a line each. The slot is that lane's own in the sweep, and only
// links whose source slot no lane writes during the sweep (its owner is a ghost: bounce-back
// walls, periodic wraps, inlets) qualify, so rows may go in any order on any thread. Per
// interior row (y, z) there are kWallPatches entries: the five directions with e_x = +1 (from
// the x_lo face) in the order of d3q19::kE, then the five with e_x = -1; src == nullptr where
// the row has no such link.
template <class T>
struct WallPatch {
  const T* src = nullptr;
  compute_t<T> add = 0;
};
inline constexpr int kWallPatches = 10;
// Index of direction q among a row's patches, or -1 if e_x(q) = 0.
constexpr int wall_patch_index(int q) {
  int k = 0;
  for (int side = 0; side < 2; ++side)
    for (int p = 1; p < d3q19::kQ; ++p) {
      if (d3q19::kE[p][0] != (side == 0 ? 1 : -1)) continue;
      if (p == q) return k;
      ++k;
    }
  return -1;
}

// T is the storage type (float, double, Fp16s); the arithmetic is in compute_t<T>.
template <class T>
struct StreamCollideArgs {
  std::array<T*, d3q19::kQ> arrays{};
  std::array<std::ptrdiff_t, d3q19::kQ> offset{};
  bool odd = false;                          // which of the two AA sweeps
  const std::uint8_t* fluid_bits = nullptr;  // one bit per padded cell, LSB first
  std::size_t row_stride = 0;
  int nx = 0, ny = 0, nz = 0;
  // kWallPatches per interior row, rows in the order (y - 1) + ny (z - 1); nullptr: none.
  const WallPatch<T>* wall_patches = nullptr;
  CollisionConfig collision;
  ForceMode force_mode = ForceMode::none;
  std::array<compute_t<T>, 3> uniform_force{};
  std::array<const compute_t<T>*, 3> force_field{};  // padded layout, with ForceMode::field
};

template <class T>
void stream_collide(const StreamCollideArgs<T>& args);

// The boundary pass's copy links merged into runs (FluidLattice::merge_copy_runs): dst[j s] =
// src[j s] + add for j < count. Dispatched like the sweep, so the contiguous runs move at the
// target's vector width in the portable build too.
template <class T>
struct CopyRun {
  T* dst;
  const T* src;
  std::ptrdiff_t stride;  // elements between a run's successive links, in dst and in src
  std::size_t count;
  compute_t<T> add;  // 16-bit storage: decoded, added, encoded; a bit copy when zero
};
template <class T>
void copy_runs(const std::vector<CopyRun<T>>& runs);

// The sweep's own conversions of 16-bit storage (half_ops.hpp) over whole arrays, on the
// dispatched target: n a multiple of simd_lanes<S>(). Tests hold them against half.hpp's scalar
// functions on every target.
template <class S>
void encode_populations(const float* in, S* out, std::size_t n);
template <class S>
void decode_populations(const S* in, float* out, std::size_t n);

// Cells per SIMD vector of the sweep on the dispatched target (the compute type's lanes).
template <class T>
std::size_t simd_lanes();

// The kernels are compiled for several SIMD targets (Highway's dynamic dispatch) and the best
// one this CPU supports runs: its name ("AVX3", "AVX2", "SSE4", "SCALAR"; the build's static
// target only in a SETTLER_NATIVE build), and the targets built that this CPU can run (under
// the limit below, if one is set).
std::string simd_target();
std::vector<std::string> simd_targets_built();
// Runs the kernels on the target `name` (lower case, one of simd_targets_built()) or a lesser
// one, never a better one: what SETTLER_SIMD_TARGET asks for (a test of the fallbacks, or a
// node whose widest vectors are slower); "" lifts the limit. Returns "" or why it cannot.
// Call it before the kernels run (it resets Highway's dispatch table), not while they run.
std::string limit_simd_target(const std::string& name);

}  // namespace settler::lattice
