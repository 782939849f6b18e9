// The two-level lattice (engine/refine/two_level.hpp): what the coupling must keep exactly
// (mass, a uniform flow, a mirror symmetry), what it must get right to the order of the method
// (Poiseuille, Couette and Taylor-Green across the interface), and the boxes it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "fall_checks.hpp"
#include "refine/two_level.hpp"
#include "refine_cases.hpp"
#include "refined_bodies.hpp"
#include "scene/reynolds_control.hpp"
#include "scene/simulation.hpp"

namespace settler {
namespace {

using lattice::FluidConfig;
using refine::RefinedBox;
using refine::TwoLevelLattice;

// The largest difference of the moments from u over the fine cells of a 4^3 box and the coarse
// cells of an n^3 lattice outside it.
double departure_from_uniform(const TwoLevelLattice<double>& two, const std::array<double, 4>& u,
                              int n) {
  double worst = 0;
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        const auto m = two.fine_moments(x, y, z);
        for (int a = 0; a < 4; ++a) worst = std::max(worst, std::abs(m[a] - u[a]));
      }
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (two.refined(x, y, z)) continue;
        const auto m = two.coarse().macroscopic_at(x, y, z);
        for (int a = 0; a < 4; ++a) worst = std::max(worst, std::abs(m[a] - u[a]));
      }
  return worst;
}

FluidConfig periodic_box(int n) {
  FluidConfig c;
  c.shape = {n, n, n};
  c.collision.tau = 0.8;
  return c;
}

TEST(Refine, TheFineLevelHasTwiceTheCellsAndTheAcousticallyScaledTauAndForce) {
  FluidConfig c = periodic_box(12);
  c.collision.tau = 0.56;
  c.body_force = {0, 1e-5, 0};
  const auto f = refine::fine_config(c, RefinedBox{{2, 3, 4}, {6, 9, 10}});
  EXPECT_EQ(f.shape.nx, 2 * 4 + 4);
  EXPECT_EQ(f.shape.ny, 2 * 6 + 4);
  EXPECT_EQ(f.shape.nz, 2 * 6 + 4);
  EXPECT_NEAR(f.collision.tau - 0.5, 2 * (0.56 - 0.5), 1e-15);
  EXPECT_DOUBLE_EQ(f.body_force[1], 0.5e-5);
}

FluidConfig walled_in_x(int n) {
  FluidConfig c = periodic_box(n);
  c.boundaries.faces[lattice::x_lo].kind = lattice::FaceKind::wall;
  c.boundaries.faces[lattice::x_hi].kind = lattice::FaceKind::wall;
  return c;
}

TEST(Refine, ABoxTooNearAFaceOtherThanARestingWallTooLargeOrEmptyIsRefusedWithTheAxisNamed) {
  FluidConfig c = walled_in_x(12);
  c.boundaries.faces[lattice::x_hi].velocity = {0, 0.01, 0};  // a moving wall
  // The fine level holds a resting wall itself (test_refine_walls.cpp): the box may reach it.
  EXPECT_NO_THROW(refine::validate(RefinedBox{{0, 4, 4}, {8, 8, 8}}, c));
  EXPECT_THROW(refine::validate(RefinedBox{{-1, 4, 4}, {8, 8, 8}}, c), std::invalid_argument);
  // One cell from it, the shell would lie along it over a whole face of the box.
  try {
    refine::validate(RefinedBox{{1, 4, 4}, {8, 8, 8}}, c);
    FAIL() << "a box 1 cell from the resting x wall was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one cell from a wall"), std::string::npos) << e.what();
  }
  // A moving wall it must keep 2 cells from.
  try {
    refine::validate(RefinedBox{{4, 4, 4}, {11, 8, 8}}, c);
    FAIL() << "a box 1 cell from the moving x wall was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("along x"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("resting wall"), std::string::npos) << e.what();
  }
  EXPECT_THROW(refine::validate(RefinedBox{{4, 4, 6}, {8, 8, 6}}, c), std::invalid_argument);
  EXPECT_NO_THROW(refine::validate(RefinedBox{{2, 2, 2}, {10, 10, 10}}, c));
  // Along a periodic axis the box may cross the face, but it must leave room for its shell
  // and the shell's neighbours.
  EXPECT_NO_THROW(refine::validate(RefinedBox{{4, 10, 0}, {8, 16, 6}}, c));
  try {
    refine::validate(RefinedBox{{4, 0, 4}, {8, 9, 8}}, c);
    FAIL() << "a box of 9 cells along a periodic axis of 12 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("periodic axis y"), std::string::npos) << e.what();
  }
}

TEST(Refine, TrtNearTauOneHalfIsRefusedWithTheOperatorsThatWorkNamed) {
  FluidConfig c = periodic_box(12);
  c.collision.kind = lattice::CollisionKind::trt;
  c.collision.tau = 0.52;
  try {
    TwoLevelLattice<float> two(c, RefinedBox{{4, 4, 4}, {8, 8, 8}});
    FAIL() << "TRT at tau 0.52 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use mrt or rr"), std::string::npos) << e.what();
  }
  c.collision.kind = lattice::CollisionKind::mrt;
  EXPECT_NO_THROW(TwoLevelLattice<float>(c, RefinedBox{{4, 4, 4}, {8, 8, 8}}));
}

TEST(Refine, AUniformFlowCrossesTheInterfaceUnchanged) {
  // The equilibrium of a uniform flow is the same on both levels, so nothing at the interface
  // may disturb it: every leaf cell keeps the velocity to round-off.
  TwoLevelLattice<double> two(periodic_box(10), RefinedBox{{3, 3, 3}, {7, 7, 7}});
  const std::array<double, 4> u{0.0, 0.03, -0.02, 0.01};
  two.initialize([&](double, double, double) { return u; });
  for (int s = 0; s < 30; ++s) two.step();
  EXPECT_LT(departure_from_uniform(two, u, 10), 1e-15);
}

TEST(Refine, MassIsConservedToRoundOffInAClosedBox) {
  for (auto c : {refine::Coupling::shifted, refine::Coupling::shifted_eq}) {
    validation::RefineOptions o;
    o.coupling = c;
    const auto r = validation::refined_closed_box_mass(8, 600, o);
    EXPECT_GT(r.final_max_speed, 1e-3);  // the lid keeps the flow alive
    EXPECT_LT(r.max_abs_drift, 1e-13 * std::max(1.0, r.sum_abs_f)) << r.max_abs_drift;
  }
}

TEST(Refine, AFlowMirroredAboutTheBoxsMidplaneStaysMirrored) {
  // The coupling's tables are built by loops; a choice made in loop order would break a
  // symmetry the geometry has. A swirl odd in x about the box's centre plane must stay so.
  for (auto coupling : {refine::Coupling::shifted, refine::Coupling::shifted_eq}) {
    TwoLevelLattice<double> two(periodic_box(12), RefinedBox{{4, 3, 5}, {8, 9, 8}}, coupling);
    two.initialize([](double x, double y, double z) {
      const double X = (x - 6) / 12 * 2 * M_PI, Y = y / 12 * 2 * M_PI, Z = z / 12 * 2 * M_PI;
      return std::array<double, 4>{
          0.002 * std::cos(X) * std::sin(Z), 0.02 * std::sin(X) * std::cos(Y),
          0.02 * std::cos(X) * std::sin(Y) * std::cos(Z), 0.01 * std::cos(X)};
    });
    for (int s = 0; s < 40; ++s) two.step();
    double worst = 0;
    for (int z = 0; z < 6; ++z)
      for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 4; ++x) {
          const auto a = two.fine_moments(x, y, z), b = two.fine_moments(7 - x, y, z);
          worst = std::max({worst, std::abs(a[0] - b[0]), std::abs(a[1] + b[1]),
                            std::abs(a[2] - b[2]), std::abs(a[3] - b[3])});
        }
    EXPECT_LT(worst, 1e-15) << name_of(coupling);
  }
}

TEST(Refine, TheThreadCountChangesNoDigit) {
  // Each thread takes a share of the shell's cells for every direction: a cell's rest
  // population must gather the conversions in the same order whatever the shares.
  for (auto coupling : {refine::Coupling::shifted, refine::Coupling::shifted_eq}) {
    const auto run = [coupling](int threads) {
      omp_set_num_threads(threads);
      TwoLevelLattice<double> two(periodic_box(12), RefinedBox{{3, 4, 3}, {9, 8, 7}}, coupling);
      two.initialize([](double x, double y, double z) {
        const double k = 2 * M_PI / 12;
        return std::array<double, 4>{
            0.01 * std::sin(k * z), 0.02 * std::sin(k * x) * std::cos(k * y),
            -0.02 * std::cos(k * x) * std::sin(k * y), 0.01 * std::cos(k * z)};
      });
      for (int s = 0; s < 12; ++s) two.step();
      std::vector<double> f;
      for (const auto* level : {&two.coarse(), &two.fine()}) {
        const auto& g = level->shape();
        for (int z = 0; z < g.nz; ++z)
          for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x)
              for (int q = 0; q < lattice::d3q19::kQ; ++q)
                f.push_back(level->post_collision(x, y, z, q));
      }
      return f;
    };
    const int before = omp_get_max_threads();
    const auto one = run(1), two = run(2), three = run(3);
    omp_set_num_threads(before);
    EXPECT_TRUE(one == two) << name_of(coupling);
    EXPECT_TRUE(one == three) << name_of(coupling);
  }
}

// The channel flows of issue 36's stage a: second order across the interface (>= 1.8), with
// TRT (whose uniform lattice is exact for both, so what is measured is the interface's error).
std::vector<validation::RefinedProfileError> two_resolutions(
    validation::RefinedProfileError (*run)(int, const validation::RefineOptions&),
    const validation::RefineOptions& o) {
  return {run(8, o), run(16, o)};
}

validation::RefineOptions trt_at(double tau) {
  validation::RefineOptions o;
  o.kind = lattice::CollisionKind::trt;
  o.tau = tau;
  return o;
}

// Both shifted couplings (shifted_eq's leaving shift comes from the fine cells' equilibria).
void expect_second_order(validation::RefinedProfileError (*run)(int,
                                                                const validation::RefineOptions&),
                         double largest_l2_at_16) {
  for (auto c : {refine::Coupling::shifted, refine::Coupling::shifted_eq}) {
    auto o = trt_at(0.6);
    o.coupling = c;
    const auto runs = two_resolutions(run, o);
    EXPECT_GE(validation::convergence_order(runs), 1.8) << runs[0].l2 << " " << runs[1].l2;
    EXPECT_LT(runs[1].l2, largest_l2_at_16) << name_of(c);
  }
}

TEST(Refine, PoiseuilleAcrossTheInterfaceConvergesAtSecondOrder) {
  expect_second_order(validation::refined_poiseuille, 2e-3);
}

TEST(Refine, CouetteAcrossTheInterfaceConvergesAtSecondOrder) {
  expect_second_order(validation::refined_couette, 5e-4);
}

TEST(Refine, WithoutTheHalfCellShiftTheInterfaceDoesNotConverge) {
  // What the shift is for: copying contents alike (plain) leaves an error of the size of the
  // non-equilibrium part that does not fall with N; the linear reconstruction alone halves it.
  auto o = trt_at(0.6);
  o.coupling = refine::Coupling::plain;
  const auto plain = two_resolutions(validation::refined_couette, o);
  EXPECT_LT(validation::convergence_order(plain), 0.5);
  EXPECT_GT(plain[1].l2, 5e-3);
}

TEST(Refine, TaylorGreenDecaysAtTheViscousRateWithTheFineBoxInTheMiddle) {
  validation::RefineOptions o;
  o.tau = 0.6;
  const auto r = validation::refined_taylor_green(16, o);
  EXPECT_LT(r.rel_error, 1e-2) << r.measured_rate << " against " << r.expected_rate;
}

// The box moving (stage b): a move between coarse steps, one coarse cell at a time.
void move_around(TwoLevelLattice<double>& two, int s) {
  static const int moves[][2] = {{0, 1}, {1, 1}, {2, -1}, {0, -1}, {1, -1}, {2, 1}};
  const auto& m = moves[(s / 5) % 6];
  two.move_box(m[0], m[1]);
}

TEST(RefineMoving, AUniformFlowStaysUniformWhileTheBoxMoves) {
  TwoLevelLattice<double> two(periodic_box(12), RefinedBox{{4, 4, 4}, {8, 8, 8}});
  const std::array<double, 4> u{0.0, 0.03, -0.02, 0.01};
  two.initialize([&](double, double, double) { return u; });
  for (int s = 0; s < 60; ++s) {
    two.step();
    if (s % 5 == 4) move_around(two, s);
  }
  EXPECT_LT(departure_from_uniform(two, u, 12), 1e-15);
  EXPECT_EQ(two.box().lo[0], 4);  // the moves come back
}

// A closed n^3 box with a lid moving along x and y, tau 0.6, a box of coarse cells refined in
// it, and a swirl with a density wave in the fluid: where the mass tests start.
TwoLevelLattice<double> closed_box_with_swirl(int n, const RefinedBox& box) {
  FluidConfig c;
  c.shape = {n, n, n};
  c.collision.tau = 0.6;
  c.boundaries = lattice::DomainBoundaries::closed_box();
  c.boundaries.faces[lattice::z_hi].velocity = {0.05, 0.02, 0};
  TwoLevelLattice<double> two(c, box);
  two.initialize([n](double x, double y, double z) {
    const double k = M_PI / n;
    return std::array<double, 4>{0.01 * std::cos(k * x) * std::cos(k * y),
                                 0.03 * std::sin(k * x) * std::cos(k * y) * std::sin(k * z),
                                 -0.03 * std::cos(k * x) * std::sin(k * y) * std::sin(k * z), 0};
  });
  return two;
}

TEST(RefineMoving, MassIsConservedToRoundOffWhileTheBoxMoves) {
  auto two = closed_box_with_swirl(12, RefinedBox{{4, 4, 4}, {8, 8, 8}});
  const double m0 = two.total_mass();
  double drift = 0;
  for (int s = 0; s < 300; ++s) {
    two.step();
    if (s % 5 == 4) move_around(two, s);
    drift = std::max(drift, std::abs(two.total_mass() - m0));
  }
  EXPECT_LT(drift, 1e-13);
  EXPECT_THROW(two.move_box(0, 7), std::invalid_argument);
  // The x_lo wall rests: the box goes to it (lo 0) and no further. The lid (z_hi) moves: the
  // box keeps 2 cells from it.
  for (int s = 0; s < 2; ++s) two.move_box(0, -1);
  EXPECT_EQ(two.box().lo[0], 2);
  two.move_box(0, -1);  // not to 1 but on to the wall
  EXPECT_EQ(two.box().lo[0], 0);
  EXPECT_EQ(two.box().hi[0], 4);
  EXPECT_THROW(two.move_box(0, -1), std::invalid_argument);
  for (int s = 0; s < 2; ++s) two.move_box(2, 1);
  EXPECT_EQ(two.box().hi[2], 10);
  EXPECT_THROW(two.move_box(2, 1), std::invalid_argument);
}

TEST(RefineMoving, TaylorGreenDecaysAtTheViscousRateWhileTheBoxMoves) {
  const auto still = validation::refined_taylor_green(16, trt_at(0.6));
  auto o = trt_at(0.6);
  o.move_every = 10;
  const auto moving = validation::refined_taylor_green(16, o);
  EXPECT_LT(moving.rel_error, 1e-2) << moving.measured_rate << " against " << moving.expected_rate;
  EXPECT_LT(std::abs(moving.measured_rate - still.measured_rate), 2e-3 * still.measured_rate);
}

TEST(RefineMoving, TheBoxAroundAPointIsCentredHeldWithinTheWallsAndWrappedAcrossPeriodicFaces) {
  FluidConfig c = walled_in_x(20);
  c.shape = {20, 30, 20};
  const auto b = refine::box_around({10.0, 15.2, 3.0}, {6, 8, 6}, c);
  EXPECT_EQ(b.lo[0], 7);
  EXPECT_EQ(b.hi[0], 13);
  EXPECT_EQ(b.lo[1], 11);
  EXPECT_EQ(b.lo[2], 0);  // z is periodic: centred on 3, cells 0 to 5
  // Held within the lattice at the resting wall x_hi, 2 cells from x_lo once it moves.
  EXPECT_EQ(refine::box_around({19.5, 15, 10}, {6, 8, 6}, c).hi[0], 20);
  EXPECT_EQ(refine::box_around({4.4, 15, 10}, {6, 8, 6}, c).lo[0], 0);  // not 1: at the wall
  c.boundaries.faces[lattice::x_lo].velocity = {0, 0.01, 0};
  EXPECT_EQ(refine::box_around({0.5, 15, 10}, {6, 8, 6}, c).lo[0], 2);
  const auto across = refine::box_around({10, 1.0, 10}, {6, 8, 6}, c);
  EXPECT_EQ(across.lo[1], 27);  // cells 27 .. 34, that is 27 .. 29 and 0 .. 4
  EXPECT_EQ(across.hi[1], 35);
  EXPECT_NO_THROW(refine::box_around({10, 15, 10}, {18, 8, 6}, c));
  EXPECT_THROW(refine::box_around({10, 15, 10}, {19, 8, 6}, c), std::invalid_argument);
}

// A periodic lattice shifted by whole cells is the same problem: with the box across the face
// the coupling must give the fields it gives with the box inside, moved.
TEST(RefineMoving, ABoxAcrossAPeriodicFaceGivesTheFieldsOfTheBoxInside) {
  const int n = 12, shift = 7;
  const auto swirl = [n](double x, double y, double z) {
    const double k = 2 * M_PI / n;
    return std::array<double, 4>{0.01 * std::sin(k * z), 0.02 * std::sin(k * x) * std::cos(k * y),
                                 -0.02 * std::cos(k * x) * std::sin(k * y), 0.01 * std::cos(k * z)};
  };
  FluidConfig c = periodic_box(n);
  c.collision.tau = 0.6;
  TwoLevelLattice<double> inside(c, RefinedBox{{3, 2, 4}, {8, 7, 8}});
  TwoLevelLattice<double> across(c, RefinedBox{{3, 2 + shift, 4}, {8, 7 + shift, 8}});
  EXPECT_EQ(across.box().hi[1], 14);  // cells 9, 10, 11, 0, 1
  inside.initialize(swirl);
  across.initialize([&](double x, double y, double z) {
    return swirl(x, y - shift < 0 ? y - shift + n : y - shift, z);
  });
  double worst = 0;
  const auto compare = [&] {
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
          const auto a = inside.fine_moments(x, y, z), b = across.fine_moments(x, y, z);
          for (int m = 0; m < 4; ++m) worst = std::max(worst, std::abs(a[m] - b[m]));
        }
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          if (inside.refined(x, y, z)) continue;
          const auto a = inside.coarse().macroscopic_at(x, y, z);
          const auto b = across.coarse().macroscopic_at(x, (y + shift) % n, z);
          for (int m = 0; m < 4; ++m) worst = std::max(worst, std::abs(a[m] - b[m]));
        }
  };
  for (int s = 0; s < 30; ++s) {
    inside.step();
    across.step();
  }
  compare();
  // And moving, the moved one across the face and back.
  for (int s = 0; s < 6; ++s) {
    const int dir = s < 3 ? 1 : -1;
    inside.move_box(1, dir);
    across.move_box(1, dir);
    for (int k = 0; k < 5; ++k) {
      inside.step();
      across.step();
    }
    compare();
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_GT(std::abs(inside.fine_moments(3, 3, 3)[1]), 1e-3);  // the flow is alive
}

TEST(RefineMoving, TheBoxFollowsItsTargetTheShortWayAcrossAPeriodicFace) {
  TwoLevelLattice<double> two(periodic_box(16), RefinedBox{{4, 1, 4}, {8, 5, 8}});
  two.initialize([](double, double, double) { return std::array<double, 4>{}; });
  const RefinedBox target{{4, 14, 4}, {8, 18, 8}};  // 3 cells down across the face
  int moves = 0;
  for (int i = 0; i < 10 && two.box().lo[1] != 14; ++i) moves += two.follow(target);
  EXPECT_EQ(moves, 3);
  EXPECT_EQ(two.box().lo[1], 14);
  EXPECT_EQ(two.box().hi[1], 18);
  EXPECT_NEAR(two.total_mass(), 0.0, 1e-13);
}

TEST(RefineMoving, TheBoxFollowsItsTargetOneCellPerAxisAndStep) {
  TwoLevelLattice<double> two(periodic_box(16), RefinedBox{{4, 4, 4}, {8, 8, 8}});
  two.initialize([](double, double, double) { return std::array<double, 4>{}; });
  const RefinedBox target{{7, 3, 4}, {11, 7, 8}};
  EXPECT_EQ(two.follow(target), 2);  // x and y
  EXPECT_EQ(two.box().lo[0], 5);
  EXPECT_EQ(two.box().lo[1], 3);
  EXPECT_EQ(two.follow(target), 1);
  EXPECT_EQ(two.follow(target), 1);
  EXPECT_EQ(two.follow(target), 0);
  EXPECT_EQ(two.box().lo[0], 7);
  EXPECT_THROW(two.follow(RefinedBox{{4, 4, 4}, {9, 8, 8}}), std::invalid_argument);
}

// The box resized (TwoLevelLattice::resize_box): the fine lattice built anew at another size,
// with the conversions of a move at the faces that change.

// The fine field over the whole box: every fine cell's moments, in box order.
std::vector<std::array<double, 4>> fine_field(const TwoLevelLattice<double>& two) {
  const auto& b = two.box();
  std::vector<std::array<double, 4>> v;
  for (int z = 0; z < 2 * (b.hi[2] - b.lo[2]); ++z)
    for (int y = 0; y < 2 * (b.hi[1] - b.lo[1]); ++y)
      for (int x = 0; x < 2 * (b.hi[0] - b.lo[0]); ++x) v.push_back(two.fine_moments(x, y, z));
  return v;
}

std::array<double, 4> swirl_at(int n, double x, double y, double z) {
  const double k = 2 * M_PI / n;
  return {0.01 * std::sin(k * z), 0.02 * std::sin(k * x) * std::cos(k * y),
          -0.02 * std::cos(k * x) * std::sin(k * y), 0.01 * std::cos(k * z)};
}

// A box given the same size one cell along is a move: the general resize (a new fine lattice,
// the shared cells copied, the tables built afresh) must give move_box's fields to the bit,
// across a periodic face too. This holds the copy's index mapping and the choice of the coarse
// cells the entered ones take their slopes from.
TEST(RefineResizing, AResizeToTheSameSizeOneCellAlongIsAMoveBitForBit) {
  const int n = 12;
  FluidConfig c = periodic_box(n);
  c.collision.tau = 0.6;
  TwoLevelLattice<double> moved(c, RefinedBox{{3, 8, 4}, {8, 11, 8}});
  TwoLevelLattice<double> resized(c, RefinedBox{{3, 8, 4}, {8, 11, 8}});
  const auto swirl = [n](double x, double y, double z) { return swirl_at(n, x, y, z); };
  moved.initialize(swirl);
  resized.initialize(swirl);
  const int steps[][2] = {{1, 1}, {1, 1}, {0, -1}, {2, 1}, {1, 1}, {1, -1}};
  for (const auto& m : steps) {
    for (int k = 0; k < 4; ++k) moved.step(), resized.step();
    moved.move_box(m[0], m[1]);
    RefinedBox b = resized.box();
    b.lo[m[0]] += m[1];
    b.hi[m[0]] += m[1];
    resized.resize_box(b);
    ASSERT_EQ(moved.box().lo, resized.box().lo);
    ASSERT_EQ(moved.box().hi, resized.box().hi);
  }
  EXPECT_GE(moved.box().hi[1], n);  // the last moves went across the face
  for (int k = 0; k < 4; ++k) moved.step(), resized.step();
  EXPECT_EQ(fine_field(moved), fine_field(resized));
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (!moved.refined(x, y, z)) {
          ASSERT_EQ(moved.coarse().macroscopic_at(x, y, z),
                    resized.coarse().macroscopic_at(x, y, z))
              << x << " " << y << " " << z;
        }
}

// Growing keeps the fine field of the cells both boxes hold, fills each entered coarse cell's
// sub-cells with its mass exactly, and shrinking back returns the restricted cells' mass.
TEST(RefineResizing, TheSharedCellsKeepTheirFineFieldAndEachCoarseCellItsMass) {
  const int n = 14;
  FluidConfig c = periodic_box(n);
  c.collision.tau = 0.6;
  TwoLevelLattice<double> two(c, RefinedBox{{4, 4, 4}, {8, 8, 8}});
  two.initialize([n](double x, double y, double z) { return swirl_at(n, x, y, z); });
  for (int k = 0; k < 6; ++k) two.step();
  const auto before = fine_field(two);
  std::array<double, 4> coarse_cell = two.coarse().macroscopic_at(3, 8, 5);
  const double mass = two.total_mass();
  two.resize_box(RefinedBox{{3, 4, 4}, {9, 10, 8}});  // grown by 1 in -x, +x, and 2 in +y
  EXPECT_EQ(two.fine().shape().nx, 2 * 6 + 4);
  EXPECT_EQ(two.fine().shape().ny, 2 * 6 + 4);
  EXPECT_NEAR(two.total_mass(), mass, 1e-13);  // a sum over 14^3 cells of |drho| ~ 0.01
  // Old box cell (bx, by, bz) lies one cell further along x in the new box.
  std::size_t i = 0;
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x, ++i) ASSERT_EQ(two.fine_moments(x + 2, y, z), before[i]);
  // The entered cell (3, 8, 5): its sub-cells' mean density is the coarse cell's.
  double mean = 0;
  for (int d = 0; d < 8; ++d)
    mean += two.fine_moments(0 + (d & 1), 8 + ((d >> 1) & 1), 2 + (d >> 2))[0] / 8;
  EXPECT_NEAR(mean, coarse_cell[0], 1e-15);
  EXPECT_GT(std::abs(coarse_cell[0]), 1e-4);  // the field is not uniform there
  two.resize_box(RefinedBox{{4, 4, 4}, {8, 8, 8}});
  EXPECT_NEAR(two.total_mass(), mass, 1e-13);  // a sum over 14^3 cells of |drho| ~ 0.01
  EXPECT_THROW(two.resize_box(RefinedBox{{4, 4, 4}, {8, 8, 4}}), std::invalid_argument);
  EXPECT_THROW(two.resize_box(RefinedBox{{0, 4, 4}, {11, 8, 8}}), std::invalid_argument);
}

TEST(RefineResizing, MassIsConservedToRoundOffWhileTheBoxGrowsAndShrinks) {
  auto two = closed_box_with_swirl(14, RefinedBox{{5, 5, 5}, {9, 9, 9}});
  const RefinedBox boxes[] = {{{4, 5, 5}, {10, 9, 9}},
                              {{4, 3, 5}, {10, 9, 12}},
                              {{2, 2, 2}, {12, 12, 12}},
                              {{6, 4, 5}, {9, 8, 7}},
                              {{5, 5, 5}, {9, 9, 9}}};
  const double m0 = two.total_mass();
  double drift = 0;
  for (int s = 0; s < 250; ++s) {
    two.step();
    if (s % 50 == 49) two.resize_box(boxes[s / 50]);
    drift = std::max(drift, std::abs(two.total_mass() - m0));
  }
  EXPECT_LT(drift, 1e-13);
  EXPECT_TRUE(two.fine().check_health().ok);
}

TEST(RefineResizing, TaylorGreenDecaysAtTheViscousRateWhileTheBoxGrowsAndShrinks) {
  const auto still = validation::refined_taylor_green(16, trt_at(0.6));
  auto o = trt_at(0.6);
  o.move_every = 10;
  o.resize = true;
  const auto resized = validation::refined_taylor_green(16, o);
  EXPECT_LT(resized.rel_error, 1e-2)
      << resized.measured_rate << " against " << resized.expected_rate;
  EXPECT_LT(std::abs(resized.measured_rate - still.measured_rate), 2e-3 * still.measured_rate);
}

}  // namespace
}  // namespace settler

// Stage b: bodies on the fine level (scene::Simulation with fidelity.refinement.levels 2),
// against the same scene on a uniform lattice at the bodies' resolution.
namespace settler {
namespace {

TEST(RefinedBodies, ASphereFallsThroughItsMovingBoxAsOnTheUniformLattice) {
  // d 6 in 36 x 72 x 36: 2 000 steps fall about 30 cells, across the periodic y face.
  const auto s = validation::falling_sphere_scene(6, 2000, testing::fall_options());
  const auto r = validation::refined_fall(s);
  testing::expect_falls_as_on_the_uniform_lattice(r);
  EXPECT_GT(r.refined.travelled, s.bodies[0].initial.position.y());  // it crossed y = 0
}

TEST(RefinedBodies, TheRefinedSceneRunsTheRefinementEffectAndRefusesWhatItCannotHold) {
  validation::CaseOptions o;
  auto s = validation::falling_sphere_scene(6, 10, o);
  s.fidelity.refinement.levels = 2;
  scene::Simulation<float> sim(s);
  const auto names = sim.active_effects();
  EXPECT_NE(std::find(names.begin(), names.end(), "refinement"), names.end());
  ASSERT_NE(sim.levels(), nullptr);
  EXPECT_EQ(&sim.fluid(), &sim.levels()->fine());
  // The fine level has the scene's tau, the coarse one the acoustically scaled tau.
  EXPECT_NEAR(sim.levels()->fine().config().collision.tau, 0.8, 1e-15);
  EXPECT_NEAR(sim.levels()->coarse().config().collision.tau, 0.65, 1e-15);
  // The tank bottom's force follows gravity's scale (the Reynolds controller's) on both levels:
  // the coarse level's is twice the fine one's (a force density under acoustic scaling).
  sim.loop().world().shared.get<scene::GravityScale>().now = 1.7;
  for (int k = 0; k < 4; ++k) sim.step();
  const auto fine = sim.levels()->fine().config().body_force;
  const auto coarse = sim.levels()->coarse().config().body_force;
  EXPECT_GT(std::abs(fine[1]), 0.0);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(coarse[a], 2 * fine[a]) << a;
  // An odd number of cells has no coarse level.
  auto odd = s;
  odd.shape.nx += 1;
  try {
    scene::Simulation<float> bad(odd);
    FAIL() << "an odd lattice was refined";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fidelity.refinement"), std::string::npos) << e.what();
  }
  // A margin that makes the box larger than the lattice.
  auto wide = s;
  wide.fidelity.refinement.margin = 3;
  EXPECT_THROW(scene::Simulation<float>{wide}, std::invalid_argument);
  // A fixed body is not followed.
  auto fixed = s;
  fixed.bodies[0].motion = body::Motion::fixed;
  EXPECT_THROW(scene::Simulation<float>{fixed}, std::invalid_argument);
}

template <class T>
nlohmann::json refinement_report(scene::Simulation<T>& sim) {
  for (const auto& e : sim.loop().effects())
    if (e->name() == "refinement") return e->report();
  return nullptr;
}

TEST(RefinedBodies, TheBoxGrowsWithPartingBodiesAndGivesTheUniformLatticesMotion) {
  auto s = validation::parting_spheres_scene(600);
  auto refined = s;
  refined.fidelity.refinement.levels = 2;
  scene::Simulation<float> uniform(s), two(refined);
  const int first = two.levels()->box().hi[0] - two.levels()->box().lo[0];
  int resized_at = -1;
  for (int k = 0; k < 600; ++k) {
    uniform.step();
    ASSERT_NO_THROW(two.step()) << "step " << k;
    if (resized_at < 0 && two.levels()->box().hi[0] - two.levels()->box().lo[0] != first)
      resized_at = k;
  }
  const auto& box = two.levels()->box();
  EXPECT_GE(resized_at, 0);
  EXPECT_GT(box.hi[0] - box.lo[0], first + 5);
  const auto report = refinement_report(two);
  EXPECT_GT(report["resizes"].get<int>(), 1);
  EXPECT_EQ(report["fine_cells"].get<std::size_t>(), two.fluid().shape().cells());
  // Each sphere travelled about 10 cells; the refined run agrees with the uniform lattice at
  // the spheres' resolution.
  for (int b = 0; b < 2; ++b) {
    const double xu = uniform.bodies()[b].pose().position.x() - s.bodies[b].initial.position.x();
    const double xr = two.bodies()[b].pose().position.x() - s.bodies[b].initial.position.x();
    EXPECT_GT(std::abs(xu), 6.0) << b;
    EXPECT_NEAR(xr, xu, 0.01 * std::abs(xu)) << b;
    EXPECT_NEAR(two.bodies()[b].pose().position.y(), uniform.bodies()[b].pose().position.y(), 0.02);
  }
  EXPECT_TRUE(two.fluid().check_health().ok);
  EXPECT_TRUE(two.levels()->coarse().check_health().ok);
}

// Spheres closing in: the box, sized for them at the start, shrinks (2 coarse cells of slack
// kept against growing back), and the motion is still the uniform lattice's.
TEST(RefinedBodies, TheBoxShrinksWhenBodiesCloseInAndGivesTheUniformLatticesMotion) {
  auto s = validation::closing_spheres_scene(600);
  auto refined = s;
  refined.fidelity.refinement.levels = 2;
  scene::Simulation<float> uniform(s), two(refined);
  const auto& start = two.levels()->box();
  const int first = start.hi[0] - start.lo[0], first_y = start.hi[1] - start.lo[1];
  for (int k = 0; k < 600; ++k) {
    uniform.step();
    ASSERT_NO_THROW(two.step()) << "step " << k;
  }
  const auto& box = two.levels()->box();
  EXPECT_LT(box.hi[0] - box.lo[0], first - 2);
  EXPECT_EQ(box.hi[1] - box.lo[1], first_y);  // nothing closed in along y
  const auto report = refinement_report(two);
  EXPECT_GE(report["resizes"].get<int>(), 1);
  for (int b = 0; b < 2; ++b) {
    const double xu = uniform.bodies()[b].pose().position.x() - s.bodies[b].initial.position.x();
    const double xr = two.bodies()[b].pose().position.x() - s.bodies[b].initial.position.x();
    EXPECT_GT(std::abs(xu), 5.0) << b;
    EXPECT_NEAR(xr, xu, 0.01 * std::abs(xu)) << b;
  }
}

// A refined run's fine window has no boundary pass: its faces touch only the shell, which the
// refinement fills, and nothing streams from the ghosts beyond. Held by running the same scene
// with the pass put back where it ran before (last of the boundaries stage): bit for bit alike.
TEST(RefinedBodies, TheFineWindowNeedsNoBoundaryPass) {
  validation::CaseOptions o;
  auto s = validation::falling_sphere_scene(6, 40, o);
  s.fidelity.refinement.levels = 2;
  scene::Simulation<float> without(s), with(s);
  for (const auto& name : without.active_effects())
    EXPECT_TRUE(name.find("periodic") == std::string::npos &&
                name.find("walls") == std::string::npos)
        << name;
  with.loop().add(scene::make_walls<float>("periodic"));
  for (int k = 0; k < 40; ++k) without.step(), with.step();
  EXPECT_EQ(without.bodies()[0].pose().position, with.bodies()[0].pose().position);
  EXPECT_EQ(without.bodies()[0].pose().velocity, with.bodies()[0].pose().velocity);
  const auto& a = without.levels()->fine();
  const auto& b = with.levels()->fine();
  const auto& n = a.shape();
  for (int z = 0; z < n.nz; z += 3)
    for (int y = 0; y < n.ny; y += 3)
      for (int x = 0; x < n.nx; x += 3)
        ASSERT_EQ(a.macroscopic_at(x, y, z), b.macroscopic_at(x, y, z))
            << x << " " << y << " " << z;
  EXPECT_EQ(without.levels()->coarse().total_mass(), with.levels()->coarse().total_mass());
}

}  // namespace
}  // namespace settler
