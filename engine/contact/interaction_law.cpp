// Lubrication and solid contact laws (see interaction_law.hpp).
#include "contact/interaction_law.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::contact {

Layers paper_layers(Partner p) {
  return p == Partner::body ? Layers{0.125, 0.001, -0.005} : Layers{0.15, 0.001, -0.005};
}

double lubrication_lambda(Partner p, double e) {
  const double l = std::log(e);
  if (p == Partner::body) return 1 / (2 * e) - 0.45 * l - 3.0 / 56 * e * l + 1.346;
  return 1 / e - 0.2 * l - 1.0 / 21 * e * l + 0.9713;
}

void LawSettings::validate() const {
  auto bad = [](const char* field, double v, const char* allowed) {
    throw std::invalid_argument(fmt::format("contact.{}: {} (allowed: {})", field, v, allowed));
  };
  if (!(layers.eps0 > layers.eps1 && layers.eps1 > 0)) bad("eps1", layers.eps1, "0 < eps1 < eps0");
  if (!(layers.eps2 < 0)) bad("eps2", layers.eps2, "< 0");
  if (!(viscosity >= 0) || !std::isfinite(viscosity)) bad("viscosity", viscosity, ">= 0");
  if (!(restitution > 0 && restitution <= 1)) bad("restitution", restitution, "0 < e_d <= 1");
  if (!(contact_steps > 0) || !std::isfinite(contact_steps))
    bad("contact_steps", contact_steps, "> 0");
  if (!(dt > 0)) bad("dt", dt, "> 0");
  if (!(friction >= 0) || !std::isfinite(friction)) bad("friction", friction, ">= 0 (0: none)");
  if (!(handoff_cells >= 0) || !std::isfinite(handoff_cells))
    bad("handoff_cells", handoff_cells, ">= 0 (0: the paper's eps0)");
  if (!(face_handoff_cells >= 0) || !std::isfinite(face_handoff_cells))
    bad("face_handoff_cells", face_handoff_cells, ">= 0 (0: no squeeze film)");
}

double spring_stiffness(const LawSettings& s, double me) {
  const double tc = s.contact_steps * s.dt, le = std::log(s.restitution);
  return me * (std::numbers::pi * std::numbers::pi + le * le) / (tc * tc);
}

double spring_damping(const LawSettings& s, double me) {
  return -2 * me * std::log(s.restitution) / (s.contact_steps * s.dt);
}

NormalForce normal_force(Partner p, const LawSettings& s, double gap, double vn, double rc,
                         double r_star, double me) {
  NormalForce f;
  const double eps = gap / rc;
  const Layers& L = s.layers;
  const double eps0 = s.onset(rc);
  if (s.lubrication && s.viscosity > 0 && eps < eps0 && eps >= L.eps2 && eps0 > L.eps1) {
    const double e = std::max(eps, L.eps1);  // saturated below eps1
    f.lubrication = -6 * std::numbers::pi * s.viscosity * r_star * vn *
                    (lubrication_lambda(p, e) - lubrication_lambda(p, eps0));
  }
  if (eps < 0) {
    f.touching = true;
    if (s.solid_contact) f.solid = spring_stiffness(s, me) * (-gap) - spring_damping(s, me) * vn;
  }
  return f;
}

}  // namespace settler::contact
