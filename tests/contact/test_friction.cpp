// Coulomb friction of a solid contact, dry (no fluid), against the closed forms of rigid-body
// mechanics: a sphere launched sliding on a floor decelerates at mu g, spins up at 5 mu g / 2r,
// and rolls from t = 2 v0 / (7 mu g) on at 5/7 of v0; without friction it slides on unspun.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_model.hpp"
#include "contact/friction.hpp"

using namespace settler;
using namespace settler::contact;
using body::Pose;
using body::RigidBody;
using body::Wrench;

namespace {

constexpr double kRadius = 5, kGravity = 1e-4, kV0 = 0.01;

ContactSettings floor_with(double mu) {
  ContactSettings s;
  s.pair.lubrication = s.wall.lubrication = false;
  s.wall.friction = s.pair.friction = mu;
  s.walls.push_back({{0, 0, 0}, {0, 0, 1}});
  return s;
}

// A sphere resting on the floor at its static overlap, launched along x.
RigidBody launched_sphere(const ContactSettings& s) {
  Pose p;
  p.velocity = {kV0, 0, 0};
  RigidBody b(std::make_shared<body::Sphere>(2 * kRadius), 1.2, p);
  const double overlap = b.mass() * kGravity / spring_stiffness(s.wall, b.mass());
  p.position = {0, 0, kRadius - overlap};
  return RigidBody(std::make_shared<body::Sphere>(2 * kRadius), 1.2, p);
}

std::vector<Wrench> weight_of(const RigidBody& b) {
  return {{Vec3(0, 0, -b.mass() * kGravity), Vec3::Zero()}};
}

}  // namespace

TEST(Friction, ASlidingSphereRollsAtFiveSeventhsOfItsLaunchSpeed) {
  const double mu = 0.3;
  const ContactSettings s = floor_with(mu);
  ContactModel m(s);
  std::vector<RigidBody> bodies{launched_sphere(s)};
  const auto load = weight_of(bodies[0]);
  const double t_roll = 2 * kV0 / (7 * mu * kGravity);  // 95 steps
  for (int step = 0; step < 40; ++step) m.advance(bodies, load, step, 1.0);
  // Sliding: v = v0 - mu g t, omega r = 5/2 mu g t.
  EXPECT_NEAR(bodies[0].pose().velocity.x(), kV0 - mu * kGravity * 40, 0.01 * mu * kGravity * 40);
  EXPECT_NEAR(bodies[0].pose().angular_velocity.y() * kRadius, 2.5 * mu * kGravity * 40,
              0.01 * 2.5 * mu * kGravity * 40);
  ASSERT_FALSE(m.records().empty());
  EXPECT_TRUE(m.records()[0].touching);
  // Rolling from t_roll on; the spring rings down at the normal law's damping ratio.
  for (int step = 40; step < 3000; ++step) m.advance(bodies, load, step, 1.0);
  ASSERT_LT(t_roll, 3000);
  const Vec3 contact_point = bodies[0].pose().position - kRadius * Vec3::UnitZ();
  EXPECT_NEAR(bodies[0].pose().velocity.x() / kV0, 5.0 / 7.0, 1e-3);
  EXPECT_NEAR(bodies[0].velocity_at(contact_point).x() / kV0, 0, 1e-3);  // no slip
  EXPECT_NEAR(bodies[0].pose().velocity.y(), 0, 1e-15);
}

TEST(Friction, NoneLeavesTheSphereSlidingUnspun) {
  const ContactSettings s = floor_with(0);
  ContactModel m(s);
  std::vector<RigidBody> bodies{launched_sphere(s)};
  const auto load = weight_of(bodies[0]);
  for (int step = 0; step < 500; ++step) m.advance(bodies, load, step, 1.0);
  EXPECT_EQ(bodies[0].pose().velocity.x(), kV0);
  EXPECT_EQ(bodies[0].pose().angular_velocity.norm(), 0.0);
}

TEST(Friction, TheSpringResumesFromItsSavedRows) {
  // A model rebuilt from the saved normals and springs continues as the uninterrupted one, and
  // one rebuilt without the springs does not (the test can tell).
  const ContactSettings s = floor_with(0.3);
  ContactModel whole(s);
  std::vector<RigidBody> a{launched_sphere(s)};
  const auto load = weight_of(a[0]);
  for (int step = 0; step < 200; ++step) whole.advance(a, load, step, 1.0);
  ASSERT_FALSE(whole.saved_slips().empty());
  const auto continued = [&](bool with_springs) {
    ContactModel m(s);
    m.restore_normals(whole.saved_normals());
    if (with_springs) m.restore_slips(whole.saved_slips());
    std::vector<RigidBody> b = a;
    for (int step = 200; step < 400; ++step) m.advance(b, load, step, 1.0);
    return b[0].pose();
  };
  const body::Pose resumed = continued(true), forgetful = continued(false);
  for (int step = 200; step < 400; ++step) whole.advance(a, load, step, 1.0);
  EXPECT_EQ(a[0].pose().velocity, resumed.velocity);
  EXPECT_EQ(a[0].pose().angular_velocity, resumed.angular_velocity);
  EXPECT_NE(a[0].pose().angular_velocity, forgetful.angular_velocity);
}

TEST(Friction, AnObliqueDiskCollisionLosesTangentialSpeedNotMomentum) {
  // Two coplanar AR 0.1 disks meet rim to rim, the line of centres at 30 deg to the approach:
  // friction takes tangential speed and sets both spinning, energy is only lost, and the pair's
  // momentum and angular momentum about the origin are kept.
  auto disk = std::make_shared<body::Cylinder>(10.0, 1.0);
  const Vec3 n(std::cos(0.5), std::sin(0.5), 0);
  Pose pa, pb;
  pb.position = 10.005 * n;
  pb.velocity = {-0.005, 0, 0};
  std::vector<RigidBody> bodies{RigidBody(disk, 1.2, pa), RigidBody(disk, 1.2, pb)};
  ContactSettings s;
  s.pair.lubrication = false;
  s.pair.friction = 0.5;
  ContactModel m(s);
  const double e0 = bodies[1].kinetic_energy();
  const Vec3 p0 = bodies[1].mass() * bodies[1].pose().velocity;
  const auto angular_momentum = [&] {
    Vec3 l = Vec3::Zero();
    for (const auto& b : bodies)
      l += b.mass() * b.pose().position.cross(b.pose().velocity) +
           b.inertia_world() * b.pose().angular_velocity;
    return l;
  };
  const Vec3 l0 = angular_momentum();
  bool touched = false;
  for (int step = 0; step < 400; ++step) {
    m.advance(bodies, {Wrench{}, Wrench{}}, step, 1.0);
    const bool touching = !m.records().empty() && m.records()[0].touching;
    touched = touched || touching;
    if (touched && !touching) break;
  }
  ASSERT_TRUE(touched);
  const Vec3 rel = bodies[1].pose().velocity - bodies[0].pose().velocity;
  const Vec3 t = Vec3::UnitZ().cross(n);
  const Vec3 v0(-0.005, 0, 0);
  EXPECT_LT(std::abs(rel.dot(t)), 0.95 * std::abs(v0.dot(t)));  // friction took some
  EXPECT_GT(bodies[0].pose().angular_velocity.norm(), 1e-6);
  EXPECT_LT(bodies[0].kinetic_energy() + bodies[1].kinetic_energy(), e0);
  const Vec3 p =
      bodies[0].mass() * bodies[0].pose().velocity + bodies[1].mass() * bodies[1].pose().velocity;
  EXPECT_NEAR((p - p0).norm(), 0, 1e-12);
  EXPECT_NEAR((angular_momentum() - l0).norm(), 0, 1e-9 * l0.norm() + 1e-12);
  // The collision is in the disks' plane and stays there: spin about the axes only.
  for (const auto& b : bodies) {
    EXPECT_LT(std::abs(b.pose().velocity.z()), 1e-15);
    EXPECT_LT(b.pose().angular_velocity.head<2>().norm(), 1e-15);
  }
}

TEST(Friction, ANegativeCoefficientIsRefusedByName) {
  LawSettings s{paper_layers(Partner::body)};
  s.friction = -0.1;
  try {
    s.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contact.friction"), std::string::npos);
  }
}
