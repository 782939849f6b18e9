// Trajectories of the bodies in HDF5: per body and per output step the pose, the velocities and
// the forces of each kind (hydrodynamic, lubrication, solid contact) with their torques, and per
// interaction the gap, the contact flag and the forces (what the classifier reads).
//
// Layout of the file (float64, rows in step order):
//   /bodies/<name>/step (int64), time, position (n x 3), velocity, orientation (n x 4: w x y z),
//                  angular_velocity, hydro_force, hydro_torque, lubrication_force,
//                  lubrication_torque, contact_force, contact_torque
//   /interactions/step (int64), a, b (body indices; a = -1 - k for domain wall k), gap, touching,
//                  normal (n x 3), point, lubrication, contact
//   /episodes/a, b, first, last (int64 steps), min_gap, peak_force, solid: every stretch of
//                  consecutive steps in which a pair interacted (logged every step, not only
//                  at output steps, so a collision shorter than the output interval is kept)
// The whole file is rewritten to a temporary name and renamed over the old one, so a reader (or
// a crash) only ever sees a complete file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "body/rigid_body.hpp"
#include "contact/contact_model.hpp"

namespace settler::io {

struct BodyRow {
  std::int64_t step = 0;
  double time = 0;
  body::Pose pose;
  body::Wrench hydro, lubrication, contact;
};

// A stretch of consecutive steps in which a pair (a, b; a < 0 for a wall) was within the
// lubrication range or touching: the paper's contact (gap below eps0, F_L invoked, section 5.2).
struct ContactEpisode {
  int a = 0, b = 0;
  std::int64_t first = 0, last = 0;  // steps, inclusive
  double min_gap = 0;                // cells
  double peak_force = 0;             // largest |F_L + F_ss| of a step
  bool solid = false;                // the solids overlapped at some step
};

// Adds what one interaction did at `step` to the episode log: extends its pair's latest
// episode if that ended at most `join_within` steps before, else opens a new one. Records of
// pairs only within the broad phase's reach (no force, not touching) are not contacts.
void add_to_episodes(std::vector<ContactEpisode>& episodes, const contact::InteractionRecord& rec,
                     std::int64_t step, std::int64_t join_within);

struct InteractionRow {
  std::int64_t step = 0;
  contact::InteractionRecord record;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<std::string> body_names);  // throws on bad or repeated names

  // One output step: every body's state, its hydrodynamic wrench, and what the contact model
  // (if any) did during the step.
  void record(std::int64_t step, double time, const std::vector<body::RigidBody>& bodies,
              const std::vector<body::Wrench>& hydro, const contact::ContactModel* contacts);

  // Every step (not only output steps): extends or opens the episodes of the pairs that
  // interacted during the step.
  void log_contacts(std::int64_t step, const contact::ContactModel* contacts);

  void write(const std::filesystem::path& path) const;
  static Trajectory read(const std::filesystem::path& path);

  // Drops the rows after `step` (a run resumed from a checkpoint at that step); an episode that
  // went on past it ends there, and the resumed run extends it again.
  void truncate_after(std::int64_t step);

  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::vector<BodyRow>>& bodies() const { return rows_; }
  const std::vector<InteractionRow>& interactions() const { return interactions_; }
  const std::vector<ContactEpisode>& episodes() const { return episodes_; }
  // False for a file written before the episode log existed: contacts cannot be counted.
  bool episodes_logged() const { return episodes_logged_; }

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<BodyRow>> rows_;
  std::vector<InteractionRow> interactions_;
  std::vector<ContactEpisode> episodes_;
  bool episodes_logged_ = true;
};

}  // namespace settler::io
