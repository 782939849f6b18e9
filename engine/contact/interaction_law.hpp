// The normal interaction of two bodies, or a body and a wall, across a gap the lattice cannot
// resolve: multilayer lubrication and a damped-spring solid contact (paper eqs 2.15-2.19,
// Figure 3). Pure functions of the gap and the approach speed; the contact model applies them.
//
//   eps = gap / R_c                    (R_c = min(r, l/2), the smaller partner's for a pair)
//   eps >= eps0          nothing
//   eps1 < eps < eps0    F_L = -6 pi mu R* v_n [lambda(eps) - lambda(eps0)]        (2.15)
//   0 <= eps <= eps1     F_L at eps1 (the lubrication saturates)
//   eps2 <= eps < 0      F_L(eps1) + F_ss,  F_ss = k_n |gap| - beta_n v_n           (2.17)
//   eps < eps2           F_ss alone
// with v_n = d(gap)/dt (negative while approaching), R* = R_i R_j/(R_i + R_j) for a pair and
// R_i for a wall, and the spring of eqs 2.18-2.19 written with positive constants:
//   k_n = m_e (pi^2 + ln^2 e_d) / (N_c dt)^2,   beta_n = -2 m_e ln(e_d) / (N_c dt),
// m_e = m_i m_j/(m_i + m_j) (m_i for a wall). Over a contact of duration N_c dt this spring and
// dashpot return the approach speed times e_d exactly. Positive forces push the partners apart.
// eps0 is the hand-off: the paper's eps0 (a fraction of R_c), or, with a hand-off in
// cells h_c, eps0 = h_c / R_c, so that the model adds only what the lattice no longer resolves
// (at tau ~1 the resolved force follows the exact resistance down to about h_c at any body
// size; a threshold in body sizes double-counts on large bodies and misses the unresolved part
// on small ones. Below tau ~0.9 the lattice itself over-resists the closing gap: docs/CONTACTS.md).
#pragma once

namespace settler::contact {

enum class Partner { body, wall };

// Critical scaled gaps of Figure 3; the paper's values are the defaults.
struct Layers {
  double eps0, eps1, eps2;
};
Layers paper_layers(Partner p);  // body: 0.125, 0.001, -0.005; wall: 0.15, 0.001, -0.005

// lambda(eps) of eq 2.16a (between bodies) or 2.16b (against a wall), eps > 0.
double lubrication_lambda(Partner p, double eps);

struct LawSettings {
  Layers layers;
  double handoff_cells = 0;       // > 0: eps0 = handoff_cells / R_c; 0: layers.eps0 (the paper's)
  double face_handoff_cells = 0;  // > 0: faces closing parallel get the squeeze film below it
  double viscosity = 0;           // dynamic viscosity mu_f (rho_f nu); 0 turns lubrication off
  double restitution = 0.97;      // e_d
  double contact_steps = 8;       // N_c: contact duration in fluid steps
  double friction = 0;            // Coulomb mu of a solid contact (contact/friction); 0: none
  double dt = 1;                  // the fluid time step
  bool lubrication = true;
  bool solid_contact = true;
  void validate() const;  // throws std::invalid_argument naming the field
  // eps0 for a characteristic size R_c: where the lattice hands the gap to the model.
  double onset(double rc) const { return handoff_cells > 0 ? handoff_cells / rc : layers.eps0; }
};

struct NormalForce {
  double lubrication = 0;  // F_L
  double solid = 0;        // F_ss
  bool touching = false;   // eps < 0
};

// gap: signed gap; vn: d(gap)/dt at the contact point; rc: R_c for eps; r_star: R*; me: m_e.
NormalForce normal_force(Partner p, const LawSettings& s, double gap, double vn, double rc,
                         double r_star, double me);

double spring_stiffness(const LawSettings& s, double me);  // k_n
double spring_damping(const LawSettings& s, double me);    // beta_n

}  // namespace settler::contact
