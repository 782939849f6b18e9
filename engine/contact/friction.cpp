// The tangential spring-dashpot with its Coulomb cap (see friction.hpp).
#include "contact/friction.hpp"

#include <algorithm>

namespace settler::contact {

using body::Vec3;

TangentialForce friction_force(const LawSettings& s, double me, const Vec3& normal,
                               const Vec3& relative_velocity, double normal_force, double h,
                               Vec3& slip) {
  TangentialForce out;
  const Vec3 vt = relative_velocity - relative_velocity.dot(normal) * normal;
  // The contact frame turns with the bodies: keep the spring in the tangent plane, its length
  // kept, so that turning alone neither loads nor unloads it.
  const double length = slip.norm();
  slip -= slip.dot(normal) * normal;
  if (const double l = slip.norm(); l > 0) slip *= length / l;
  slip += h * vt;
  const double kt = kTangentialRatio * spring_stiffness(s, me);
  const double gt = kTangentialRatio * spring_damping(s, me);
  const Vec3 trial = -kt * slip - gt * vt;
  const double cap = s.friction * std::max(normal_force, 0.0);
  const double size = trial.norm();
  if (size <= cap) {
    out.force = trial;
    return out;
  }
  // Sliding: the force is the cap along the trial's direction, and the spring holds what that
  // force needs beyond the dashpot, so it neither stores nor loses energy past the cap.
  out.sliding = true;
  out.force = size > 0 ? Vec3(trial * (cap / size)) : Vec3::Zero();
  slip = -(out.force + gt * vt) / kt;
  return out;
}

}  // namespace settler::contact
