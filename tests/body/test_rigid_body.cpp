// Rigid-body motion against analytic solutions and conservation laws.
#include <gtest/gtest.h>

#include <cmath>

#include "body/rigid_body.hpp"

using namespace settler::body;

namespace {

RigidBody disk(Pose p, Motion m = Motion::free) {
  return RigidBody(std::make_shared<Cylinder>(8.0, 1.5), 1.2, p, m);
}

// Torque-free symmetric top: in the body frame w rotates about the axis at
// Omega = (I3 - I1) / I1 * w3. Returns the largest error of w_body over [0, T].
double precession_error(double dt) {
  Pose p;
  p.angular_velocity = Vec3(0.01, 0.0, 0.03);
  p.orientation = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  p.angular_velocity = p.orientation * p.angular_velocity;  // given in the body frame above
  RigidBody b = disk(p);
  const Mat3 I = b.inertia_body();
  const double w3 = 0.03, wp = 0.01, om = (I(2, 2) - I(0, 0)) / I(0, 0) * w3;
  const int steps = static_cast<int>(std::round(400.0 / dt));
  double err = 0;
  for (int s = 1; s <= steps; ++s) {
    b.advance(Vec3::Zero(), Vec3::Zero(), dt, (s - 1) * dt);
    const double t = s * dt;
    const Vec3 wb = b.pose().orientation.conjugate() * b.pose().angular_velocity;
    const Vec3 exact(wp * std::cos(om * t), wp * std::sin(om * t), w3);
    err = std::max(err, (wb - exact).norm());
  }
  return err;
}

}  // namespace

TEST(RigidBody, ConstantForceGivesTheParabolaExactly) {
  Pose p;
  p.position = Vec3(1, 2, 3);
  p.velocity = Vec3(0.01, -0.02, 0.0);
  RigidBody b = disk(p);
  const Vec3 F(0, -3e-3, 1e-3);
  const double dt = 1.0;
  for (int s = 0; s < 500; ++s) b.advance(F, Vec3::Zero(), dt, s * dt);
  const double t = 500;
  const Vec3 exact = p.position + p.velocity * t + 0.5 * F / b.mass() * t * t;
  EXPECT_LT((b.pose().position - exact).norm(), 1e-10);
  EXPECT_LT((b.pose().velocity - (p.velocity + F / b.mass() * t)).norm(), 1e-14);
}

TEST(RigidBody, SymmetricTopPrecessesAtSecondOrder) {
  const double e1 = precession_error(1.0), e2 = precession_error(0.5);
  EXPECT_LT(e1, 1e-3 * 0.03);  // |w| = 0.03: w dt as in a lattice run
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.2) << e1 << " " << e2;
}

TEST(RigidBody, TorqueFreeMotionConservesEnergyAndAngularMomentum) {
  Pose p;
  p.angular_velocity = Vec3(0.02, -0.015, 0.04);
  p.velocity = Vec3(0.01, 0, 0);
  RigidBody b = disk(p);
  const double e0 = b.kinetic_energy();
  const Vec3 L0 = b.angular_momentum();
  for (int s = 0; s < 10000; ++s) b.advance(Vec3::Zero(), Vec3::Zero(), 0.5, s * 0.5);
  EXPECT_NEAR(b.kinetic_energy() / e0, 1.0, 1e-12);
  EXPECT_NEAR(b.angular_momentum().norm() / L0.norm(), 1.0, 1e-12);
  EXPECT_LT((b.angular_momentum() - L0).norm() / L0.norm(), 1e-4);
  EXPECT_NEAR(b.pose().orientation.norm(), 1.0, 1e-14);
}

TEST(RigidBody, ConstantTorqueAboutThePrincipalAxisSpinsItUpLinearly) {
  RigidBody b = disk(Pose{});
  const Vec3 T(0, 0, 2e-2);
  for (int s = 0; s < 100; ++s) b.advance(Vec3::Zero(), T, 1.0, s);
  EXPECT_NEAR(b.pose().angular_velocity.z(), 100 * T.z() / b.inertia_body()(2, 2), 1e-14);
  // The axis of symmetry does not move while it spins about it.
  EXPECT_LT((b.axis() - Vec3(0, 0, 1)).norm(), 1e-12);
}

TEST(RigidBody, FixedAndPrescribedMotion) {
  Pose p;
  p.position = Vec3(5, 5, 5);
  RigidBody fixed = disk(p, Motion::fixed);
  fixed.advance(Vec3(1, 1, 1), Vec3(1, 1, 1), 1.0, 0.0);
  EXPECT_EQ(fixed.pose().position, p.position);
  RigidBody moving = disk(p, Motion::prescribed);
  EXPECT_THROW(moving.advance(Vec3::Zero(), Vec3::Zero(), 1.0, 0.0), std::logic_error);
  moving.set_trajectory([](double t) {
    Pose q;
    q.position = Vec3(5 + 0.01 * t, 5, 5);
    q.velocity = Vec3(0.01, 0, 0);
    q.angular_velocity = Vec3(0, 0, 0.001);
    q.orientation = Quat(Eigen::AngleAxisd(0.001 * t, Vec3::UnitZ()));
    return q;
  });
  moving.advance(Vec3::Zero(), Vec3::Zero(), 1.0, 9.0);
  EXPECT_NEAR(moving.pose().position.x(), 5.1, 1e-14);
  // Material velocity of a rigid motion: v + w x r.
  const Vec3 at = moving.velocity_at(Vec3(5.1, 7, 5));
  EXPECT_NEAR(at.x(), 0.01 - 0.001 * 2, 1e-15);
  EXPECT_TRUE(moving.contains(Vec3(5.1, 5, 5)));
}

TEST(RigidBody, BadInputIsRefused) {
  auto shape = std::make_shared<Sphere>(2.0);
  EXPECT_THROW(RigidBody(shape, 0.0, Pose{}), std::invalid_argument);
  EXPECT_THROW(RigidBody(nullptr, 1.0, Pose{}), std::invalid_argument);
  Pose bad;
  bad.velocity = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(RigidBody(shape, 1.0, bad), std::invalid_argument);
  EXPECT_THROW(settler::enum_from_name<Motion>("floating", "motion"), std::invalid_argument);
}
