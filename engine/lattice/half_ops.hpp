// Loads and stores of populations on SIMD vectors, converting 16-bit storage (half.hpp) to and
// from float lanes in registers; float and double storage load as they are.
//
// FP16S uses the F16C conversions (vcvtph2ps / vcvtps2ph, round to nearest even) on targets that
// have them; elsewhere the conversion is integer and float arithmetic
// that gives the same bits as half.hpp's scalar functions (tests/lattice/test_half.cpp checks
// every code and the float ranges on every target). Highway's own emulation of the F16C
// conversion truncates instead of rounding, so it is not used.
//
// Compiled once per Highway target (see unroll.hpp): a toggle guard, not #pragma once.
#if defined(SETTLER_LATTICE_HALF_OPS_TOGGLE) == defined(HWY_TARGET_TOGGLE)
#ifdef SETTLER_LATTICE_HALF_OPS_TOGGLE
#undef SETTLER_LATTICE_HALF_OPS_TOGGLE
#else
#define SETTLER_LATTICE_HALF_OPS_TOGGLE
#endif

#include <hwy/highway.h>

#include "lattice/half.hpp"

HWY_BEFORE_NAMESPACE();
namespace settler::lattice::HWY_NAMESPACE::simd {

namespace hn = hwy::HWY_NAMESPACE;

#if HWY_ARCH_X86 && HWY_TARGET < HWY_SSE4 && !defined(HWY_DISABLE_F16C)
inline constexpr bool kHardwareF16 = true;
#else
inline constexpr bool kHardwareF16 = false;
#endif

// 16-bit codes (as u16 lanes, one per float lane of DF) -> floats.
template <HalfFormat F, class DF, class VU16>
HWY_INLINE hn::Vec<DF> decode(DF df, VU16 h) {
  using H = HalfTraits<F>;
  const hn::RebindToUnsigned<DF> du;
  const hn::RebindToSigned<DF> di;
  const auto w = hn::PromoteTo(du, h);
  const auto sign = hn::ShiftLeft<16>(hn::And(w, hn::Set(du, 0x8000u)));
  const auto m = hn::And(w, hn::Set(du, 0x7FFFu));
  const auto mi = hn::BitCast(di, m);
  const auto normal = hn::Add(hn::ShiftLeft<H::kShift>(m), hn::Set(du, H::kRebias));
  const auto sub = hn::BitCast(du, hn::Mul(hn::ConvertTo(df, mi), hn::Set(df, H::kSubnormalStep)));
  auto bits = hn::IfThenElse(
      hn::RebindMask(du, hn::Lt(mi, hn::Set(di, std::int32_t(H::kSubnormalLimit)))), sub, normal);
  if constexpr (F == HalfFormat::ieee) {
    const auto special =
        hn::Or(hn::Set(du, 0x7F800000u), hn::ShiftLeft<13>(hn::And(m, hn::Set(du, 0x3FFu))));
    bits = hn::IfThenElse(hn::RebindMask(du, hn::Gt(mi, hn::Set(di, 0x7BFF))), special, bits);
  }
  return hn::BitCast(df, hn::Or(bits, sign));
}

// Floats -> 16-bit codes (u16 lanes), round to nearest even.
template <HalfFormat F, class DF>
HWY_INLINE auto encode(DF df, hn::Vec<DF> v) {
  using H = HalfTraits<F>;
  const hn::RebindToUnsigned<DF> du;
  const hn::RebindToSigned<DF> di;
  const hn::Rebind<std::uint16_t, DF> du16;
  const auto b = hn::BitCast(du, v);
  const auto sign = hn::ShiftRight<16>(hn::And(b, hn::Set(du, 0x80000000u)));
  const auto a = hn::And(b, hn::Set(du, 0x7FFFFFFFu));
  const auto ai = hn::BitCast(di, a);
  const auto round = hn::Add(hn::Set(du, (1u << (H::kShift - 1)) - 1),
                             hn::And(hn::ShiftRight<H::kShift>(a), hn::Set(du, 1u)));
  const auto normal =
      hn::ShiftRight<H::kShift>(hn::Add(hn::Sub(a, hn::Set(du, H::kRebias)), round));
  const auto magic = hn::Set(df, H::kSubnormalMagic);
  const auto sub =
      hn::Sub(hn::BitCast(du, hn::Add(hn::BitCast(df, a), magic)), hn::BitCast(du, magic));
  const auto is_sub = hn::Lt(ai, hn::Set(di, std::int32_t(H::kSmallestNormal)));
  auto m = hn::BitCast(di, hn::IfThenElse(hn::RebindMask(du, is_sub), sub, normal));
  m = hn::Min(m, hn::Set(di, std::int32_t(H::kMaxCode)));
  if constexpr (F == HalfFormat::ieee)
    m = hn::IfThenElse(hn::Gt(ai, hn::Set(di, 0x7F800000)), hn::Set(di, 0x7E00), m);
  return hn::DemoteTo(du16, hn::Or(m, hn::BitCast(di, sign)));
}

// 16-bit codes of storage S (u16 lanes, one per lane of DC) -> floats, and back.
template <class S, class DC, class VU16>
HWY_INLINE hn::Vec<DC> from_codes(DC dc, VU16 codes) {
  if constexpr (S::kFormat == HalfFormat::ieee && kHardwareF16) {
    const hn::Rebind<hwy::float16_t, DC> dh;
    return hn::PromoteTo(dc, hn::BitCast(dh, codes));
  } else {
    return decode<S::kFormat>(dc, codes);
  }
}
template <class S, class DC>
HWY_INLINE auto to_codes(DC dc, hn::Vec<DC> v) {
  if constexpr (S::kFormat == HalfFormat::ieee && kHardwareF16) {
    const hn::Rebind<hwy::float16_t, DC> dh;
    const hn::Rebind<std::uint16_t, DC> du16;
    return hn::BitCast(du16, hn::DemoteTo(dh, v));
  } else {
    return encode<S::kFormat>(dc, v);
  }
}

// The vector of populations at p (kAligned: p is aligned to the vector of storage).
template <class S, bool kAligned, class DC>
HWY_INLINE hn::Vec<DC> load(DC dc, const S* HWY_RESTRICT p) {
  if constexpr (!is_half_v<S>) {
    return kAligned ? hn::Load(dc, p) : hn::LoadU(dc, p);
  } else {
    const hn::Rebind<std::uint16_t, DC> du16;
    const auto* q = reinterpret_cast<const std::uint16_t*>(p);
    return from_codes<S>(dc, kAligned ? hn::Load(du16, q) : hn::LoadU(du16, q));
  }
}

template <class S, bool kAligned, class DC>
HWY_INLINE void store(DC dc, hn::Vec<DC> v, S* HWY_RESTRICT p) {
  if constexpr (!is_half_v<S>) {
    if constexpr (kAligned)
      hn::Store(v, dc, p);
    else
      hn::StoreU(v, dc, p);
  } else {
    const hn::Rebind<std::uint16_t, DC> du16;
    auto* q = reinterpret_cast<std::uint16_t*>(p);
    if constexpr (kAligned)
      hn::Store(to_codes<S>(dc, v), du16, q);
    else
      hn::StoreU(to_codes<S>(dc, v), du16, q);
  }
}

// The mask of lanes [lo, hi) for a masked store of storage S from a vector of DC: on DC itself
// for float and double, on the 16-bit codes' vector for the half formats.
template <class S, class DC>
HWY_INLINE auto lane_range(DC dc, std::size_t lo, std::size_t hi) {
  if constexpr (!is_half_v<S>) {
    return hn::AndNot(hn::FirstN(dc, lo), hn::FirstN(dc, hi));
  } else {
    const hn::Rebind<std::uint16_t, DC> du16;
    return hn::AndNot(hn::FirstN(du16, lo), hn::FirstN(du16, hi));
  }
}

// Stores the lanes of `lanes` (from lane_range) of v at p and leaves the others untouched in
// memory: a masked store where the target has one, else Highway's lane-by-lane store, so no
// other thread's slot is ever written (not even with its own value).
template <class S, class DC, class M>
HWY_INLINE void store_lanes(DC dc, hn::Vec<DC> v, M lanes, S* HWY_RESTRICT p) {
  if constexpr (!is_half_v<S>) {
    hn::BlendedStore(v, lanes, dc, p);
  } else {
    const hn::Rebind<std::uint16_t, DC> du16;
    hn::BlendedStore(to_codes<S>(dc, v), lanes, du16, reinterpret_cast<std::uint16_t*>(p));
  }
}

}  // namespace settler::lattice::HWY_NAMESPACE::simd
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
