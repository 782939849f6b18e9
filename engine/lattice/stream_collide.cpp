// The two AA sweeps for every operator, force mode and precision (see stream_collide.hpp),
// compiled for each Highway target of the build and chosen at run time: hwy/foreach_target.h
// includes this file once per target (HWY_TARGET_INCLUDE), the part between
// HWY_BEFORE_NAMESPACE and HWY_AFTER_NAMESPACE is that target's code, and the HWY_ONCE part
// holds the dispatch.
#include "lattice/stream_collide.hpp"

#include <omp.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "lattice/stream_collide.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include "lattice/collision_ops.hpp"
#include "lattice/collision_rr.hpp"
#include "lattice/half_ops.hpp"
#include "lattice/unroll.hpp"

HWY_BEFORE_NAMESPACE();
namespace settler::lattice::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

namespace {

// Fluid bits of the vector of cells starting at i (i is a multiple of the lane count).
template <class D>
HWY_INLINE auto fluid_mask(D d, const std::uint8_t* bits, std::size_t i) {
  if constexpr (hn::MaxLanes(D()) >= 8) {
    return hn::LoadMaskBits(d, bits + i / 8);
  } else {
    const std::uint8_t b[8] = {static_cast<std::uint8_t>(bits[i / 8] >> (i % 8))};
    return hn::LoadMaskBits(d, b);
  }
}

// Software prefetch distance in cache lines (0: none; CMake option SETTLER_PREFETCH_LINES).
// With ~400 instructions per vector iteration the out-of-order window covers about one
// iteration, and the hardware prefetchers do not keep 19 read streams per core far enough
// ahead: prefetching raised the sweep by ~45 % here (docs/PERFORMANCE.md).
#ifndef SETTLER_PREFETCH_LINES
#define SETTLER_PREFETCH_LINES 4
#endif
constexpr std::size_t kPrefetchLines = SETTLER_PREFETCH_LINES;
// Rows ahead whose wall patches' sources are prefetched (see the sweep).
#ifndef SETTLER_PATCH_ROWS_AHEAD
#define SETTLER_PATCH_ROWS_AHEAD 1
#endif
constexpr std::size_t kPatchRowsAhead = SETTLER_PATCH_ROWS_AHEAD;

// A wall patch applied: the link's destination, the slot the row's lane of x = 1 (x = nx) is
// about to load, gets what the boundary pass would have written (the same arithmetic: a bit
// copy, or decoded, added and encoded for 16-bit storage). The slot is that lane's own in this
// sweep and the source is owned by a ghost, so the row's thread writes it race-free just before
// the row, with its line about to be loaded anyway.
template <class T>
HWY_INLINE void apply_patch(const WallPatch<T>& p, T* HWY_RESTRICT dst) {
  if constexpr (is_half_v<T>)
    *dst = p.add == 0 ? *p.src : T(float(*p.src) + p.add);
  else
    *dst = *p.src + p.add;
}

template <class T, bool kOdd, CollisionKind kKind, ForceMode kForce, class Coef>
void sweep(const StreamCollideArgs<T>& a, const Coef& coef) {
  using DT = hn::ScalableTag<compute_t<T>>;
  const DT d;
  using Vec = hn::Vec<DT>;
  const std::size_t N = hn::Lanes(d);
  const std::size_t sx = a.row_stride;
  const std::size_t sy = static_cast<std::size_t>(a.ny) + 2;
  const int ny = a.ny, nz = a.nz;
  const auto nx = static_cast<std::size_t>(a.nx);
  const std::size_t rows = static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  // The vectors that hold interior cells: from the one of x = 1 to the one of x = nx. Their
  // ghost and padding lanes (x = 0, x > nx) do not store; vectors of padding alone are skipped.
  const std::size_t x_first = 1 / N * N, x_last = nx / N * N;
  const std::size_t lo_lane = 1 - x_first, hi_lane = nx - x_last;
  const auto first_lanes = simd::lane_range<T>(d, lo_lane, x_first == x_last ? hi_lane + 1 : N);
  const auto last_lanes = simd::lane_range<T>(d, 0, hi_lane + 1);
  constexpr bool kHasForce = kForce != ForceMode::none;
  simd::Force<DT> F{hn::Zero(d), hn::Zero(d), hn::Zero(d)};
  if constexpr (kForce == ForceMode::uniform) {
    F.x = hn::Set(d, a.uniform_force[0]);
    F.y = hn::Set(d, a.uniform_force[1]);
    F.z = hn::Set(d, a.uniform_force[2]);
  }

  // Where row r (0-based, y fastest) starts, and its wall patches.
  const auto row_start = [&](std::size_t r) {
    return sx *
           (r % static_cast<std::size_t>(ny) + 1 + sy * (r / static_cast<std::size_t>(ny) + 1));
  };
  const auto patches_of = [&](std::size_t r) { return a.wall_patches + kWallPatches * r; };
  // A row's patches go into the slots its lanes of x = 1 and x = nx load: the read pointer of
  // direction q (as below) at that x.
  const auto apply_patches = [&](std::size_t r) {
    const WallPatch<T>* p = patches_of(r);
    const std::size_t start = row_start(r);
    static_for<d3q19::kQ>([&]<int q>() {
      constexpr int ex = d3q19::kE[q][0];
      if constexpr (ex != 0) {
        const WallPatch<T>& w = p[wall_patch_index(q)];
        T* base = kOdd ? a.arrays[d3q19::opposite(q)] + (start - a.offset[q]) : a.arrays[q] + start;
        if (w.src != nullptr) apply_patch(w, base + (ex > 0 ? 1 : nx));
      }
    });
  };

  // Each thread sweeps a contiguous block of rows and writes a row's wall patches just before
  // it. Their sources lie up to a plane away, long out of cache: they are prefetched a row
  // ahead, without which the patches cost the float sweep 15-70 % at d_eq 16 (writing the patches
  // a row ahead, or prefetching further, measured worse; docs/PERFORMANCE.md).
#pragma omp parallel
  {
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t begin = rows * t / threads, end = rows * (t + 1) / threads;
    const bool patched = a.wall_patches != nullptr;
    for (std::size_t r = begin; r < end; ++r) {
      const std::size_t row = row_start(r);
      if (patched) {
        if (r + kPatchRowsAhead < end)
          for (int k = 0; k < kWallPatches; ++k)
            hwy::Prefetch(patches_of(r + kPatchRowsAhead)[k].src);
        apply_patches(r);
      }
      // Row base pointers of the slot each direction is read from and written to.
      T* HWY_RESTRICT rd[d3q19::kQ];
      T* HWY_RESTRICT wr[d3q19::kQ];
      static_for<d3q19::kQ>([&]<int q>() {
        constexpr int qb = d3q19::opposite(q);
        if constexpr (kOdd) {
          rd[q] = a.arrays[qb] + (row - a.offset[q]);
          wr[q] = a.arrays[q] + (row + a.offset[q]);
        } else {
          rd[q] = a.arrays[q] + row;
          wr[q] = a.arrays[qb] + row;
        }
      });
      for (std::size_t x = x_first; x <= x_last; x += N) {
        Vec f[d3q19::kQ];
        static_for<d3q19::kQ>([&]<int q>() {
          f[q] = simd::load<T, !kOdd>(d, rd[q] + x);
          if constexpr (kPrefetchLines > 0)
            hwy::Prefetch(rd[q] + x + kPrefetchLines * 64 / sizeof(T));
        });
        const bool edge = x == x_first || x == x_last;
        const auto fluid = fluid_mask(d, a.fluid_bits, row + x);
        simd::Force<DT> Fc = F;
        if constexpr (kForce == ForceMode::field) {
          Fc.x = hn::Load(d, a.force_field[0] + row + x);
          Fc.y = hn::Load(d, a.force_field[1] + row + x);
          Fc.z = hn::Load(d, a.force_field[2] + row + x);
        }
        if constexpr (kKind == CollisionKind::mrt)
          simd::collide_mrt<kHasForce>(d, f, coef, Fc);
        else if constexpr (kKind == CollisionKind::rr)
          simd::collide_rr<kHasForce>(d, f, coef, Fc);
        else
          simd::collide_trt<kHasForce>(d, f, coef, Fc);
        if (edge) {
          const auto lanes = x == x_first ? first_lanes : last_lanes;
          static_for<d3q19::kQ>([&]<int q>() {
            simd::store_lanes<T>(d, hn::IfThenElseZero(fluid, f[q]), lanes, wr[q] + x);
          });
        } else {
          static_for<d3q19::kQ>([&]<int q>() {
            simd::store<T, !kOdd>(d, hn::IfThenElseZero(fluid, f[q]), wr[q] + x);
          });
        }
      }
    }
  }
}

template <class T, bool kOdd, CollisionKind kKind, class Coef>
void dispatch_force(const StreamCollideArgs<T>& a, const Coef& coef) {
  switch (a.force_mode) {
    case ForceMode::none:
      return sweep<T, kOdd, kKind, ForceMode::none>(a, coef);
    case ForceMode::uniform:
      return sweep<T, kOdd, kKind, ForceMode::uniform>(a, coef);
    case ForceMode::field:
      return sweep<T, kOdd, kKind, ForceMode::field>(a, coef);
  }
}

template <class T, CollisionKind kKind, class Coef>
void dispatch_parity(const StreamCollideArgs<T>& a, const Coef& coef) {
  if (a.odd)
    dispatch_force<T, true, kKind>(a, coef);
  else
    dispatch_force<T, false, kKind>(a, coef);
}

}  // namespace

template <class T>
void stream_collide_any(const StreamCollideArgs<T>& a) {
  using C = compute_t<T>;
  const CollisionConfig& c = a.collision;
  switch (c.kind) {
    case CollisionKind::bgk: {
      const double w = 1.0 / c.tau;
      return dispatch_parity<T, CollisionKind::bgk>(a, simd::make_trt_coef<C>(w, w));
    }
    case CollisionKind::trt: {
      const TrtRates r = trt_rates(c);
      return dispatch_parity<T, CollisionKind::trt>(a, simd::make_trt_coef<C>(r.plus, r.minus));
    }
    case CollisionKind::mrt:
      return dispatch_parity<T, CollisionKind::mrt>(
          a, simd::make_mrt_coef<C>(effective_mrt_rates(c), c.tau));
    case CollisionKind::rr:
      return dispatch_parity<T, CollisionKind::rr>(a, simd::make_rr_coef<C>(c.tau, c.mrt.s_e));
  }
}

template <class T>
void copy_runs_any(const std::vector<CopyRun<T>>& runs) {
  const std::size_t n = runs.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const CopyRun<T>& r = runs[k];
    T* __restrict dst = r.dst;
    const T* __restrict src = r.src;
    const auto add = r.add;
    if constexpr (is_half_v<T>) {
      // Most links add nothing (bounce-back at rest, periodic wraps): a copy of the codes.
      if (add == 0 && r.stride == 1)
        std::copy(src, src + r.count, dst);
      else if (add == 0)
        for (std::size_t j = 0; j < r.count; ++j) {
          const auto at = static_cast<std::ptrdiff_t>(j) * r.stride;
          dst[at] = src[at];
        }
      else
        for (std::size_t j = 0; j < r.count; ++j) {
          const auto at = static_cast<std::ptrdiff_t>(j) * r.stride;
          dst[at] = T(float(src[at]) + add);
        }
    } else if (r.stride == 1)
      for (std::size_t j = 0; j < r.count; ++j) dst[j] = src[j] + add;
    else
      for (std::size_t j = 0; j < r.count; ++j) {
        const auto at = static_cast<std::ptrdiff_t>(j) * r.stride;
        dst[at] = src[at] + add;
      }
  }
}

template <class S>
void encode_any(const float* in, S* out, std::size_t n) {
  const hn::ScalableTag<float> d;
  for (std::size_t i = 0; i < n; i += hn::Lanes(d))
    simd::store<S, false>(d, hn::LoadU(d, in + i), out + i);
}
template <class S>
void decode_any(const S* in, float* out, std::size_t n) {
  const hn::ScalableTag<float> d;
  for (std::size_t i = 0; i < n; i += hn::Lanes(d))
    hn::StoreU(simd::load<S, false>(d, in + i), d, out + i);
}

// What the dispatch table holds: plain functions, one per precision.
void EncodeFp16s(const float* in, Fp16s* out, std::size_t n) {
  encode_any(in, out, n);
}
void DecodeFp16s(const Fp16s* in, float* out, std::size_t n) {
  decode_any(in, out, n);
}
void CopyRunsFloat(const std::vector<CopyRun<float>>& r) {
  copy_runs_any(r);
}
void CopyRunsDouble(const std::vector<CopyRun<double>>& r) {
  copy_runs_any(r);
}
void StreamCollideFloat(const StreamCollideArgs<float>& a) {
  stream_collide_any(a);
}
void StreamCollideDouble(const StreamCollideArgs<double>& a) {
  stream_collide_any(a);
}
void StreamCollideFp16s(const StreamCollideArgs<Fp16s>& a) {
  stream_collide_any(a);
}
void CopyRunsFp16s(const std::vector<CopyRun<Fp16s>>& r) {
  copy_runs_any(r);
}
std::size_t LanesFloat() {
  return hn::Lanes(hn::ScalableTag<float>());
}
std::size_t LanesDouble() {
  return hn::Lanes(hn::ScalableTag<double>());
}
const char* TargetName() {
  return hwy::TargetName(HWY_TARGET);
}

}  // namespace settler::lattice::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace settler::lattice {

HWY_EXPORT(StreamCollideFloat);
HWY_EXPORT(CopyRunsFloat);
HWY_EXPORT(CopyRunsDouble);
HWY_EXPORT(StreamCollideDouble);
HWY_EXPORT(LanesFloat);
HWY_EXPORT(LanesDouble);
HWY_EXPORT(StreamCollideFp16s);
HWY_EXPORT(CopyRunsFp16s);
HWY_EXPORT(EncodeFp16s);
HWY_EXPORT(DecodeFp16s);

template <class S>
void encode_populations(const float* in, S* out, std::size_t n) {
  static_assert(std::is_same_v<S, Fp16s>);
  HWY_DYNAMIC_DISPATCH(EncodeFp16s)(in, out, n);
}
template <class S>
void decode_populations(const S* in, float* out, std::size_t n) {
  static_assert(std::is_same_v<S, Fp16s>);
  HWY_DYNAMIC_DISPATCH(DecodeFp16s)(in, out, n);
}
template void encode_populations<Fp16s>(const float*, Fp16s*, std::size_t);
template void decode_populations<Fp16s>(const Fp16s*, float*, std::size_t);
HWY_EXPORT(TargetName);

template <class T>
void stream_collide(const StreamCollideArgs<T>& a) {
  if constexpr (std::is_same_v<T, float>)
    HWY_DYNAMIC_DISPATCH(StreamCollideFloat)(a);
  else if constexpr (std::is_same_v<T, double>)
    HWY_DYNAMIC_DISPATCH(StreamCollideDouble)(a);
  else
    HWY_DYNAMIC_DISPATCH(StreamCollideFp16s)(a);
}

template <class T>
void copy_runs(const std::vector<CopyRun<T>>& runs) {
  if constexpr (std::is_same_v<T, float>)
    HWY_DYNAMIC_DISPATCH(CopyRunsFloat)(runs);
  else if constexpr (std::is_same_v<T, double>)
    HWY_DYNAMIC_DISPATCH(CopyRunsDouble)(runs);
  else
    HWY_DYNAMIC_DISPATCH(CopyRunsFp16s)(runs);
}

template <class T>
std::size_t simd_lanes() {
  if constexpr (std::is_same_v<compute_t<T>, float>)
    return HWY_DYNAMIC_DISPATCH(LanesFloat)();
  else
    return HWY_DYNAMIC_DISPATCH(LanesDouble)();
}

std::string simd_target() {
  return HWY_DYNAMIC_DISPATCH(TargetName)();
}

namespace {

// The targets of this build the CPU runs, under DisableTargets' limit, best first. Highway
// 1.0.3's SupportedTargets() also resets the dispatch choice to what the CPU alone supports,
// dropping a limit, so the choice is set again from the limited set after every call.
std::vector<std::int64_t> runnable_targets() {
  const std::int64_t supported = hwy::SupportedTargets();
  hwy::GetChosenTarget().Update(supported);
  std::vector<std::int64_t> out;
  for (std::int64_t t = supported & HWY_TARGETS; t != 0; t &= t - 1) out.push_back(t & ~(t - 1));
  return out;
}

std::string lower_case(std::string s) {
  for (auto& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

}  // namespace

std::vector<std::string> simd_targets_built() {
  std::vector<std::string> names;
  for (const auto t : runnable_targets()) names.push_back(hwy::TargetName(t));
  return names;
}

std::string limit_simd_target(const std::string& name) {
  hwy::DisableTargets(0);  // back to every target this CPU runs
  const auto all = runnable_targets();
  if (name.empty()) return "";
  std::int64_t chosen = 0;
  std::string known;
  for (const auto t : all) {
    const std::string n = lower_case(hwy::TargetName(t));
    known += (known.empty() ? "" : ", ") + n;
    if (n == name) chosen = t;
  }
  if (chosen == 0)
    return "'" + name + "' is not a SIMD target of this build that this CPU runs (" + known + ")";
  // Targets are bits, better ones lower: disable every bit below the chosen one.
  hwy::DisableTargets(chosen - 1);
  runnable_targets();
  return "";
}

template void stream_collide<float>(const StreamCollideArgs<float>&);
template void stream_collide<double>(const StreamCollideArgs<double>&);
template void copy_runs<float>(const std::vector<CopyRun<float>>&);
template void copy_runs<double>(const std::vector<CopyRun<double>>&);
template std::size_t simd_lanes<float>();
template std::size_t simd_lanes<double>();
template void stream_collide<Fp16s>(const StreamCollideArgs<Fp16s>&);
template void copy_runs<Fp16s>(const std::vector<CopyRun<Fp16s>>&);
template std::size_t simd_lanes<Fp16s>();

}  // namespace settler::lattice
#endif  // HWY_ONCE
