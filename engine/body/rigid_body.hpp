// A rigid body: a shape with a density, its pose and velocities, and its equations of motion
// (paper eqs 2.20-2.21).
//
// Orientation is a unit quaternion from body to world; the inertia tensor is kept diagonal in
// the body frame, where Euler's equations I dw/dt = T - w x (I w) are integrated. One step:
//   translation  v += dt F/m, x += dt (v_old + v_new)/2       (exact for constant force)
//   rotation     implicit midpoint rule on Euler's equations in the body frame (keeps the
//                energy and |L| of torque-free motion exactly), then
//                q <- q * exp(w_mid dt / 2), renormalised
// Both are second order in dt; the tests hold them to analytic solutions (constant force,
// torque-free precession of a symmetric top) and to the conservation of energy and of world
// angular momentum.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "body/shape.hpp"
#include "common/enum_names.hpp"

namespace settler::body {

using Quat = Eigen::Quaterniond;

enum class Motion { free, fixed, prescribed };
inline const EnumNames<Motion>& enum_names(Motion) {
  static const EnumNames<Motion> t{
      {Motion::free, "free"}, {Motion::fixed, "fixed"}, {Motion::prescribed, "prescribed"}};
  return t;
}

struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();  // world frame
};

// A force and a torque about the body's centre of mass, world frame.
struct Wrench {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

// A pose as 13 numbers (position, quaternion w x y z, velocity, angular velocity) and back,
// for checkpoints.
std::array<double, 13> to_row(const Pose& p);
Pose pose_from_row(const double* row);

// A prescribed motion: the pose at time t (velocities included).
using Trajectory = std::function<Pose(double t)>;

class RigidBody {
 public:
  RigidBody(std::shared_ptr<const Shape> shape, double density, Pose initial,
            Motion motion = Motion::free);

  const Shape& shape() const { return *shape_; }
  Motion motion() const { return motion_; }
  const Pose& pose() const { return pose_; }
  void set_pose(const Pose& p);  // normalises the orientation (for poses a user gives)
  // Exactly this pose, bit for bit (from a checkpoint, or put back after a temporary move):
  // normalising an orientation that is already unit length can move it by an ulp, and a resumed
  // run would then part from the uninterrupted one.
  void restore_pose(const Pose& p) { pose_ = p; }
  void set_trajectory(Trajectory t);  // required for Motion::prescribed

  double density() const { return density_; }
  double mass() const { return mass_; }
  const Mat3& inertia_body() const { return inertia_body_; }
  Mat3 inertia_world() const;
  Mat3 rotation() const { return pose_.orientation.toRotationMatrix(); }

  Vec3 to_body(const Vec3& world_point) const;
  Vec3 to_world(const Vec3& body_point) const;
  bool contains(const Vec3& world_point) const { return shape_->inside(to_body(world_point)); }
  // Velocity of the material point at a world position (rigid motion: v + w x r).
  Vec3 velocity_at(const Vec3& world_point) const;
  Vec3 axis() const { return rotation().col(2); }  // axis of symmetry in the world

  // Advances by dt under a total force and torque (world frame, about the centre of mass).
  // Fixed bodies stay put; prescribed bodies follow their trajectory to time t + dt.
  void advance(const Vec3& force, const Vec3& torque, double dt, double t);

  // The two halves of a velocity-Verlet step, for the sub-stepped DEM of the contact model
  // (forces that depend on the pose need it: advance() would pump energy into a stiff spring):
  // kick changes the velocities only (Euler's equations by the implicit midpoint rule at a
  // fixed orientation), drift moves the pose with the current velocities to time t + dt.
  void kick(const Vec3& force, const Vec3& torque, double dt);
  void drift(double dt, double t);

  double kinetic_energy() const;
  Vec3 angular_momentum() const;  // world frame, about the centre of mass

 private:
  // Euler's equations in the body frame over dt by the implicit midpoint rule, solved by
  // fixed-point iteration (w dt is small, it converges in a few sweeps). A symplectic
  // Runge-Kutta method: it keeps energy and |L| of torque-free motion exactly.
  Vec3 euler_midpoint(const Vec3& w_body, const Vec3& torque_body, double dt) const;
  // Fixed bodies stay, prescribed ones take their pose at t + dt: true if handled so.
  bool moved_otherwise(double dt, double t);

  std::shared_ptr<const Shape> shape_;
  double density_, mass_;
  Mat3 inertia_body_, inertia_body_inv_;
  Motion motion_;
  Pose pose_;
  Trajectory trajectory_;
};

}  // namespace settler::body
