// Coulomb friction of a solid contact: a tangential spring-dashpot capped at mu times the normal
// force (Cundall & Strack 1979), the standard DEM extension that the paper's normal law (eqs
// 2.15-2.19) leaves out. Real disks resting in a Y-configuration touch with friction; the model
// without it lets the rim slide over the face freely (issue 35 asks whether that matters).
//
// The spring's elongation `slip` is the tangential displacement of the contact point since the
// contact began, kept in the current tangent plane; while the cap holds (sliding) it is reset to
// what the capped force needs. Stiffness and damping are fixed fractions of the normal ones,
//   k_t = kTangentialRatio k_n,   gamma_t = kTangentialRatio beta_n,
// the linear-spring ratio 2/7 of a sphere's, which sets the tangential oscillation near the
// normal one so the normal law's sub-steps resolve both.
#pragma once

#include "body/rigid_body.hpp"
#include "contact/interaction_law.hpp"

namespace settler::contact {

inline constexpr double kTangentialRatio = 2.0 / 7.0;

struct TangentialForce {
  body::Vec3 force = body::Vec3::Zero();  // on the second partner; the first feels minus it
  bool sliding = false;                   // the cap held
};

// One evaluation at a touching contact. normal: the unit contact normal; vt_full: the second
// partner's velocity relative to the first at the contact point; normal_force: the solid
// normal force (F_ss >= 0 pushes apart; a negative one gives no friction); me: m_e;
// h: the time since the last evaluation (0: evaluate without moving the spring).
TangentialForce friction_force(const LawSettings& s, double me, const body::Vec3& normal,
                               const body::Vec3& relative_velocity, double normal_force, double h,
                               body::Vec3& slip);

}  // namespace settler::contact
