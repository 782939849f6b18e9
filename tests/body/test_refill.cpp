// fidelity.refill (issue 37), the coupler's own unit test: one update of a body's cells between
// two coupler updates, to read what the refill wrote into each uncovered cell. (It moves a body
// beside fluid steps by hand, the one place outside engine/ that may: scripts/check-layers.sh.)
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
