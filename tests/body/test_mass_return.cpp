// fidelity.mass_return: how the coupler puts back the mass a moving body's links, covering and
// refilling took from the fluid. Three copies of one sheared fluid with one moving sphere, the
// mass kept (rest, equilibrium) or not: both rules put all of it back, in the fluid through the
// next step's streaming, with no momentum; the equilibrium rule with a fraction of the rest
// rule's non-equilibrium (the incompressible equilibrium's density enters as w_q drho alone).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/body_coupling.hpp"

using namespace settler;
using body::Vec3;

namespace {

struct Copy {
  lattice::FluidLattice<double> fluid;
  std::vector<body::RigidBody> bodies;
  coupling::BodyCoupler<double> coupler;
  explicit Copy(const lattice::FluidConfig& cfg)
      : fluid(cfg), coupler(fluid, coupling::Interpolation::quadratic) {}
};

lattice::FluidConfig periodic_box(int n) {
  lattice::FluidConfig cfg;
  cfg.shape = {n, n, n};
  cfg.collision.kind = lattice::CollisionKind::rr;
  cfg.collision.tau = 0.55;
  return cfg;
}

// The incompressible equilibrium of a cell's own drho and j, population q.
double equilibrium(const std::array<double, 4>& m, int q) {
  const auto& e = lattice::d3q19::kE[q];
  const Vec3 u(m[1], m[2], m[3]);
  const double eu = Vec3(e[0], e[1], e[2]).dot(u);
  return lattice::d3q19::weight(q) * (m[0] + 3 * eu + 4.5 * eu * eu - 1.5 * u.squaredNorm());
}

}  // namespace

TEST(MassReturn, PutsTheBalanceBackWithoutMomentumAndTheEquilibriumRuleNearEquilibrium) {
  const int n = 16;
  const auto cfg = periodic_box(n);
  Copy off(cfg), rest(cfg), eq(cfg);
  rest.coupler.set_mass_return(coupling::MassReturn::rest);
  eq.coupler.set_mass_return(coupling::MassReturn::equilibrium);
  off.coupler.set_conserve_mass(false);
  std::array<double, 3> before{};  // non-equilibrium added, summed, per copy, before the step
  std::array<Copy*, 3> copies{&off, &rest, &eq};
  for (int k = 0; k < 3; ++k) {
    Copy* c = copies[k];
    // A flow through the lattice with a shear on it, so that the links do not conserve mass.
    c->fluid.initialize([&](int, int y, int z) {
      return std::array<double, 4>{0, 0.04 + 0.02 * std::sin(2 * M_PI * y / n), 0.01,
                                   0.005 * std::cos(2 * M_PI * z / n)};
    });
    for (int s = 0; s < 3; ++s) c->fluid.step();
    body::Pose p;
    p.position = Vec3(8.2, 7.9, 8.1);
    p.velocity = Vec3(0.03, 0.01, 0);
    c->bodies.emplace_back(std::make_shared<body::Sphere>(6.0), 3.0, p);
    c->coupler.update_geometry(c->bodies);
    c->bodies[0].advance(Vec3::Zero(), Vec3::Zero(), 1.0, 0);  // a cell and more: it refills
    c->coupler.update_geometry(c->bodies);
    std::vector<coupling::Wrench> w;
    c->coupler.apply(c->bodies, w);
    if (k == 0) continue;
    // Over what each cell sends on into the fluid: the pairs of directions whose both
    // neighbours are fluid (a population heading into the body has been read by its link).
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          if (!off.fluid.is_fluid(x, y, z)) continue;
          const std::size_t i = c->fluid.cell_index(x, y, z);
          const auto a = off.fluid.moments(i), b = c->fluid.moments(i);
          for (int q = 0; q < lattice::d3q19::kQ; ++q) {
            const auto& e = lattice::d3q19::kE[q];
            const auto fluid_at = [&](int s) {
              const auto w = [n](int v) { return ((v % n) + n) % n; };
              return off.fluid.is_fluid(w(x + s * e[0]), w(y + s * e[1]), w(z + s * e[2]));
            };
            if (!fluid_at(1) || !fluid_at(-1)) continue;
            const double neq_off = off.fluid.slot(q, i) - equilibrium(a, q);
            const double neq = c->fluid.slot(q, i) - equilibrium(b, q);
            before[k] += std::abs(neq - neq_off);
          }
        }
  }
  const double returned = eq.coupler.stats().mass_returned;
  ASSERT_GT(std::abs(returned), 1e-6);  // there is a balance to put back
  EXPECT_EQ(rest.coupler.stats().mass_returned, returned);
  EXPECT_EQ(off.coupler.stats().mass_returned, 0.0);
  EXPECT_LT(before[2], 0.5 * before[1]) << before[2] << " vs " << before[1];

  // One step streams what was put back: none of it may head into the body and be lost there.
  for (Copy* c : copies) c->fluid.step();
  const auto totals = [n](const Copy& c) {
    std::array<double, 4> t{};
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          if (!c.fluid.is_fluid(x, y, z)) continue;
          const auto m = c.fluid.moments(c.fluid.cell_index(x, y, z));
          for (int k = 0; k < 4; ++k) t[k] += m[k];
        }
    return t;
  };
  const auto t_off = totals(off);
  for (const Copy* c : {&rest, &eq}) {
    const auto t = totals(*c);
    EXPECT_NEAR(t[0] - t_off[0], returned, 1e-12) << (c == &eq ? "equilibrium" : "rest");
    for (int k = 1; k < 4; ++k) EXPECT_NEAR(t[k], t_off[k], 1e-13) << k;
  }
}
