// Interpolated bounce-back and momentum exchange on a fixed sphere in a periodic array, against
// Zick & Homsy (1982): the quadratic scheme converges at about second order, simple bounce-back
// does not converge regularly, and the momentum-exchange force balances the driving force.
#include <gtest/gtest.h>

#include <cstdio>

#include "body_cases.hpp"

using namespace settler;
using namespace settler::validation;

TEST(SphereArrayDrag, QuadraticBounceBackConvergesFasterThanSimple) {
  CaseOptions o;
  o.kind = lattice::CollisionKind::trt;  // Lambda = 3/16: the wall sits where q says
  std::vector<AveragedDrag> quad, simple;
  for (int n : {12, 16, 24}) {
    quad.push_back(averaged_sphere_array_drag(n, 0.125, coupling::Interpolation::quadratic, o, 2));
    simple.push_back(averaged_sphere_array_drag(n, 0.125, coupling::Interpolation::simple, o, 2));
    for (const auto& r : quad.back().runs) {
      EXPECT_NEAR(r.balance, 1.0, 1e-6) << "momentum exchange vs applied force";
      EXPECT_GT(r.links[2], 0u);
    }
    for (const auto& r : simple.back().runs) EXPECT_EQ(r.links[1] + r.links[2], 0u);
  }
  EXPECT_GE(averaged_drag_order(quad), 1.6);
  EXPECT_GT(averaged_drag_order(quad), averaged_drag_order(simple) + 0.5);
  EXPECT_LT(quad.back().max_error, 0.02);
}

TEST(SphereArrayDrag, ReferenceTableIsGuarded) {
  EXPECT_DOUBLE_EQ(zick_homsy_simple_cubic(0.125), 4.292);
  EXPECT_THROW(zick_homsy_simple_cubic(0.2), std::invalid_argument);
}

// Moving boundary, refilling and the Galilean-invariant momentum exchange together: a sphere
// translating at 0.01 through the same array feels the fixed array's drag.
TEST(SphereArrayDrag, TranslatingSphereFeelsTheFixedDrag) {
  for (auto kind : {lattice::CollisionKind::trt, lattice::CollisionKind::mrt}) {
    CaseOptions o;
    o.kind = kind;
    const auto r = moving_sphere_drag(12, 0.125, 0.01, o);
    EXPECT_TRUE(r.healthy);
    EXPECT_GE(r.travelled, 20.0);
    EXPECT_GT(r.refilled, 1000u);
    EXPECT_LT(r.rel_difference, 0.02) << r.k_moving << " vs " << r.k_fixed;
    EXPECT_LT(std::abs(r.mass_drift), 1e-12);  // the scene's mass return: round-off
    std::printf("%s: K moving %.4f, fixed %.4f (%.2f %%), %zu cells refilled, mass drift %.1e\n",
                name_of(kind).c_str(), r.k_moving, r.k_fixed, 100 * r.rel_difference, r.refilled,
                r.mass_drift);
  }
}
