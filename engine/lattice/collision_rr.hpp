// The recursive regularized operator (rr) on SIMD vectors of cells, incompressible form (issue 37).
//
// Regularization (Latt & Chopard 2006) rebuilds every population from its Hermite moments up to
// what D3Q19 carries, so the non-hydrodynamic ("ghost") moments that MRT lets live with their
// own rates are reset each step: the part of a cell's state that blows up first near tau 1/2.
// The recursive form (Malaspinas 2015; Coreixas et al., PRE 96 033306, 2017) adds the third-order
// terms D3Q19 supports, in equilibrium (u_a u_b u_c) and out of it (built from the stress as
// a1_abc = u_a A_bc + u_b A_ac + u_c A_ab), which is what makes it the most stable of the
// regularized family near zero viscosity (Coreixas et al. 2019; Wissocq et al. 2020).
//
// In D3Q19 the six supported third-order polynomials are H_bba (b != a); they are not orthogonal
// there, so they enter as the combinations (H_bba + H_cca) with weight 3 and (H_bba - H_cca)
// with weight 1 (Malaspinas 2015, eq. for D3Q19): then every supported third moment of the
// rebuilt populations is the coefficient put in. Worked out per direction, the odd part of a
// population gets 4.5 w T3 with T3(axis a) = -2 (c_bba + c_cca) and T3(edge e_a, e_b) =
// 2 e_a c_bba + 2 e_b c_aab, c being the third-order coefficient (equilibrium + kept part).
//
// Post-collision populations (A = Pi - Pi_eq from the pulled populations, S = uF + Fu):
//   f = w [drho + 3 e.(j + F) + 4.5 H2:(uu + N) + 4.5 T3(c)]
//   N = (1 - w) dev A + (1 - w/2) dev S + ((1 - w_b) tr A + (1 - w_b/2) tr S) I / 3
//   c_bba = u_b u_b u_a + (1 - w) (2 u_b A_ab + u_a A_bb)
// so mass and the momentum gain F are exact, the second moments are BGK's (Guo forcing,
// nu = (tau - 1/2) / 3) but for the trace, which relaxes at the bulk rate w_b (MRT's energy
// rate s_e: both operators have one bulk viscosity, (2/9) (1/s_e - 1/2)).
//
// Every sum is grouped as collision_ops.hpp's moments() is, so a mirrored cell gives the
// mirrored populations to the last bit (test_scene MirrorSymmetry).
//
// Compiled once per Highway target (see unroll.hpp): a toggle guard, not #pragma once.
#if defined(SETTLER_LATTICE_COLLISION_RR_TOGGLE) == defined(HWY_TARGET_TOGGLE)
#ifdef SETTLER_LATTICE_COLLISION_RR_TOGGLE
#undef SETTLER_LATTICE_COLLISION_RR_TOGGLE
#else
#define SETTLER_LATTICE_COLLISION_RR_TOGGLE
#endif

#include <hwy/highway.h>

#include "lattice/collision_ops.hpp"

HWY_BEFORE_NAMESPACE();
namespace settler::lattice::HWY_NAMESPACE::simd {

template <class T>
struct RrCoef {
  T keep, keep_bulk;    // 1 - w and 1 - w_b: the parts of the stress's non-equilibrium kept
  T force, force_bulk;  // 1 - w/2 and 1 - w_b/2: Guo's factors for the same parts
};

template <class T>
RrCoef<T> make_rr_coef(double tau, double bulk_rate) {
  const double w = 1.0 / tau;
  return {T(1.0 - w), T(1.0 - bulk_rate), T(1.0 - 0.5 * w), T(1.0 - 0.5 * bulk_rate)};
}

template <bool kForce, class D>
HWY_INLINE void collide_rr(D d, V<D>* f, const RrCoef<hn::TFromD<D>>& c, const Force<D>& F) {
  using T = hn::TFromD<D>;
  auto k = [&](double v) { return hn::Set(d, T(v)); };
  V<D> drho, jx, jy, jz;
  moments(f, drho, jx, jy, jz);
  // Second moments of the pulled populations from the pair sums (pairs: see d3q19.hpp).
  const auto Ax = f[1] + f[2], Ay = f[3] + f[4], Az = f[5] + f[6];
  const auto S3 = f[7] + f[8], S4 = f[9] + f[10], S5 = f[11] + f[12], S6 = f[13] + f[14];
  const auto S7 = f[15] + f[16], S8 = f[17] + f[18];
  const auto Exy = S3 + S4, Exz = S5 + S6, Eyz = S7 + S8;
  auto ux = jx, uy = jy, uz = jz;
  if constexpr (kForce) {
    ux = hn::MulAdd(k(0.5), F.x, ux);
    uy = hn::MulAdd(k(0.5), F.y, uy);
    uz = hn::MulAdd(k(0.5), F.z, uz);
  }
  const auto third = k(1.0 / 3.0);
  const auto p = drho * third;  // the equilibrium's pressure, cs^2 drho
  const auto uxx = ux * ux, uyy = uy * uy, uzz = uz * uz;
  const auto uxy = ux * uy, uxz = ux * uz, uyz = uy * uz;
  // A = Pi - Pi_eq.
  const auto Axx = Ax + Exy + Exz - p - uxx;
  const auto Ayy = Ay + Exy + Eyz - p - uyy;
  const auto Azz = Az + Exz + Eyz - p - uzz;
  const auto Axy = S3 - S4 - uxy, Axz = S5 - S6 - uxz, Ayz = S7 - S8 - uyz;

  // N: the non-equilibrium stress after collision, deviatoric part and trace part apart.
  const auto keep = k(c.keep);
  const auto trA = Axx + (Ayy + Azz);
  auto Nxx = keep * (Axx - trA * third), Nyy = keep * (Ayy - trA * third);
  auto Nzz = keep * (Azz - trA * third);
  auto Nxy = keep * Axy, Nxz = keep * Axz, Nyz = keep * Ayz;
  auto n_tr = k(c.keep_bulk) * trA;  // tr N
  if constexpr (kForce) {
    const auto fo = k(c.force);
    const auto Sxx = k(2) * ux * F.x, Syy = k(2) * uy * F.y, Szz = k(2) * uz * F.z;
    const auto trS = Sxx + (Syy + Szz);
    Nxx = hn::MulAdd(fo, Sxx - trS * third, Nxx);
    Nyy = hn::MulAdd(fo, Syy - trS * third, Nyy);
    Nzz = hn::MulAdd(fo, Szz - trS * third, Nzz);
    Nxy = hn::MulAdd(fo, ux * F.y + uy * F.x, Nxy);
    Nxz = hn::MulAdd(fo, ux * F.z + uz * F.x, Nxz);
    Nyz = hn::MulAdd(fo, uy * F.z + uz * F.y, Nyz);
    n_tr = hn::MulAdd(k(c.force_bulk), trS, n_tr);
  }
  // U = uu + N; H2:U = e.U.e - tr U / 3, and tr U = u^2 + tr N.
  const auto n_iso = n_tr * third;
  const auto Uxx = uxx + Nxx + n_iso, Uyy = uyy + Nyy + n_iso, Uzz = uzz + Nzz + n_iso;
  const auto Uxy = uxy + Nxy, Uxz = uxz + Nxz, Uyz = uyz + Nyz;
  const auto base = hn::NegMulAdd(k(1.5), Uxx + (Uyy + Uzz), drho);  // drho - 1.5 tr U

  // Third-order coefficients c_bba, equilibrium plus the kept recursive part.
  const auto kp = keep;
  auto c3 = [&](const V<D>& ub, const V<D>& ubb, const V<D>& ua, const V<D>& Aab, const V<D>& Abb) {
    return hn::MulAdd(kp, hn::MulAdd(k(2) * ub, Aab, ua * Abb), ubb * ua);
  };
  const auto c_yyx = c3(uy, uyy, ux, Axy, Ayy), c_zzx = c3(uz, uzz, ux, Axz, Azz);
  const auto c_xxy = c3(ux, uxx, uy, Axy, Axx), c_zzy = c3(uz, uzz, uy, Ayz, Azz);
  const auto c_xxz = c3(ux, uxx, uz, Axz, Axx), c_yyz = c3(uy, uyy, uz, Ayz, Ayy);

  // The odd parts' first-order term: the momentum after collision, j + F.
  auto px = jx, py = jy, pz = jz;
  if constexpr (kForce) px = px + F.x, py = py + F.y, pz = pz + F.z;

  constexpr double w0 = d3q19::weight(0), w1 = d3q19::weight(1), w2 = d3q19::weight(7);
  f[0] = k(w0) * base;
  auto pair = [&](int qp, double w, const V<D>& even, const V<D>& odd) {
    const auto e = k(w) * even, o = k(w) * odd;
    f[qp] = e + o;
    f[qp + 1] = e - o;
  };
  // Axes: even w (base + 4.5 U_aa); odd w (3 p_a - 9 (c_bba + c_cca)).
  const auto t = k(4.5);
  pair(1, w1, hn::MulAdd(t, Uxx, base), hn::MulSub(k(3), px, k(9) * (c_yyx + c_zzx)));
  pair(3, w1, hn::MulAdd(t, Uyy, base), hn::MulSub(k(3), py, k(9) * (c_xxy + c_zzy)));
  pair(5, w1, hn::MulAdd(t, Uzz, base), hn::MulSub(k(3), pz, k(9) * (c_xxz + c_yyz)));
  // Edges (e_a, e_b): even w (base + 4.5 (U_aa + U_bb + 2 e_a e_b U_ab));
  // odd w (3 (e_a p_a + e_b p_b) + 9 (e_a c_bba + e_b c_aab)).
  auto edges = [&](int qp, const V<D>& Uaa_bb, const V<D>& Uab, const V<D>& pa, const V<D>& pb,
                   const V<D>& c_bba, const V<D>& c_aab) {
    const auto common = hn::MulAdd(t, Uaa_bb, base), shear = k(9) * Uab;
    pair(qp, w2, common + shear, k(3) * (pa + pb) + k(9) * (c_bba + c_aab));
    pair(qp + 2, w2, common - shear, k(3) * (pa - pb) + k(9) * (c_bba - c_aab));
  };
  edges(7, Uxx + Uyy, Uxy, px, py, c_yyx, c_xxy);
  edges(11, Uxx + Uzz, Uxz, px, pz, c_zzx, c_xxz);
  edges(15, Uyy + Uzz, Uyz, py, pz, c_zzy, c_yyz);
}

}  // namespace settler::lattice::HWY_NAMESPACE::simd
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
