// The SIMD collision kernels against literal references: a dense 19x19 MRT transform built from
// the moment polynomials of d'Humieres et al. (2002), and per-direction BGK and TRT formulas.
// Each kernel runs through the real sweep on a 1x1x1 periodic lattice, where every cell pulls
// from itself, so one step is exactly one collision.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "lattice/d3q19.hpp"
#include "lattice/fluid_lattice.hpp"

using namespace settler::lattice;
using Vec19 = Eigen::Matrix<double, 19, 1>;
using Mat19 = Eigen::Matrix<double, 19, 19>;

namespace {

// Rows of M in d'Humieres' order: rho, e, eps, jx, qx, jy, qy, jz, qz, 3pxx, 3pixx, pww, piww,
// pxy, pyz, pxz, mx, my, mz.
Mat19 moment_matrix() {
  Mat19 M;
  for (int q = 0; q < 19; ++q) {
    const double x = d3q19::kE[q][0], y = d3q19::kE[q][1], z = d3q19::kE[q][2];
    const double e2 = x * x + y * y + z * z;
    const double row[19] = {1,
                            19 * e2 - 30,
                            (21 * e2 * e2 - 53 * e2 + 24) / 2,
                            x,
                            (5 * e2 - 9) * x,
                            y,
                            (5 * e2 - 9) * y,
                            z,
                            (5 * e2 - 9) * z,
                            3 * x * x - e2,
                            (3 * x * x - e2) * (3 * e2 - 5),
                            y * y - z * z,
                            (y * y - z * z) * (3 * e2 - 5),
                            x * y,
                            y * z,
                            x * z,
                            (y * y - z * z) * x,
                            (z * z - x * x) * y,
                            (x * x - y * y) * z};
    for (int k = 0; k < 19; ++k) M(k, q) = row[k];
  }
  return M;
}

Vec19 feq(double drho, const Vec3& u) {
  Vec19 f;
  const double u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  for (int q = 0; q < 19; ++q) {
    const auto& e = d3q19::kE[q];
    const double eu = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
    f[q] = d3q19::weight(q) * (drho + 3 * eu + 4.5 * eu * eu - 1.5 * u2);
  }
  return f;
}

Vec19 guo_source(const Vec3& u, const Vec3& F) {
  Vec19 Q;
  const double uF = u[0] * F[0] + u[1] * F[1] + u[2] * F[2];
  for (int q = 0; q < 19; ++q) {
    const auto& e = d3q19::kE[q];
    const double eu = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
    const double eF = e[0] * F[0] + e[1] * F[1] + e[2] * F[2];
    Q[q] = d3q19::weight(q) * (3 * eF + 9 * eu * eF - 3 * uF);
  }
  return Q;
}

void velocity(const Vec19& f, const Vec3& F, double& drho, Vec3& u) {
  drho = f.sum();
  u = {0, 0, 0};
  for (int q = 0; q < 19; ++q)
    for (int a = 0; a < 3; ++a) u[a] += d3q19::kE[q][a] * f[q];
  for (int a = 0; a < 3; ++a) u[a] += 0.5 * F[a];
}

Vec19 reference_mrt(const Vec19& f, const Vec3& F, const CollisionConfig& c) {
  const Mat19 M = moment_matrix();
  double drho;
  Vec3 u;
  velocity(f, F, drho, u);
  const MrtRates r = effective_mrt_rates(c);
  const double sn = 1.0 / c.tau;
  Vec19 s;
  s << 0, r.s_e, r.s_eps, 1, r.s_q, 1, r.s_q, 1, r.s_q, sn, r.s_pi, sn, r.s_pi, sn, sn, sn, r.s_m,
      r.s_m, r.s_m;
  const Vec19 m = M * f, meq = M * feq(drho, u), Fhat = M * guo_source(u, F);
  Vec19 dm;
  for (int k = 0; k < 19; ++k) dm[k] = -s[k] * (m[k] - meq[k]) + (1 - 0.5 * s[k]) * Fhat[k];
  return f + M.inverse() * dm;
}

Vec19 reference_trt(const Vec19& f, const Vec3& F, double lp, double lm) {
  double drho;
  Vec3 u;
  velocity(f, F, drho, u);
  const Vec19 eq = feq(drho, u), Q = guo_source(u, F);
  Vec19 out;
  for (int q = 0; q < 19; ++q) {
    const int o = d3q19::opposite(q);
    const double fp = 0.5 * (f[q] + f[o]), fm = 0.5 * (f[q] - f[o]);
    const double ep = 0.5 * (eq[q] + eq[o]), em = 0.5 * (eq[q] - eq[o]);
    const double qp = 0.5 * (Q[q] + Q[o]), qm = 0.5 * (Q[q] - Q[o]);
    out[q] = f[q] - lp * (fp - ep) - lm * (fm - em) + (1 - 0.5 * lp) * qp + (1 - 0.5 * lm) * qm;
  }
  return out;
}

// One collision through the real sweep: a single periodic cell pulls all 19 from itself.
template <class T>
Vec19 kernel_collide(const Vec19& f, const Vec3& F, const CollisionConfig& c) {
  FluidConfig cfg;
  cfg.shape = {1, 1, 1};
  cfg.collision = c;
  cfg.body_force = F;
  FluidLattice<T> lat(cfg);
  for (int q = 0; q < 19; ++q) lat.set_post_collision(0, 0, 0, q, T(f[q]));
  lat.step();
  Vec19 out;
  for (int q = 0; q < 19; ++q) out[q] = lat.post_collision(0, 0, 0, q);
  return out;
}

Vec19 random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-0.01, 0.01);
  Vec19 f = feq(d(rng), {3 * d(rng), 3 * d(rng), 3 * d(rng)});
  for (int q = 0; q < 19; ++q) f[q] += 0.1 * d(rng) * d3q19::weight(q);  // non-equilibrium
  return f;
}

}  // namespace

TEST(MrtBasis, RowsAreOrthogonalWithTheNormsTheKernelFolds) {
  const Mat19 M = moment_matrix();
  const Mat19 G = M * M.transpose();
  const double norms[19] = {19, 2394, 252, 10, 40, 10, 40, 10, 40, 36,
                            72, 12,   24,  4,  4,  4,  8,  8,  8};
  for (int a = 0; a < 19; ++a)
    for (int b = 0; b < 19; ++b) EXPECT_NEAR(G(a, b), a == b ? norms[a] : 0.0, 1e-12);
}

TEST(MrtBasis, EquilibriumMomentsAreTheIncompressibleOnes) {
  const Mat19 M = moment_matrix();
  const double drho = 0.013;
  const Vec3 u = {0.02, -0.05, 0.03};
  const Vec19 m = M * feq(drho, u);
  const double u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  EXPECT_NEAR(m[1], -11 * drho + 19 * u2, 1e-15);
  EXPECT_NEAR(m[2], 3 * drho - 5.5 * u2, 1e-15);
  EXPECT_NEAR(m[4], -2.0 / 3 * u[0], 1e-15);
  EXPECT_NEAR(m[9], 2 * u[0] * u[0] - u[1] * u[1] - u[2] * u[2], 1e-15);
  EXPECT_NEAR(m[10], -0.5 * m[9], 1e-15);
  EXPECT_NEAR(m[13], u[0] * u[1], 1e-15);
  EXPECT_NEAR(m[16], 0.0, 1e-15);
}

class CollisionKernel : public ::testing::TestWithParam<std::tuple<CollisionKind, bool, bool>> {};

TEST_P(CollisionKernel, MatchesLiteralReference) {
  const auto [kind, forced, magic] = GetParam();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    CollisionConfig c;
    c.kind = kind;
    c.tau = 0.51 + 1.5 * (trial / 20.0);
    c.trt_magic = 0.1 + 0.02 * trial;
    c.mrt_magic_q = magic;
    const Vec3 F = forced ? Vec3{1e-4, -2e-4, 3e-5} : Vec3{0, 0, 0};
    const Vec19 f = random_state(rng);
    Vec19 ref;
    if (kind == CollisionKind::mrt) {
      ref = reference_mrt(f, F, c);
    } else if (kind == CollisionKind::trt) {
      const TrtRates r = trt_rates(c);
      ref = reference_trt(f, F, r.plus, r.minus);
    } else {
      ref = reference_trt(f, F, 1 / c.tau, 1 / c.tau);
    }
    const Vec19 got_d = kernel_collide<double>(f, F, c);
    const Vec19 got_f = kernel_collide<float>(f, F, c);
    EXPECT_LT((got_d - ref).cwiseAbs().maxCoeff(), 1e-15) << "trial " << trial;
    EXPECT_LT((got_f - ref).cwiseAbs().maxCoeff(), 2e-8) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(AllOperators, CollisionKernel,
                         ::testing::Values(std::make_tuple(CollisionKind::bgk, false, false),
                                           std::make_tuple(CollisionKind::bgk, true, false),
                                           std::make_tuple(CollisionKind::trt, false, false),
                                           std::make_tuple(CollisionKind::trt, true, false),
                                           std::make_tuple(CollisionKind::mrt, false, false),
                                           std::make_tuple(CollisionKind::mrt, true, false),
                                           std::make_tuple(CollisionKind::mrt, true, true)));

TEST(CollisionKernel, MrtWithAllRatesEqualIsBgk) {
  CollisionConfig c;
  c.kind = CollisionKind::mrt;
  c.tau = 0.7;
  const double s = 1 / c.tau;
  c.mrt = {s, s, s, s, s};
  std::mt19937 rng(3);
  const Vec19 f = random_state(rng);
  const Vec3 F{2e-4, 1e-4, -1e-4};
  const Vec19 mrt = kernel_collide<double>(f, F, c);
  c.kind = CollisionKind::bgk;
  EXPECT_LT((mrt - kernel_collide<double>(f, F, c)).cwiseAbs().maxCoeff(), 1e-16);
}

TEST(CollisionKernel, ConservesMassAndGainsMomentumF) {
  std::mt19937 rng(11);
  const Vec3 F{1e-4, 2e-4, -3e-4};
  for (auto kind :
       {CollisionKind::bgk, CollisionKind::trt, CollisionKind::mrt, CollisionKind::rr}) {
    CollisionConfig c;
    c.kind = kind;
    const Vec19 f = random_state(rng);
    const Vec19 g = kernel_collide<double>(f, F, c);
    EXPECT_NEAR(g.sum(), f.sum(), 1e-17);
    for (int a = 0; a < 3; ++a) {
      double jf = 0, jg = 0;
      for (int q = 0; q < 19; ++q) jf += d3q19::kE[q][a] * f[q], jg += d3q19::kE[q][a] * g[q];
      EXPECT_NEAR(jg - jf, F[a], 1e-17) << settler::name_of(kind) << " axis " << a;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The recursive regularized operator (collision_rr.hpp) against its definition, written here
// with tensors and the Hermite polynomials of each direction instead of the kernel's per-pair
// folding.
namespace {

using Mat3 = Eigen::Matrix3d;

double H3(const d3q19::Vel& e, int a, int b, int c) {  // H_abc = e_a e_b e_c - cs^2 (sym)
  auto dl = [](int i, int j) { return i == j ? 1.0 : 0.0; };
  return e[a] * e[b] * e[c] - (e[a] * dl(b, c) + e[b] * dl(a, c) + e[c] * dl(a, b)) / 3.0;
}

// The triples (a, b, c) of the third-order coefficients D3Q19 carries: c_bba and c_cca.
constexpr int kTriples[3][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}};

struct RrParts {
  double drho;
  Vec3 u, j;
  Mat3 A;
};

RrParts rr_parts(const Vec19& f, const Vec3& F) {
  RrParts r;
  velocity(f, F, r.drho, r.u);
  r.j = {r.u[0] - 0.5 * F[0], r.u[1] - 0.5 * F[1], r.u[2] - 0.5 * F[2]};
  Mat3 Pi = Mat3::Zero();
  for (int q = 0; q < 19; ++q)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Pi(a, b) += d3q19::kE[q][a] * d3q19::kE[q][b] * f[q];
  Eigen::Vector3d u(r.u[0], r.u[1], r.u[2]);
  r.A = Pi - (r.drho / 3) * Mat3::Identity() - u * u.transpose();
  return r;
}

// The third-order coefficient c_bba: equilibrium u_b u_b u_a plus the kept a1_bba.
double c3(const RrParts& r, double keep, int b, int a) {
  const auto& u = r.u;
  return u[b] * u[b] * u[a] + keep * (2 * u[b] * r.A(a, b) + u[a] * r.A(b, b));
}

Vec19 reference_rr(const Vec19& f, const Vec3& F, const CollisionConfig& c) {
  const RrParts r = rr_parts(f, F);
  const double w = 1 / c.tau, wb = c.mrt.s_e;
  Eigen::Vector3d u(r.u[0], r.u[1], r.u[2]), Fv(F[0], F[1], F[2]);
  const Mat3 S = u * Fv.transpose() + Fv * u.transpose();
  const Mat3 I = Mat3::Identity();
  auto dev = [&](const Mat3& m) {
    Mat3 d = m - m.trace() / 3 * I;
    return d;
  };
  const Mat3 N = (1 - w) * dev(r.A) + (1 - w / 2) * dev(S) +
                 ((1 - wb) * r.A.trace() + (1 - wb / 2) * S.trace()) / 3 * I;
  const Mat3 U = u * u.transpose() + N;
  Vec19 out;
  for (int q = 0; q < 19; ++q) {
    const auto& e = d3q19::kE[q];
    double h2 = -U.trace() / 3, ep = 0, h3 = 0;
    for (int a = 0; a < 3; ++a) {
      ep += e[a] * (r.j[a] + F[a]);
      for (int b = 0; b < 3; ++b) h2 += e[a] * e[b] * U(a, b);
    }
    for (const auto& t : kTriples) {
      const int a = t[0], b = t[1], cc = t[2];
      const double P = H3(e, b, b, a) + H3(e, cc, cc, a), M = H3(e, b, b, a) - H3(e, cc, cc, a);
      const double s = c3(r, 1 - w, b, a) + c3(r, 1 - w, cc, a);
      const double d = c3(r, 1 - w, b, a) - c3(r, 1 - w, cc, a);
      h3 += 3 * P * s + M * d;
    }
    out[q] = d3q19::weight(q) * (r.drho + 3 * ep + 4.5 * h2 + 4.5 * h3);
  }
  return out;
}

}  // namespace

TEST(RecursiveRegularized, MatchesItsDefinition) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    CollisionConfig c;
    c.kind = CollisionKind::rr;
    c.tau = 0.5005 + 1.5 * (trial / 20.0);
    c.mrt.s_e = 0.6 + 0.06 * trial;
    const Vec3 F = trial % 2 ? Vec3{1e-4, -2e-4, 3e-5} : Vec3{0, 0, 0};
    const Vec19 f = random_state(rng);
    const Vec19 ref = reference_rr(f, F, c);
    EXPECT_LT((kernel_collide<double>(f, F, c) - ref).cwiseAbs().maxCoeff(), 1e-15) << trial;
    EXPECT_LT((kernel_collide<float>(f, F, c) - ref).cwiseAbs().maxCoeff(), 2e-8) << trial;
  }
}

// The definition's claims, checked on the populations the kernel returns: mass kept, momentum
// gains F, the second moments are BGK's when the bulk rate is BGK's, and each supported third
// moment is the coefficient put in (so the lattice's non-orthogonal H_bba are weighted right).
TEST(RecursiveRegularized, HasTheMomentsItClaims) {
  std::mt19937 rng(9);
  const Vec3 F{1e-4, 2e-4, -3e-4};
  for (int trial = 0; trial < 10; ++trial) {
    CollisionConfig c;
    c.kind = CollisionKind::rr;
    c.tau = 0.51 + 0.1 * trial;
    c.mrt.s_e = 1 / c.tau;
    const Vec19 f = random_state(rng);
    const Vec19 g = kernel_collide<double>(f, F, c);
    c.kind = CollisionKind::bgk;
    const Vec19 bgk = kernel_collide<double>(f, F, c);
    EXPECT_NEAR(g.sum(), f.sum(), 1e-17);
    for (int a = 0; a < 3; ++a) {
      double jf = 0, jg = 0;
      for (int q = 0; q < 19; ++q) jf += d3q19::kE[q][a] * f[q], jg += d3q19::kE[q][a] * g[q];
      EXPECT_NEAR(jg - jf, F[a], 1e-17) << "axis " << a;
      for (int b = 0; b < 3; ++b) {
        double pg = 0, pb = 0;
        for (int q = 0; q < 19; ++q) {
          const double ee = d3q19::kE[q][a] * d3q19::kE[q][b];
          pg += ee * g[q], pb += ee * bgk[q];
        }
        EXPECT_NEAR(pg, pb, 1e-16) << "Pi " << a << b;
      }
    }
    const RrParts r = rr_parts(f, F);
    for (const auto& t : kTriples) {
      const int a = t[0], b = t[1], cc = t[2];
      double mp = 0, mm = 0;
      for (int q = 0; q < 19; ++q) {
        const auto& e = d3q19::kE[q];
        mp += (H3(e, b, b, a) + H3(e, cc, cc, a)) * g[q];
        mm += (H3(e, b, b, a) - H3(e, cc, cc, a)) * g[q];
      }
      const double keep = 1 - 1 / c.tau;
      EXPECT_NEAR(mp, c3(r, keep, b, a) + c3(r, keep, cc, a), 1e-16) << "triple " << a;
      EXPECT_NEAR(mm, c3(r, keep, b, a) - c3(r, keep, cc, a), 1e-16) << "triple " << a;
    }
  }
}
