// Compile-time unrolling over the 19 directions (or the 9 pairs): f.template operator()<i>()
// for i = 0..n-1, so every index is a constant the compiler folds into the SIMD code.
//
// Included once per Highway target (hwy/foreach_target.h re-includes the kernels' sources): the
// helpers must carry each target's attributes like the lambdas they call, or GCC could not
// inline those lambdas into them. Hence the toggle guard instead of #pragma once.
#if defined(SETTLER_LATTICE_UNROLL_TOGGLE) == defined(HWY_TARGET_TOGGLE)
#ifdef SETTLER_LATTICE_UNROLL_TOGGLE
#undef SETTLER_LATTICE_UNROLL_TOGGLE
#else
#define SETTLER_LATTICE_UNROLL_TOGGLE
#endif

#include <hwy/highway.h>

#include <cstddef>
#include <utility>

HWY_BEFORE_NAMESPACE();
namespace settler::lattice::HWY_NAMESPACE {

template <class F, std::size_t... I>
HWY_INLINE void static_for_impl(F&& f, std::index_sequence<I...>) {
  (f.template operator()<static_cast<int>(I)>(), ...);
}

template <int n, class F>
HWY_INLINE void static_for(F&& f) {
  static_for_impl(f, std::make_index_sequence<n>{});
}

}  // namespace settler::lattice::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
