// Bandwidth ceiling passes (see bandwidth.hpp), vectorised like the sweep and dispatched to the
// same Highway target (hwy/foreach_target.h includes this file once per target).
#include "perf/bandwidth.hpp"

#include <cstdint>
#include <type_traits>
#include <utility>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "perf/bandwidth.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include "lattice/unroll.hpp"

HWY_BEFORE_NAMESPACE();
namespace settler::perf::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using lattice::d3q19::kQ;
// The sweep's own unrolling, so the ceiling is not handicapped by loop overhead.
using lattice::HWY_NAMESPACE::static_for;

template <class T, bool kPrefetch>
double pass(const std::array<T*, kQ>& a, const lattice::Layout& L) {
  using DT = hn::ScalableTag<T>;
  const DT d;
  const std::size_t N = hn::Lanes(d), sx = L.row_stride();
  const std::size_t sy = static_cast<std::size_t>(L.shape().ny) + 2;
  const int ny = L.shape().ny, nz = L.shape().nz;
  // a <- a c + b has the fixed point b / (1 - c): values stay bounded over any number of passes
  // (16-bit storage: the codes as integers, a <- a / 2 + 1).
  const auto c = hn::Set(d, T(std::is_integral_v<T> ? 1 : 0.5));
  const auto b = hn::Set(d, T(std::is_integral_v<T> ? 1 : 1e-3));
  auto update = [&](auto v) {
    if constexpr (std::is_integral_v<T>)
      return hn::Add(hn::ShiftRight<1>(v), b);
    else
      return hn::MulAdd(v, c, b);
  };
#pragma omp parallel for collapse(2) schedule(static)
  for (int z = 1; z <= nz; ++z)
    for (int y = 1; y <= ny; ++y) {
      const std::size_t row = sx * (static_cast<std::size_t>(y) + sy * static_cast<std::size_t>(z));
      T* HWY_RESTRICT p[kQ];
      static_for<kQ>([&]<int q>() { p[q] = a[q] + row; });
      for (std::size_t x = 0; x < sx; x += N)
        static_for<kQ>([&]<int q>() {
          hn::Store(update(hn::Load(d, p[q] + x)), d, p[q] + x);
          if constexpr (kPrefetch) hwy::Prefetch(p[q] + x + 4 * 64 / sizeof(T));
        });
    }
  return 2.0 * kQ * sizeof(T) * double(sx) * ny * nz;
}

double PassFloat(const std::array<float*, kQ>& a, const lattice::Layout& L) {
  return pass<float, false>(a, L);
}
double PassDouble(const std::array<double*, kQ>& a, const lattice::Layout& L) {
  return pass<double, false>(a, L);
}
double PassHalf(const std::array<std::uint16_t*, kQ>& a, const lattice::Layout& L) {
  return pass<std::uint16_t, false>(a, L);
}
double PassHalfPrefetch(const std::array<std::uint16_t*, kQ>& a, const lattice::Layout& L) {
  return pass<std::uint16_t, true>(a, L);
}
double PassFloatPrefetch(const std::array<float*, kQ>& a, const lattice::Layout& L) {
  return pass<float, true>(a, L);
}
double PassDoublePrefetch(const std::array<double*, kQ>& a, const lattice::Layout& L) {
  return pass<double, true>(a, L);
}

}  // namespace settler::perf::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace settler::perf {

HWY_EXPORT(PassFloat);
HWY_EXPORT(PassDouble);
HWY_EXPORT(PassFloatPrefetch);
HWY_EXPORT(PassDoublePrefetch);
HWY_EXPORT(PassHalf);
HWY_EXPORT(PassHalfPrefetch);

template <class T, bool kPrefetch>
double inplace19_pass(const std::array<T*, lattice::d3q19::kQ>& a, const lattice::Layout& L) {
  if constexpr (std::is_same_v<T, float>)
    return kPrefetch ? HWY_DYNAMIC_DISPATCH(PassFloatPrefetch)(a, L)
                     : HWY_DYNAMIC_DISPATCH(PassFloat)(a, L);
  else if constexpr (std::is_same_v<T, double>)
    return kPrefetch ? HWY_DYNAMIC_DISPATCH(PassDoublePrefetch)(a, L)
                     : HWY_DYNAMIC_DISPATCH(PassDouble)(a, L);
  else {
    std::array<std::uint16_t*, lattice::d3q19::kQ> codes;
    for (int q = 0; q < lattice::d3q19::kQ; ++q) codes[q] = reinterpret_cast<std::uint16_t*>(a[q]);
    return kPrefetch ? HWY_DYNAMIC_DISPATCH(PassHalfPrefetch)(codes, L)
                     : HWY_DYNAMIC_DISPATCH(PassHalf)(codes, L);
  }
}

template double inplace19_pass<float, false>(const std::array<float*, lattice::d3q19::kQ>&,
                                             const lattice::Layout&);
template double inplace19_pass<double, false>(const std::array<double*, lattice::d3q19::kQ>&,
                                              const lattice::Layout&);
template double inplace19_pass<float, true>(const std::array<float*, lattice::d3q19::kQ>&,
                                            const lattice::Layout&);
template double inplace19_pass<double, true>(const std::array<double*, lattice::d3q19::kQ>&,
                                             const lattice::Layout&);
template double inplace19_pass<lattice::Fp16s, false>(
    const std::array<lattice::Fp16s*, lattice::d3q19::kQ>&, const lattice::Layout&);
template double inplace19_pass<lattice::Fp16s, true>(
    const std::array<lattice::Fp16s*, lattice::d3q19::kQ>&, const lattice::Layout&);

}  // namespace settler::perf
#endif  // HWY_ONCE
