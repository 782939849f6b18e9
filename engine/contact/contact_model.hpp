// Lubrication and solid contact between bodies and against the domain walls, with the DEM
// sub-stepping that a stiff contact needs (paper sections 2.1.2 and 2.2).
//
// Each fluid step: a broad phase keeps only the pairs (and body-wall pairs) whose bounding
// spheres can come within the lubrication range during the step; if none, the bodies advance
// as without contacts. Otherwise the step is cut into sub-steps of velocity Verlet, the
// hydrodynamic and external wrenches held fixed, and the narrow phase and the interaction law
// evaluated at every sub-step, so that a contact lasting N_c fluid steps is followed in at
// least `substeps_per_contact` sub-steps and the lubrication damping stays well inside the
// explicit stability limit. Per interaction and per step, the lubrication and contact forces
// (averaged over the sub-steps), the smallest gap and a contact flag are kept for the analysis.
#pragma once

#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "body/rigid_body.hpp"
#include "contact/contact_geometry.hpp"
#include "contact/interaction_law.hpp"

namespace settler::contact {

struct ContactSettings {
  LawSettings pair{paper_layers(Partner::body)};
  LawSettings wall{paper_layers(Partner::wall)};
  std::vector<Wall> walls;
  bool pairs = true;              // body-body interactions (false: walls only)
  int substeps_per_contact = 40;  // DEM sub-steps over one contact duration N_c dt
  int max_substeps = 200;         // beyond this a step is refused (ContactTooStiff)
  void validate() const;
};

// One interaction during one fluid step. `b` is a body index; `a` is a body index, or -1 - k
// for wall k. Forces are those on b (a feels the opposite), averaged over the step.
struct InteractionRecord {
  int a = 0, b = 0;
  double gap = 0;  // smallest gap during the step
  Vec3 normal{0, 0, 1}, point{0, 0, 0};
  Vec3 lubrication = Vec3::Zero(), contact = Vec3::Zero();
  bool touching = false;
  // The gap was below the paper's eps0 R_c at some sub-step: the paper's contact (section 5.2),
  // a property of the geometry, whatever gap the lattice hands to the model at (handoff_cells).
  bool in_range = false;
  Feature feature_a = Feature::rim, feature_b = Feature::rim;
};

class ContactTooStiff : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ContactModel {
 public:
  explicit ContactModel(ContactSettings s);

  // One fluid step of duration dt from time t: bodies advance under base[i] (hydrodynamic +
  // external wrenches, constant over the step) plus the interactions.
  void advance(std::vector<body::RigidBody>& bodies, const std::vector<body::Wrench>& base,
               double t, double dt);

  // Interactions that acted during the last step, and their sums per body.
  const std::vector<InteractionRecord>& records() const { return records_; }
  const std::vector<body::Wrench>& lubrication_on() const { return lubrication_on_; }
  const std::vector<body::Wrench>& contact_on() const { return contact_on_; }
  int last_substeps() const { return last_substeps_; }
  const ContactSettings& settings() const { return settings_; }

  // Checkpoints: the last normal of every pair (seeds of the narrow phase) as a flat list of
  // (a, b, nx, ny, nz) rows.
  std::vector<double> saved_normals() const;
  void restore_normals(const std::vector<double>& rows);
  // The same for the friction springs of the contacts that hold one: (a, b, sx, sy, sz) rows.
  std::vector<double> saved_slips() const;
  void restore_slips(const std::vector<double>& rows);

  // The interaction wrenches for the current state, added into `out` (used by advance; public
  // for tests). `weight` scales what is added to the step's records.
  void add_interactions(const std::vector<body::RigidBody>& bodies, std::vector<body::Wrench>& out,
                        double weight);

 private:
  struct Candidate {
    int a, b;      // a < 0: wall -1 - a
    double reach;  // gap below which the law acts
    InteractionRecord record;
    bool seen = false;
  };
  int broad_phase(const std::vector<body::RigidBody>& bodies, double dt);
  void interact(const std::vector<body::RigidBody>& bodies, Candidate& c,
                std::vector<body::Wrench>& out, double weight);

  ContactSettings settings_;
  std::vector<Candidate> candidates_;
  std::vector<InteractionRecord> records_;
  std::vector<body::Wrench> lubrication_on_, contact_on_;
  std::map<std::pair<int, int>, Vec3> normals_;  // last normal per pair: seeds the narrow phase
  std::map<std::pair<int, int>, Vec3> slips_;    // friction spring per touching pair (friction.hpp)
  double slip_dt_ = 0;  // time since the springs last moved: 0 at a step's first evaluation
  int last_substeps_ = 0;
  double sub_dt_ = 1;  // the current sub-step: the squeeze film's implicit damping needs it
};

}  // namespace settler::contact
