// The coupler's own unit tests: fidelity.refill (issue 37), one update of a body's cells between
// two coupler updates, to read what the refill wrote into each uncovered cell; the lattice frame
// of a refined level; fidelity.mass_return. (It moves a body beside fluid steps by hand, the one
// place outside engine/ that may: scripts/check-layers.sh.)
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/body_coupling.hpp"

using namespace settler;
using body::Vec3;

namespace {

lattice::FluidConfig periodic_box(int n) {
  lattice::FluidConfig cfg;
  cfg.shape = {n, n, n};
  cfg.collision.kind = lattice::CollisionKind::mrt;
  cfg.collision.tau = 0.6;
  return cfg;
}

}  // namespace

// fidelity.refill (issue 37): a cell the body uncovers is filled with the equilibrium at the
// wall's velocity there, and, by the paper's rule (eq 2.14), the non-equilibrium of a fluid
// neighbour on top. In a sheared fluid the two differ; with `equilibrium` the cell holds the
// equilibrium alone, at the wall's velocity.
TEST(Refill, TheEquilibriumRuleFillsAnUncoveredCellWithTheWallsEquilibriumAlone) {
  for (auto rule : {coupling::Refill::neighbour, coupling::Refill::equilibrium}) {
    const int n = 16;
    lattice::FluidLattice<double> fluid(periodic_box(n));
    fluid.initialize([&](int, int y, int) {
      return std::array<double, 4>{0, 0.03 * std::sin(2 * M_PI * y / n), 0, 0};
    });
    for (int s = 0; s < 3; ++s) fluid.step();  // the shear builds its non-equilibrium
    body::Pose p;
    p.position = Vec3(8.2, 7.9, 8.1);
    p.velocity = Vec3(0.7, 0, 0);
    p.angular_velocity = Vec3(0, 0, 0.01);
    std::vector<body::RigidBody> bodies;
    bodies.emplace_back(std::make_shared<body::Sphere>(6.0), 3.0, p);
    coupling::BodyCoupler<double> coupler(fluid, coupling::Interpolation::quadratic);
    coupler.set_refill(rule);
    coupler.update_geometry(bodies);
    const Vec3 before = bodies[0].pose().position;
    bodies[0].advance(Vec3::Zero(), Vec3::Zero(), 1.0, 0);
    coupler.update_geometry(bodies);
    const auto& b = bodies[0];
    int uncovered = 0;
    double off_equilibrium = 0, off_wall = 0;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Vec3 c(x + 0.5, y + 0.5, z + 0.5);
          if ((c - before).norm() >= 3.0 || (c - b.pose().position).norm() < 3.0) continue;
          ++uncovered;
          const std::size_t i = fluid.cell_index(x, y, z);
          const auto m = fluid.moments(i);
          const Vec3 u(m[1], m[2], m[3]), uw = b.velocity_at(c);
          off_wall = std::max(off_wall, (u - uw).norm());
          for (int q = 0; q < 19; ++q) {
            const auto& e = lattice::d3q19::kE[q];
            const double eu = Vec3(e[0], e[1], e[2]).dot(uw);
            const double feq = lattice::d3q19::weight(q) *
                               (m[0] + 3 * eu + 4.5 * eu * eu - 1.5 * uw.squaredNorm());
            off_equilibrium = std::max(off_equilibrium, std::abs(fluid.slot(q, i) - feq));
          }
        }
    ASSERT_GT(uncovered, 10);
    EXPECT_EQ(coupler.stats().refilled_cells, std::size_t(uncovered));
    if (rule == coupling::Refill::equilibrium) {
      EXPECT_LT(off_equilibrium, 1e-15);
      EXPECT_LT(off_wall, 1e-15);
    } else {
      EXPECT_GT(off_equilibrium, 1e-5);  // the neighbour's non-equilibrium, copied
    }
  }
}

// The lattice frame (issue 36): a refined run's finest level is a window of the domain, its
// cell (x, y, z) the bodies' cell origin + (x, y, z). The coupling must not see where the window
// lies, and a window moved under resting bodies (reframe) must leave them as they were.
namespace {

struct Framed {
  lattice::FluidLattice<double> fluid;
  std::vector<body::RigidBody> bodies;
  coupling::BodyCoupler<double> coupler;
  std::vector<coupling::Wrench> wrenches;
  Framed(int n, const std::array<long, 3>& origin)
      : fluid(periodic_box(n)), coupler(fluid, coupling::Interpolation::quadratic) {
    coupling::LatticeFrame frame;
    frame.origin = origin;
    frame.period = {n, n, n};
    coupler.reframe(frame, bodies);  // nothing placed yet: only the frame is set
    // A shear and a swirl given in the bodies' coordinates, whatever the window.
    fluid.initialize([&](int x, int y, int z) {
      const double k = 2 * M_PI / n, X = x + origin[0], Y = y + origin[1], Z = z + origin[2];
      return std::array<double, 4>{0.001 * std::cos(k * Z), 0.03 * std::sin(k * Y),
                                   0.01 * std::sin(k * X) * std::cos(k * Z),
                                   0.005 * std::cos(k * X)};
    });
    body::Pose p;
    p.position = Vec3(10.3, 11.7, 9.6);
    p.velocity = Vec3(0.02, -0.03, 0.01);
    p.angular_velocity = Vec3(0.001, 0, 0.002);
    bodies.emplace_back(std::make_shared<body::Sphere>(7.0), 3.0, p);
    coupler.update_geometry(bodies);
  }
  void apply() {
    wrenches.assign(1, {});
    coupler.apply(bodies, wrenches);
  }
  // The window moved by d cells: each cell now holds what the cell d further along held.
  void roll(const std::array<long, 3>& d, int n) {
    std::vector<double> f(static_cast<std::size_t>(n) * n * n * 19);
    const auto at = [n](long x, long y, long z) {
      const auto w = [n](long c) { return static_cast<std::size_t>(((c % n) + n) % n); };
      return ((w(z) * n + w(y)) * n + w(x)) * 19;
    };
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          for (int q = 0; q < 19; ++q) f[at(x, y, z) + q] = fluid.post_collision(x, y, z, q);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          for (int q = 0; q < 19; ++q)
            fluid.set_post_collision(x, y, z, q, f[at(x + d[0], y + d[1], z + d[2]) + q]);
  }
};

}  // namespace

TEST(LatticeFrame, TheCouplingDoesNotSeeWhereTheWindowLies) {
  const int n = 24;
  Framed home(n, {0, 0, 0}), away(n, {5, -7, 13});
  home.apply();
  away.apply();
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(home.coupler.stats().links_by_order[k], away.coupler.stats().links_by_order[k]);
  EXPECT_GT(home.wrenches[0].force.norm(), 1e-3);
  EXPECT_LT((home.wrenches[0].force - away.wrenches[0].force).norm(), 1e-13);
  EXPECT_LT((home.wrenches[0].torque - away.wrenches[0].torque).norm(), 1e-12);
}

TEST(LatticeFrame, AWindowMovedUnderTheBodiesLeavesThemAsTheyWere) {
  const int n = 24;
  Framed still(n, {0, 0, 0}), moved(n, {0, 0, 0});
  // Move the window 2 cells along y and -2 along z (a refined box's move by one coarse cell).
  const std::array<long, 3> d{0, 2, -2};
  moved.roll(d, n);
  coupling::LatticeFrame frame = moved.coupler.frame();
  for (int a = 0; a < 3; ++a) frame.origin[a] += d[a];
  moved.coupler.reframe(frame, moved.bodies);
  EXPECT_EQ(still.coupler.stats().solid_cells, moved.coupler.stats().solid_cells);
  // The solid cells are where the body is, in the moved window's cells.
  int misplaced = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t a = still.fluid.cell_index(x, y, z);
        const int X = ((x - int(d[0])) % n + n) % n, Y = ((y - int(d[1])) % n + n) % n,
                  Z = ((z - int(d[2])) % n + n) % n;
        misplaced += still.fluid.is_fluid_index(a) !=
                     moved.fluid.is_fluid_index(moved.fluid.cell_index(X, Y, Z));
      }
  EXPECT_EQ(misplaced, 0);
  still.apply();
  moved.apply();
  EXPECT_LT((still.wrenches[0].force - moved.wrenches[0].force).norm(), 1e-13);
  // And the next move of the body covers and refills the same cells, with the same impulses.
  for (auto* f : {&still, &moved}) {
    f->bodies[0].advance(Vec3::Zero(), Vec3::Zero(), 40.0, 0);
    f->coupler.update_geometry(f->bodies);
  }
  EXPECT_GT(still.coupler.stats().refilled_cells, 10u);
  EXPECT_EQ(still.coupler.stats().refilled_cells, moved.coupler.stats().refilled_cells);
  EXPECT_GT(still.coupler.impulses()[0].force.norm(), 1e-4);
  EXPECT_LT((still.coupler.impulses()[0].force - moved.coupler.impulses()[0].force).norm(), 1e-13);
}

// fidelity.mass_return: how the coupler puts back the mass a moving body's links, covering and
// refilling took from the fluid. Three copies of one sheared fluid with one moving sphere, the
// mass kept (rest, equilibrium) or not: both rules put all of it back, in the fluid through the
// next step's streaming, with no momentum; the equilibrium rule with a fraction of the rest
// rule's non-equilibrium (the incompressible equilibrium's density enters as w_q drho alone).
namespace {

struct Copy {
  lattice::FluidLattice<double> fluid;
  std::vector<body::RigidBody> bodies;
  coupling::BodyCoupler<double> coupler;
  explicit Copy(const lattice::FluidConfig& cfg)
      : fluid(cfg), coupler(fluid, coupling::Interpolation::quadratic) {}
};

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
    // Sums over 4 096 cells of momenta near 0.04: a few ulps each comes to 1e-13.
    for (int k = 1; k < 4; ++k) EXPECT_NEAR(t[k], t_off[k], 1e-12) << k;
  }
}
