// Populations stored in 16 bits, arithmetic in float (issue 16; Lehmann et al. 2022).
//
// FP16S, IEEE binary16 (sign, 5 exponent bits, 10 mantissa bits), holding the density-shifted
// populations f_q - w_q the lattice stores anyway (a fluid at rest is all zeros, so the bits go
// to the flow and not to the weights); inf and NaN are kept, so a blow-up stays visible.
// Converted by the CPU's F16C instructions where they exist, else by the integer construction
// below (normal numbers are the float's bits shifted, subnormals a scaled integer), which the
// scalar and the SIMD path (half_ops.hpp) share, bit for bit; both round to nearest, ties even.
// The format is a parameter: FP16C (4 exponent bits, 11 mantissa bits) was built on the same
// construction and measured (commit a97ae4a, docs/ACCURACY.md): no more accurate here and 2.3x
// slower, so it was removed.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace settler::lattice {

enum class HalfFormat { ieee };

template <HalfFormat F>
struct HalfTraits {
  static constexpr int kMantissa = 10;
  static constexpr int kShift = 23 - kMantissa;                 // float mantissa bits dropped
  static constexpr std::uint32_t kRebias = 112u << 23;          // float bias 127 - half bias 15
  static constexpr std::uint32_t kSmallestNormal = 0x38800000;  // 2^-14 as float bits
  static constexpr std::uint32_t kSubnormalLimit = 1u << kMantissa;  // first normal code
  static constexpr float kSubnormalStep = 0x1p-24f;
  // A float whose last mantissa bit is worth kSubnormalStep: adding it rounds a subnormal to its
  // code (the FPU's own round-to-nearest-even, the same on every SIMD target).
  static constexpr float kSubnormalMagic = 0.5f;
  static constexpr std::uint32_t kMaxCode = 0x7C00;  // inf
  static constexpr const char* kName = "FP16S";
};

inline std::uint32_t float_bits(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, 4);
  return b;
}
inline float bits_float(std::uint32_t b) {
  float x;
  std::memcpy(&x, &b, 4);
  return x;
}

// float -> 16-bit code, round to nearest even.
template <HalfFormat F>
inline std::uint16_t encode_half(float x) {
  using H = HalfTraits<F>;
  const std::uint32_t b = float_bits(x);
  const std::uint32_t sign = (b >> 16) & 0x8000u;
  const std::uint32_t a = b & 0x7FFFFFFFu;
  std::uint32_t m;
  if (a < H::kSmallestNormal) {
    m = float_bits(bits_float(a) + H::kSubnormalMagic) - float_bits(H::kSubnormalMagic);
  } else if (a > 0x7F800000u) {
    m = 0x7E00u;  // NaN: a quiet NaN
  } else {
    const std::uint32_t round = (1u << (H::kShift - 1)) - 1 + ((a >> H::kShift) & 1u);
    // a < 2^32 - 2^31: the sum cannot wrap; infinities and overflows land above kMaxCode.
    m = (a - H::kRebias + round) >> H::kShift;
    if (a >= 0x7F800000u || m > H::kMaxCode) m = H::kMaxCode;
  }
  return static_cast<std::uint16_t>(sign | m);
}

// 16-bit code -> float, exact.
template <HalfFormat F>
inline float decode_half(std::uint16_t h) {
  using H = HalfTraits<F>;
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  const std::uint32_t m = h & 0x7FFFu;
  std::uint32_t bits;
  if (m < H::kSubnormalLimit)
    bits = float_bits(float(m) * H::kSubnormalStep);
  else if (m >= 0x7C00u)
    bits = 0x7F800000u | ((m & 0x3FFu) << 13);  // inf, NaN
  else
    bits = (m << H::kShift) + H::kRebias;
  return bits_float(bits | sign);
}

// One stored population: a 16-bit code that reads as a float and is written from one.
template <HalfFormat F>
struct Half {
  std::uint16_t bits;  // no initializer: trivial, like float (zero-filled storage is +0)
  static constexpr HalfFormat kFormat = F;
  Half() = default;
  explicit Half(float x) : bits(encode_half<F>(x)) {}
  explicit Half(double x) : Half(float(x)) {}
  explicit Half(int x) : Half(float(x)) {}
  operator float() const { return decode_half<F>(bits); }
  static Half from_bits(std::uint16_t b) {
    Half h;
    h.bits = b;
    return h;
  }
  // The largest finite magnitude (65504).
  static float largest() { return decode_half<F>(0x7BFF); }
  friend bool operator==(Half a, Half b) { return a.bits == b.bits; }
};
using Fp16s = Half<HalfFormat::ieee>;
static_assert(sizeof(Fp16s) == 2);

template <class T>
inline constexpr bool is_half_v = false;
template <HalfFormat F>
inline constexpr bool is_half_v<Half<F>> = true;

// The arithmetic type of a storage type: float for the 16-bit formats, the type itself else.
template <class T>
using compute_t = std::conditional_t<is_half_v<T>, float, T>;

}  // namespace settler::lattice
