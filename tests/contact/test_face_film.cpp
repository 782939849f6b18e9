// The squeeze film between faces: its geometry (overlap, mean gap, centroid) against closed
// forms, its law against Reynolds' plate, and, dry, what it does to a disk closing face-on on a
// wall or on another disk: the approach is stopped before the faces touch, stably, where the
// paper's sphere law on R_c = l/2 lets them collide.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/contact_model.hpp"
#include "contact/face_film.hpp"

using namespace settler;
using namespace settler::contact;
using body::Pose;
using body::Quat;
using body::RigidBody;
using body::Wrench;

namespace {

constexpr double kPi = std::numbers::pi;
const auto disk = std::make_shared<body::Cylinder>(20.0, 2.0);  // r 10, l 2, AR 0.1

Pose at(Vec3 x, Quat q = Quat::Identity(), Vec3 v = Vec3::Zero()) {
  Pose p;
  p.position = x;
  p.orientation = q;
  p.velocity = v;
  return p;
}

// Area of the lens of two circles of radius r whose centres are d apart.
double lens_area(double r, double d) {
  return 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
}

}  // namespace

TEST(FaceFilm, CoaxialFacesGiveTheWholeFaceAtTheirGap) {
  // Faces at z = 1 (lower disk's top) and z = 1.3 (upper disk's bottom).
  const auto f = face_film(*disk, at({0, 0, 0}), *disk, at({0.4, -0.2, 2.3}), Vec3::UnitZ());
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->gap, 0.3, 1e-12);
  EXPECT_NEAR(f->area, lens_area(10, std::hypot(0.4, 0.2)), 0.01 * kPi * 100);
  EXPECT_NEAR(f->centroid.z(), 1.15, 1e-12);
}

TEST(FaceFilm, OffsetFacesOverlapOnTheLens) {
  for (double d : {5.0, 10.0, 15.0}) {
    const auto f = face_film(*disk, at({0, 0, 0}), *disk, at({d, 0, 2.5}), Vec3::UnitZ());
    ASSERT_TRUE(f) << d;
    EXPECT_NEAR(f->area / lens_area(10, d), 1.0, 0.03) << d;
    EXPECT_NEAR(f->gap, 0.5, 1e-12);
    // The lens is symmetric about d/2; 624 samples place its centroid to 1 % of the radius.
    EXPECT_NEAR(f->centroid.x(), 0.5 * d, 0.1) << d;
    EXPECT_NEAR(f->centroid.y(), 0.0, 0.1) << d;
  }
  // Faces that do not overlap form no film.
  EXPECT_FALSE(face_film(*disk, at({0, 0, 0}), *disk, at({20.5, 0, 2.5}), Vec3::UnitZ()));
}

TEST(FaceFilm, ATiltedFaceOnAWallHasTheGapAtItsCentre) {
  const Wall floor{{0, 0, 0}, {0, 0, 1}};
  for (double tilt : {0.0, 0.01, 0.1, 0.2}) {
    const Quat q(Eigen::AngleAxisd(tilt, Vec3::UnitX()));
    // Centre at height 3: the lower face's centre at 3 - cos(tilt), the plane is linear.
    const auto f = face_film(floor, *disk, at({0, 0, 3}, q));
    ASSERT_TRUE(f) << tilt;
    EXPECT_NEAR(f->area, kPi * 100, 1e-9) << tilt;  // projected on the sampled face
    EXPECT_NEAR(f->gap, 3 - std::cos(tilt), 1e-9) << tilt;
  }
  // Past the largest tilt, and for the side of a disk or a sphere, no film.
  EXPECT_FALSE(
      face_film(floor, *disk, at({0, 0, 12}, Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())))));
  EXPECT_FALSE(
      face_film(floor, *disk, at({0, 0, 12}, Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX())))));
  EXPECT_FALSE(face_film(floor, body::Sphere(10.0), at({0, 0, 12})));
}

TEST(FaceFilm, TheLawIsReynoldsPlateLessItsValueAtTheHandOff) {
  const double mu = 0.02, r = 10, area = kPi * r * r;
  for (double h : {0.05, 0.2, 0.5}) {
    const double plate = 3 * kPi * mu * std::pow(r, 4) / (2 * h * h * h);
    const double at_handoff = 3 * kPi * mu * std::pow(r, 4) / 2;  // h_c = 1
    EXPECT_NEAR(squeeze_film_damping(mu, area, h, 1.0, 1e-3), plate - at_handoff, 1e-9 * plate);
  }
  EXPECT_EQ(squeeze_film_damping(mu, area, 1.0, 1.0, 1e-3), 0.0);
  EXPECT_EQ(squeeze_film_damping(mu, area, 1.5, 1.0, 1e-3), 0.0);
  EXPECT_EQ(squeeze_film_damping(mu, area, 1e-5, 1.0, 1e-3),
            squeeze_film_damping(mu, area, 1e-3, 1.0, 1e-3));
  // The implicit form never takes more than the approach speed in one step.
  EXPECT_NEAR(implicit_damping(1.0, 1.0, 1e6), 1.0, 1e-5);
  EXPECT_LT(implicit_damping(1e12, 0.1, 5.0) * 0.1 / 5.0, 1.0);
}

namespace {

// A disk falling face-on under a constant force from 1.5 cells above the floor, lubrication
// only (no spring): the smallest gap reached and whether anything blew up.
struct Fall {
  double least_gap = 1e9, final_speed = 0;
  bool finite = true;
};
Fall fall_onto_floor(double face_handoff, double tilt) {
  ContactSettings s;
  s.walls.push_back({{0, 0, 0}, {0, 0, 1}});
  s.wall.viscosity = 0.02;
  s.wall.handoff_cells = 0.5;
  s.wall.face_handoff_cells = face_handoff;
  s.wall.solid_contact = false;
  ContactModel m(s);
  std::vector<RigidBody> bodies{RigidBody(
      disk, 1.2, at({0, 0, 2.5}, Quat(Eigen::AngleAxisd(tilt, Vec3::UnitX())), {0, 0, -0.01}))};
  const double weight = 0.05 * bodies[0].mass() * 1e-2;
  Fall out;
  for (int step = 0; step < 3000; ++step) {
    m.advance(bodies, {Wrench{{0, 0, -weight}, Vec3::Zero()}}, step, 1.0);
    for (const auto& r : m.records()) out.least_gap = std::min(out.least_gap, r.gap);
    out.finite = out.finite && bodies[0].pose().position.allFinite();
  }
  out.final_speed = std::abs(bodies[0].pose().velocity.z());
  return out;
}

}  // namespace

TEST(FaceFilm, AFaceOnFallOntoAWallIsStoppedByTheFilmAndStaysStable) {
  const Fall film = fall_onto_floor(1.0, 0.0), paper = fall_onto_floor(0.0, 0.0);
  EXPECT_TRUE(film.finite);
  EXPECT_GT(film.least_gap, 0.0);  // the film holds the face off the wall
  // Without it, the sphere law on R_c = 1 lets the face through the wall.
  EXPECT_LT(paper.least_gap, 0.0);
  // At a slight tilt the film still acts (the mean gap is the centre's).
  const Fall tilted = fall_onto_floor(1.0, 0.02);
  EXPECT_TRUE(tilted.finite);
  EXPECT_GT(tilted.least_gap, paper.least_gap);
}

namespace {

// Two free disks closing face on face, offset by 3 cells, lubrication only: the least gap, and
// the pair's momentum and spin at the end.
struct Closing {
  double least = 1e9, p0 = 0, p1 = 0, spin = 0, mass = 0;
};
Closing close_face_on(double face_handoff) {
  ContactSettings s;
  s.pair.viscosity = 0.02;
  s.pair.handoff_cells = 1;
  s.pair.face_handoff_cells = face_handoff;
  s.pair.solid_contact = false;
  ContactModel m(s);
  std::vector<RigidBody> bodies{
      RigidBody(disk, 1.2, at({0, 0, 0}, Quat::Identity(), {0, 0, 0.02})),
      RigidBody(disk, 1.2, at({3, 0, 3}, Quat::Identity(), {0, 0, -0.02}))};
  const double p0 =
      (bodies[0].mass() * bodies[0].pose().velocity + bodies[1].mass() * bodies[1].pose().velocity)
          .norm();
  double least = 1e9;
  for (int step = 0; step < 2000; ++step) {
    m.advance(bodies, {Wrench{}, Wrench{}}, step, 1.0);
    for (const auto& r : m.records()) least = std::min(least, r.gap);
  }
  Closing out;
  out.least = least;
  out.p0 = p0;
  out.p1 =
      (bodies[0].mass() * bodies[0].pose().velocity + bodies[1].mass() * bodies[1].pose().velocity)
          .norm();
  out.spin = bodies[0].pose().angular_velocity.norm();
  out.mass = bodies[0].mass();
  return out;
}

}  // namespace

TEST(FaceFilm, TwoFreeDisksClosingFaceOnAreStoppedWithoutTouching) {
  const Closing film = close_face_on(1.0);
  EXPECT_GT(film.least, 0.0);
  EXPECT_LT(film.least, 1.0);
  // Momentum is kept (action and reaction), and the offset overlap does not spin them apart.
  EXPECT_NEAR(film.p1, film.p0, 1e-9 * film.mass);
  EXPECT_LT(film.spin, 1e-2);
  // The paper's sphere law alone lets the faces run into each other.
  EXPECT_LT(close_face_on(0.0).least, 0.0);
}
