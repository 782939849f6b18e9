// Rigid-body state and its integrator (see rigid_body.hpp).
#include "body/rigid_body.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::body {

RigidBody::RigidBody(std::shared_ptr<const Shape> shape, double density, Pose initial,
                     Motion motion)
    : shape_(std::move(shape)), density_(density), motion_(motion), pose_(initial) {
  if (!shape_) throw std::invalid_argument("body.shape: missing");
  if (!std::isfinite(density) || density <= 0)
    throw std::invalid_argument(fmt::format("body.density: {} must be positive", density));
  if (!pose_.position.allFinite() || !pose_.velocity.allFinite() ||
      !pose_.angular_velocity.allFinite() || !pose_.orientation.coeffs().allFinite() ||
      pose_.orientation.norm() < 1e-12)
    throw std::invalid_argument("body.pose: position, velocities and orientation must be finite");
  pose_.orientation.normalize();
  mass_ = density_ * shape_->volume();
  inertia_body_ = density_ * shape_->unit_inertia();
  inertia_body_inv_ = inertia_body_.inverse();
}

void RigidBody::set_pose(const Pose& p) {
  pose_ = p;
  pose_.orientation.normalize();
}

void RigidBody::set_trajectory(Trajectory t) {
  trajectory_ = std::move(t);
}

Mat3 RigidBody::inertia_world() const {
  const Mat3 R = rotation();
  return R * inertia_body_ * R.transpose();
}

Vec3 RigidBody::to_body(const Vec3& p) const {
  return pose_.orientation.conjugate() * (p - pose_.position);
}

Vec3 RigidBody::to_world(const Vec3& p) const {
  return pose_.orientation * p + pose_.position;
}

Vec3 RigidBody::velocity_at(const Vec3& p) const {
  return pose_.velocity + pose_.angular_velocity.cross(p - pose_.position);
}

namespace {
// exp of a pure quaternion (0, v): a rotation by |2v| about v.
Quat quat_exp(const Vec3& v) {
  const double a = v.norm();
  if (a < 1e-300) return Quat::Identity();
  const Vec3 s = std::sin(a) / a * v;
  return Quat(std::cos(a), s.x(), s.y(), s.z());
}
}  // namespace

Vec3 RigidBody::euler_midpoint(const Vec3& w, const Vec3& torque_body, double dt) const {
  Vec3 w_new = w;
  for (int it = 0; it < 50; ++it) {
    const Vec3 wm = 0.5 * (w + w_new);
    const Vec3 next = w + dt * inertia_body_inv_ * (torque_body - wm.cross(inertia_body_ * wm));
    const bool done = (next - w_new).norm() <= 1e-15 * (next.norm() + 1e-300);
    w_new = next;
    if (done) break;
  }
  return w_new;
}

std::array<double, 13> to_row(const Pose& p) {
  return {p.position.x(),        p.position.y(),    p.position.z(),         p.orientation.w(),
          p.orientation.x(),     p.orientation.y(), p.orientation.z(),      p.velocity.x(),
          p.velocity.y(),        p.velocity.z(),    p.angular_velocity.x(), p.angular_velocity.y(),
          p.angular_velocity.z()};
}

Pose pose_from_row(const double* r) {
  Pose p;
  p.position = Vec3(r[0], r[1], r[2]);
  p.orientation = Quat(r[3], r[4], r[5], r[6]);
  p.velocity = Vec3(r[7], r[8], r[9]);
  p.angular_velocity = Vec3(r[10], r[11], r[12]);
  return p;
}

bool RigidBody::moved_otherwise(double dt, double t) {
  switch (motion_) {
    case Motion::fixed:
      return true;
    case Motion::prescribed:
      if (!trajectory_) throw std::logic_error("prescribed body without a trajectory");
      set_pose(trajectory_(t + dt));
      return true;
    case Motion::free:
      break;
  }
  return false;
}

void RigidBody::advance(const Vec3& force, const Vec3& torque, double dt, double t) {
  if (moved_otherwise(dt, t)) return;
  const Vec3 v_old = pose_.velocity;
  pose_.velocity += dt / mass_ * force;
  pose_.position += 0.5 * dt * (v_old + pose_.velocity);

  // Rotation: Euler's equations by the implicit midpoint rule, then the orientation.
  const Quat& q = pose_.orientation;
  const Vec3 w = q.conjugate() * pose_.angular_velocity;
  const Vec3 w_new = euler_midpoint(w, q.conjugate() * torque, dt);
  const Vec3 w_mid = 0.5 * (w + w_new);
  Quat q_new = q * quat_exp(0.5 * dt * w_mid);
  q_new.normalize();
  pose_.orientation = q_new;
  pose_.angular_velocity = q_new * w_new;
}

void RigidBody::kick(const Vec3& force, const Vec3& torque, double dt) {
  if (motion_ != Motion::free) return;
  pose_.velocity += dt / mass_ * force;
  const Quat& q = pose_.orientation;
  pose_.angular_velocity =
      q * euler_midpoint(q.conjugate() * pose_.angular_velocity, q.conjugate() * torque, dt);
}

void RigidBody::drift(double dt, double t) {
  if (moved_otherwise(dt, t)) return;
  pose_.position += dt * pose_.velocity;
  const Vec3 w = pose_.orientation.conjugate() * pose_.angular_velocity;
  Quat q_new = pose_.orientation * quat_exp(0.5 * dt * w);
  q_new.normalize();
  pose_.orientation = q_new;
  pose_.angular_velocity = q_new * w;
}

double RigidBody::kinetic_energy() const {
  const Vec3 wb = pose_.orientation.conjugate() * pose_.angular_velocity;
  return 0.5 * mass_ * pose_.velocity.squaredNorm() + 0.5 * wb.dot(inertia_body_ * wb);
}

Vec3 RigidBody::angular_momentum() const {
  return inertia_world() * pose_.angular_velocity;
}

}  // namespace settler::body
