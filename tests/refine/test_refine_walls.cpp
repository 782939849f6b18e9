// The refined box against a resting wall (engine/refine/, issue 36): the fine level holds the
// wall itself, so the box may reach it. What must hold there as anywhere: mass to round-off (a
// content counted twice or lost beside the wall would show at once), the channel flow at
// second order, and a body falling beside the wall as on the uniform lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fall_checks.hpp"
#include "refine/two_level.hpp"
#include "refine_cases.hpp"
#include "refined_bodies.hpp"

namespace settler {
namespace {

using refine::RefinedBox;

validation::RefineOptions in_closed_box(const RefinedBox& box) {
  validation::RefineOptions o;
  o.tau = 0.6;
  o.box = box;
  return o;
}

double relative_drift(const validation::MassResult& r) {
  return r.max_abs_drift / std::max(1.0, r.sum_abs_f);
}

TEST(RefineWalls, MassIsConservedToRoundOffWithTheBoxAgainstTheWalls) {
  // Against x_lo, 2 cells from z_lo; against x_lo and z_lo (an edge of two walls, where a
  // content may turn twice); in the corner of three walls; against x_hi; across the whole
  // width, wall to wall. The lid (z_hi) moves along x and y, and keeps the flow alive.
  for (const RefinedBox& box : {RefinedBox{{0, 3, 2}, {6, 9, 7}}, RefinedBox{{0, 3, 0}, {6, 9, 7}},
                                RefinedBox{{0, 0, 0}, {5, 5, 5}}, RefinedBox{{7, 3, 2}, {12, 9, 7}},
                                RefinedBox{{0, 3, 2}, {12, 9, 7}}}) {
    const auto r = validation::refined_closed_box_mass(12, 400, in_closed_box(box));
    EXPECT_GT(r.final_max_speed, 1e-3);
    EXPECT_LT(relative_drift(r), 1e-13)
        << "box from (" << box.lo[0] << ", " << box.lo[1] << ", " << box.lo[2] << ")";
  }
}

TEST(RefineWalls, MassIsConservedToRoundOffWhileTheBoxMovesToAndFromTheWall) {
  // Every 7 coarse steps the box moves from the wall and back (lo 0, 2, 0, ...: never one cell
  // from it), and, against the wall, grows and shrinks along y.
  auto o = in_closed_box(RefinedBox{{0, 3, 3}, {5, 8, 8}});
  o.move_every = 7;
  o.move_axis = 0;
  EXPECT_LT(relative_drift(validation::refined_closed_box_mass(12, 300, o)), 1e-13);
  o.move_axis = 1;  // along the wall, the fine field shifted in place
  EXPECT_LT(relative_drift(validation::refined_closed_box_mass(12, 300, o)), 1e-13);
  o.resize = true;
  EXPECT_LT(relative_drift(validation::refined_closed_box_mass(12, 300, o)), 1e-13);
}

TEST(RefineWalls, BetweenTwoWallsTheBoxJumpsOverThePlacesOneCellFromEither) {
  lattice::FluidConfig c;
  c.shape = {12, 12, 12};
  c.collision.tau = 0.6;
  c.boundaries = lattice::DomainBoundaries::closed_box();
  // 9 cells of 12 between resting walls: only lo 0 and lo 3 keep it off "one cell from a wall".
  refine::TwoLevelLattice<double> two(c, RefinedBox{{0, 3, 3}, {9, 8, 8}});
  two.initialize([](double, double, double) { return std::array<double, 4>{0.001, 0, 0, 0}; });
  const double m0 = two.total_mass();
  two.move_box(0, 1);
  EXPECT_EQ(two.box().lo[0], 3);
  two.step();
  two.move_box(0, -1);
  EXPECT_EQ(two.box().lo[0], 0);
  EXPECT_NEAR(two.total_mass(), m0, 1e-15);
  // 11 of 12 fit nowhere, and box_around says so; 10 fit at lo 0 or 2.
  EXPECT_THROW(refine::box_around({6, 6, 6}, {11, 4, 4}, c), std::invalid_argument);
  EXPECT_EQ(refine::box_around({6, 6, 6}, {10, 4, 4}, c).lo[0], 0);  // lo 1 snapped to the wall
  EXPECT_EQ(refine::box_around({7, 6, 6}, {10, 4, 4}, c).lo[0], 2);
}

validation::RefineOptions trt_from_wall(int gap) {
  validation::RefineOptions o;
  o.kind = lattice::CollisionKind::trt;
  o.tau = 0.6;
  o.wall_gap = gap;
  return o;
}

TEST(RefineWalls, PoiseuilleWithTheBoxAtTheWallConvergesAtSecondOrder) {
  // TRT with its magic 3/16 is exact for this channel on a uniform lattice, walls included:
  // what is left is the interface's error, and where its faces meet the wall.
  {
    const int gap = 0;
    const auto o = trt_from_wall(gap);
    const std::vector<validation::RefinedProfileError> runs{validation::refined_poiseuille(8, o),
                                                            validation::refined_poiseuille(16, o)};
    EXPECT_GE(validation::convergence_order(runs), 1.8)
        << "gap " << gap << ": " << runs[0].l2 << " " << runs[1].l2;
    EXPECT_LT(runs[1].l2, 2e-3) << "gap " << gap;
  }
}

TEST(RefinedBodies, ASphereFallingBesideAWallFallsAsOnTheUniformLattice) {
  const auto s = validation::sphere_beside_wall_scene(6, 2000, testing::fall_options());
  const auto r = validation::refined_fall(s);
  testing::expect_falls_as_on_the_uniform_lattice(r);
  EXPECT_EQ(r.refined.least_box_x, 0);  // the box reached the wall
}

}  // namespace
}  // namespace settler
