// The three collision operators on SIMD vectors of cells (Google Highway), incompressible form.
//
// Every operator works on the 19 pulled populations of a vector of cells in place and applies
// Guo forcing when kForce is set. Conventions: rho0 = 1, drho = sum f, u = sum f e + F/2 (eq 2.5),
// f_eq = w (drho + 3 e.u + 4.5 (e.u)^2 - 1.5 u^2), Guo source Q = w (3 e.F + 9 (e.u)(e.F) - 3 u.F)
// scaled per moment by (1 - s/2).
//
// TRT and MRT split each opposite pair (q, qbar) into even and odd parts. MRT works with the
// d'Humieres (2002) moments expressed through the 9 pair sums and differences, relaxes only the
// non-conserved ones, and folds the rates and the row norms of M into one coefficient each,
// so it costs about what TRT costs instead of a dense 19x19 transform (tests/lattice compare it
// to that dense transform to round-off).
//
// Compiled once per Highway target (see unroll.hpp): a toggle guard, not #pragma once, and
// everything inside the target's namespace.
#if defined(SETTLER_LATTICE_COLLISION_OPS_TOGGLE) == defined(HWY_TARGET_TOGGLE)
#ifdef SETTLER_LATTICE_COLLISION_OPS_TOGGLE
#undef SETTLER_LATTICE_COLLISION_OPS_TOGGLE
#else
#define SETTLER_LATTICE_COLLISION_OPS_TOGGLE
#endif

#include <hwy/highway.h>

#include "lattice/collision.hpp"
#include "lattice/d3q19.hpp"
#include "lattice/unroll.hpp"

HWY_BEFORE_NAMESPACE();
namespace settler::lattice::HWY_NAMESPACE::simd {

namespace hn = hwy::HWY_NAMESPACE;

template <class D>
using V = hn::Vec<D>;

// Sum of two signed components, the signs known at compile time.
template <int s, int t, class Vec>
HWY_INLINE Vec signed_sum(const Vec& p, const Vec& r) {
  if constexpr (s > 0 && t > 0)
    return p + r;
  else if constexpr (s > 0 && t < 0)
    return p - r;
  else if constexpr (s < 0 && t > 0)
    return r - p;
  else
    return hn::Neg(p + r);
}

// e_q . (x, y, z) for the "plus" member of a pair, folded at compile time.
template <int q, class Vec>
HWY_INLINE Vec dot_e(const Vec& x, const Vec& y, const Vec& z) {
  constexpr int a = d3q19::kE[q][0], b = d3q19::kE[q][1], c = d3q19::kE[q][2];
  static_assert(a >= 0 && (a > 0 || b >= 0), "use the plus member of the pair");
  if constexpr (b == 0 && c == 0)
    return x;
  else if constexpr (a == 0 && c == 0)
    return y;
  else if constexpr (a == 0 && b == 0)
    return z;
  else if constexpr (c == 0)
    return signed_sum<a, b>(x, y);
  else if constexpr (b == 0)
    return signed_sum<a, c>(x, z);
  else
    return signed_sum<b, c>(y, z);
}

template <class D>
struct Force {
  V<D> x, y, z;
};

// Density and momentum of the pulled populations. Summed in groups that a mirror of the lattice
// along an axis maps onto themselves (each pair, then the two edge pairs of a plane, then the
// rest), so the moments of a mirrored cell are the mirrored moments to the last bit: summed
// left to right, a mirror-symmetric two-disk scene in float lost its symmetry at 1e-5 within
// 600 steps under TRT and BGK (test_scene MirrorSymmetry/*_float; issue 35). MRT has its own.
template <class Vec>
HWY_INLINE void moments(const Vec* f, Vec& drho, Vec& jx, Vec& jy, Vec& jz) {
  auto s = [&](int a, int b) { return f[a] + f[b]; };
  auto d = [&](int a, int b) { return f[a] - f[b]; };
  drho = f[0] + ((s(1, 2) + s(3, 4)) + s(5, 6)) +
         ((s(7, 8) + s(9, 10)) + (s(11, 12) + s(13, 14)) + (s(15, 16) + s(17, 18)));
  jx = d(1, 2) + ((d(7, 8) + d(9, 10)) + (d(11, 12) + d(13, 14)));
  jy = d(3, 4) + ((d(7, 8) - d(9, 10)) + (d(15, 16) + d(17, 18)));
  jz = d(5, 6) + ((d(11, 12) - d(13, 14)) + (d(15, 16) - d(17, 18)));
}

// ---------------------------------------------------------------------------------------------
// TRT (and BGK as its special case lambda+ = lambda-): even and odd parts relax separately.
template <class T>
struct TrtCoef {
  T lam_plus, lam_minus;      // relaxation rates of the even / odd parts
  T force_plus, force_minus;  // (1 - lambda/2), Guo's correction per part
};

template <class T>
TrtCoef<T> make_trt_coef(double lp, double lm) {
  return {T(lp), T(lm), T(1.0 - 0.5 * lp), T(1.0 - 0.5 * lm)};
}

template <bool kForce, class D>
HWY_INLINE void collide_trt(D d, V<D>* f, const TrtCoef<hn::TFromD<D>>& c, const Force<D>& F) {
  using T = hn::TFromD<D>;
  V<D> drho, ux, uy, uz;
  moments(f, drho, ux, uy, uz);
  const auto half = hn::Set(d, T(0.5));
  if constexpr (kForce) {
    ux = hn::MulAdd(half, F.x, ux);
    uy = hn::MulAdd(half, F.y, uy);
    uz = hn::MulAdd(half, F.z, uz);
  }
  const auto usq = ux * ux + uy * uy + uz * uz;
  const auto lp = hn::Set(d, c.lam_plus), lm = hn::Set(d, c.lam_minus);
  V<D> uF;
  if constexpr (kForce) uF = ux * F.x + uy * F.y + uz * F.z;

  // Rest population: purely even.
  {
    const T w = T(d3q19::weight(0));
    auto feq = hn::Set(d, w) * hn::NegMulAdd(hn::Set(d, T(1.5)), usq, drho);
    f[0] = hn::MulAdd(lp, feq - f[0], f[0]);
    if constexpr (kForce) f[0] = hn::MulAdd(hn::Set(d, T(-3.0) * w * c.force_plus), uF, f[0]);
  }
  const auto base = hn::NegMulAdd(hn::Set(d, T(1.5)), usq, drho);  // drho - 1.5 u^2
  static_for<d3q19::kPairs>([&]<int p>() {
    constexpr int qp = d3q19::pair_plus(p), qm = d3q19::pair_minus(p);
    const T w = T(d3q19::weight(qp));
    const auto eu = dot_e<qp>(ux, uy, uz);
    const auto feq_even = hn::Set(d, w) * hn::MulAdd(hn::Set(d, T(4.5)) * eu, eu, base);
    const auto feq_odd = hn::Set(d, T(3.0) * w) * eu;
    const auto even = half * (f[qp] + f[qm]);
    const auto odd = half * (f[qp] - f[qm]);
    auto de = lp * (feq_even - even);
    auto dod = lm * (feq_odd - odd);
    if constexpr (kForce) {
      const auto eF = dot_e<qp>(F.x, F.y, F.z);
      // even: w (9 eu eF - 3 uF), odd: 3 w eF
      const auto q_even =
          hn::Set(d, w) * hn::MulSub(hn::Set(d, T(9.0)) * eu, eF, hn::Set(d, T(3.0)) * uF);
      de = hn::MulAdd(hn::Set(d, c.force_plus), q_even, de);
      dod = hn::MulAdd(hn::Set(d, T(3.0) * w * c.force_minus), eF, dod);
    }
    f[qp] = f[qp] + de + dod;
    f[qm] = f[qm] + de - dod;
  });
}

// ---------------------------------------------------------------------------------------------
// MRT, d'Humieres et al. (2002) D3Q19 basis. Moments in pair form:
//   S_p = f_p+ + f_p-, D_p = f_p+ - f_p-; A_i = S of axis i; E_plane = S of the two edge pairs of a
//   plane, P_plane = their difference; J-components of each plane from the D of its edges.
// Non-equilibrium parts (incompressible equilibria, projections of the BGK equilibrium):
//   e - e_eq       = 19 (E - f0 - u^2)
//   eps - eps_eq   = 9 f0 - 7 A - 2 E + 5.5 u^2
//   3pxx - eq      = 2Ax - Ay - Az + Exy + Exz - 2Eyz - (3ux^2 - u^2)        (pi_xx: see code)
//   pww - eq       = Ay - Az + Exy - Exz - (uy^2 - uz^2)
//   pxy - eq       = Pxy - ux uy ...;  q_x - q_eq = -4 D_x + Jx_xy + Jx_xz + 2/3 ux;  m_x = Jx_xy -
//   Jx_xz
// Then a_k = (-s_k ne_k + (1 - s_k/2) Fhat_k) / |M_k|^2 and df = M^T a.
template <class T>
struct MrtCoef {
  T c_e, c_eps, c_q, c_pxx, c_pixx, c_pww, c_piww, c_pxy, c_m;  // -s_k / |M_k|^2
  T g_e, g_eps, g_q, g_pxx, g_pixx, g_pww, g_piww, g_pxy;       // (1 - s_k/2) / |M_k|^2
};

template <class T>
MrtCoef<T> make_mrt_coef(const MrtRates& r, double tau) {
  const double s_nu = 1.0 / tau;
  auto c = [](double s, double n) { return T(-s / n); };
  auto g = [](double s, double n) { return T((1.0 - 0.5 * s) / n); };
  // Row norms of M: e 2394, eps 252, q 40, 3pxx 36, 3pixx 72, pww 12, piww 24, pxy 4, m 8.
  return {c(r.s_e, 2394),  c(r.s_eps, 252), c(r.s_q, 40), c(s_nu, 36),   c(r.s_pi, 72),
          c(s_nu, 12),     c(r.s_pi, 24),   c(s_nu, 4),   c(r.s_m, 8),   g(r.s_e, 2394),
          g(r.s_eps, 252), g(r.s_q, 40),    g(s_nu, 36),  g(r.s_pi, 72), g(s_nu, 12),
          g(r.s_pi, 24),   g(s_nu, 4)};
}

template <bool kForce, class D>
HWY_INLINE void collide_mrt(D d, V<D>* f, const MrtCoef<hn::TFromD<D>>& c, const Force<D>& F) {
  using T = hn::TFromD<D>;
  auto k = [&](double v) { return hn::Set(d, T(v)); };
  const auto f0 = f[0];
  const auto Ax = f[1] + f[2], Ay = f[3] + f[4], Az = f[5] + f[6];
  const auto Dx = f[1] - f[2], Dy = f[3] - f[4], Dz = f[5] - f[6];
  const auto S3 = f[7] + f[8], S4 = f[9] + f[10], S5 = f[11] + f[12], S6 = f[13] + f[14];
  const auto S7 = f[15] + f[16], S8 = f[17] + f[18];
  const auto D3 = f[7] - f[8], D4 = f[9] - f[10], D5 = f[11] - f[12], D6 = f[13] - f[14];
  const auto D7 = f[15] - f[16], D8 = f[17] - f[18];
  const auto Exy = S3 + S4, Pxy = S3 - S4, Exz = S5 + S6, Pxz = S5 - S6;
  const auto Eyz = S7 + S8, Pyz = S7 - S8;
  const auto Jx_xy = D3 + D4, Jy_xy = D3 - D4, Jx_xz = D5 + D6, Jz_xz = D5 - D6;
  const auto Jy_yz = D7 + D8, Jz_yz = D7 - D8;
  const auto A = Ax + Ay + Az, E = Exy + Exz + Eyz;

  auto ux = Dx + Jx_xy + Jx_xz;
  auto uy = Dy + Jy_xy + Jy_yz;
  auto uz = Dz + Jz_xz + Jz_yz;
  const auto qx = Jx_xy + Jx_xz - k(4) * Dx;  // q moments need the raw sums
  const auto qy = Jy_xy + Jy_yz - k(4) * Dy;
  const auto qz = Jz_xz + Jz_yz - k(4) * Dz;
  if constexpr (kForce) {
    ux = hn::MulAdd(k(0.5), F.x, ux);
    uy = hn::MulAdd(k(0.5), F.y, uy);
    uz = hn::MulAdd(k(0.5), F.z, uz);
  }
  const auto ux2 = ux * ux, uy2 = uy * uy, uz2 = uz * uz;
  const auto usq = ux2 + uy2 + uz2;
  const auto txx = k(3) * ux2 - usq;  // 3 ux^2 - u^2
  const auto tww = uy2 - uz2;

  // Scaled moment changes a_k.
  const auto sxx = Exy + Exz - k(2) * Eyz;
  auto a_e = hn::Set(d, T(19) * c.c_e) * (E - f0 - usq);
  auto a_eps = hn::Set(d, c.c_eps) * (k(9) * f0 - k(7) * A - k(2) * E + k(5.5) * usq);
  auto a_pxx = hn::Set(d, c.c_pxx) * (k(2) * Ax - Ay - Az + sxx - txx);
  auto a_pixx = hn::Set(d, c.c_pixx) * (k(2) * (Ay + Az) - k(4) * Ax + sxx + k(0.5) * txx);
  const auto sww = Exy - Exz;
  auto a_pww = hn::Set(d, c.c_pww) * (Ay - Az + sww - tww);
  auto a_piww = hn::Set(d, c.c_piww) * (k(2) * (Az - Ay) + sww + k(0.5) * tww);
  auto a_pxy = hn::Set(d, c.c_pxy) * (Pxy - ux * uy);
  auto a_pxz = hn::Set(d, c.c_pxy) * (Pxz - ux * uz);
  auto a_pyz = hn::Set(d, c.c_pxy) * (Pyz - uy * uz);
  auto a_qx = hn::Set(d, c.c_q) * hn::MulAdd(k(2.0 / 3.0), ux, qx);
  auto a_qy = hn::Set(d, c.c_q) * hn::MulAdd(k(2.0 / 3.0), uy, qy);
  auto a_qz = hn::Set(d, c.c_q) * hn::MulAdd(k(2.0 / 3.0), uz, qz);
  const auto a_mx = hn::Set(d, c.c_m) * (Jx_xy - Jx_xz);
  const auto a_my = hn::Set(d, c.c_m) * (Jy_yz - Jy_xy);
  const auto a_mz = hn::Set(d, c.c_m) * (Jz_xz - Jz_yz);
  V<D> a_jx, a_jy, a_jz;
  if constexpr (kForce) {
    // Moments of the Guo source: the derivative of each equilibrium moment along F.
    const auto uF = ux * F.x + uy * F.y + uz * F.z;
    const auto xF = k(3) * ux * F.x - uF;
    const auto wF = uy * F.y - uz * F.z;
    a_e = hn::MulAdd(hn::Set(d, T(38) * c.g_e), uF, a_e);
    a_eps = hn::MulAdd(hn::Set(d, T(-11) * c.g_eps), uF, a_eps);
    a_pxx = hn::MulAdd(hn::Set(d, T(2) * c.g_pxx), xF, a_pxx);
    a_pixx = hn::MulAdd(hn::Set(d, -c.g_pixx), xF, a_pixx);
    a_pww = hn::MulAdd(hn::Set(d, T(2) * c.g_pww), wF, a_pww);
    a_piww = hn::MulAdd(hn::Set(d, -c.g_piww), wF, a_piww);
    a_pxy = hn::MulAdd(hn::Set(d, c.g_pxy), ux * F.y + uy * F.x, a_pxy);
    a_pxz = hn::MulAdd(hn::Set(d, c.g_pxy), ux * F.z + uz * F.x, a_pxz);
    a_pyz = hn::MulAdd(hn::Set(d, c.g_pxy), uy * F.z + uz * F.y, a_pyz);
    const auto gq = hn::Set(d, T(-2.0 / 3.0) * c.g_q);
    a_qx = hn::MulAdd(gq, F.x, a_qx);
    a_qy = hn::MulAdd(gq, F.y, a_qy);
    a_qz = hn::MulAdd(gq, F.z, a_qz);
    // Momentum gains exactly F (its row norm is 10).
    a_jx = k(0.1) * F.x;
    a_jy = k(0.1) * F.y;
    a_jz = k(0.1) * F.z;
  }

  // Back-transform df = M^T a, pair by pair.
  f[0] = f0 + hn::MulAdd(k(12), a_eps, k(-30) * a_e);
  const auto axis = hn::MulAdd(k(-11), a_e, k(-4) * a_eps);
  const auto h = k(2) * a_pixx - a_pxx;
  const auto g = a_pww - k(2) * a_piww;
  const auto bx = axis + k(2) * a_pxx - k(4) * a_pixx;
  const auto by = axis + h + g;
  const auto bz = axis + h - g;
  auto ox = k(-4) * a_qx, oy = k(-4) * a_qy, oz = k(-4) * a_qz;  // axis odd parts
  auto ex = a_qx, ey = a_qy, ez = a_qz;                          // edge odd parts
  if constexpr (kForce) {
    ox = ox + a_jx, oy = oy + a_jy, oz = oz + a_jz;
    ex = ex + a_jx, ey = ey + a_jy, ez = ez + a_jz;
  }
  f[1] = f[1] + bx + ox, f[2] = f[2] + bx - ox;
  f[3] = f[3] + by + oy, f[4] = f[4] + by - oy;
  f[5] = f[5] + bz + oz, f[6] = f[6] + bz - oz;

  const auto edge = hn::MulAdd(k(8), a_e, a_eps);
  const auto k1 = a_pxx + a_pixx, k2 = a_pww + a_piww;
  const auto E_xy = edge + k1 + k2, E_xz = edge + k1 - k2, E_yz = edge - k(2) * k1;
  const auto X_xy = ex + a_mx, X_xz = ex - a_mx;
  const auto Y_xy = ey - a_my, Y_yz = ey + a_my;
  const auto Z_xz = ez + a_mz, Z_yz = ez - a_mz;
  auto pair = [&](int qp, const V<D>& even, const V<D>& odd) {
    f[qp] = f[qp] + even + odd;
    f[qp + 1] = f[qp + 1] + even - odd;
  };
  pair(7, E_xy + a_pxy, X_xy + Y_xy);
  pair(9, E_xy - a_pxy, X_xy - Y_xy);
  pair(11, E_xz + a_pxz, X_xz + Z_xz);
  pair(13, E_xz - a_pxz, X_xz - Z_xz);
  pair(15, E_yz + a_pyz, Y_yz + Z_yz);
  pair(17, E_yz - a_pyz, Y_yz - Z_yz);
}

}  // namespace settler::lattice::HWY_NAMESPACE::simd
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
