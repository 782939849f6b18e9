// What the classifier looks at: features of a two-disk run computed from its section 5
// observables and its contact episodes, after the transient. Each is documented where it is
// declared; every threshold is a named field of Thresholds (docs/CLASSIFIER.md lists them).
//
// The analysis window is the rows after `transient_fraction` of the run (eq 5.2's Re uses the
// same second half). Contacts are counted over the whole run: a single collision happens early.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/observables.hpp"
#include "io/trajectory.hpp"

namespace settler::analysis {

struct Thresholds {
  // The window and what is too short to tell.
  double transient_fraction = 0.5;  // rows before this share of the run are the transient
  int min_window_rows = 32;         // fewer rows in the window: too short
  double min_window_fall = 10;      // d_eq the leading disk must fall within the window
  int min_cycles = 3;               // an oscillation needs this many cycles in the window
  // Dynamics.
  double steady_angle = 2;        // degrees: pitch and yaw amplitude (and drift) of a steady fall
  double steady_slope = 0.02;     // amplitude (and drift) of the path slopes dZ*/dY*, dX*/dY*
  double periodic_peak = 0.5;     // spectral share of the strongest line of a periodic swing
  double unsettled_change = 0.3;  // amplitude change between window halves: not settled
  double tumble_turns = 0.5;      // net turns of the axis in the window: tumbling
  // Planar (regime I) or three-dimensional (regime II) motion.
  double planar_yaw = 10;     // degrees: largest |phi| in the window of a planar motion
  double planar_drift = 0.5;  // d_eq: range of X* (out of the release plane) in the window
  // Orientation: mean tilt of the axis from the vertical (0 = broadside-on falling).
  double axis_vertical = 45;  // degrees: below, the axis counts as vertical; above, horizontal
  // Contacts (Figure 20b).
  double merge_fall = 0.5;         // d_eq of fall between two episodes that count as one
  double enduring_fraction = 0.8;  // share of the window in contact, lasting to the end
  double late_contact_fall = 5;    // d_eq: a contact at the end this long may be enduring
  double closing_rate = 0.005;     // -dD*/dY* at the end above this: the disks still close in
  double closing_distance = 3;     // ... while D* is below this
  double closing_window = 5;       // d_eq of fall at the end over which dD*/dY* is measured
};

// A disk-disk contact: raw episodes (io::ContactEpisode) less than merge_fall apart, joined.
struct Contact {
  std::int64_t first = 0, last = 0;  // steps
  double y_first = 0, y_last = 0;    // Y* at those steps
  double min_gap = 0;                // cells
  double peak_force = 0;             // largest |F_L + F_ss| over the buoyant weight
  bool solid = false;                // the disks overlapped
  int raw = 0;                       // raw episodes joined
};

struct ContactFeatures {
  bool logged = true;               // episodes logged every step (false: sampled at output rows)
  int raw_episodes = 0;             // disk-disk episodes as logged
  std::vector<Contact> contacts;    // merged
  int wall_episodes = 0;            // disk-wall episodes (a wall too close is worth knowing)
  double window_fraction = 0;       // share of the window's steps in disk-disk contact
  bool at_end = false;              // in contact at the last step
  double last_fall = 0;             // d_eq fallen during the last contact
  double last_window_fraction = 0;  // share of the window covered by the last contact
  double d_star_end = 0, d_star_min = 0;
  double closing_rate = 0;  // -dD*/dY* over the last closing_window of fall
};

struct BodyFeatures {
  std::string name;
  double theta_amplitude = 0;  // settled (second half of the window) pitch amplitude, degrees
  double phi_amplitude = 0;    // settled yaw amplitude, degrees (0 where phi_is_yaw)
  double slope_amplitude = 0;  // settled amplitude of dZ*/dY* or dX*/dY*, the larger
  double angle_drift = 0;    // degrees: change of the fitted trend of pitch or yaw over the window
  double slope_drift = 0;    // change of the fitted trend of the path slopes over the window
  double peak_fraction = 0;  // spectral share of the strongest line of the swing signal
  int cycles = 0;            // that line's cycles in the window
  double cycle_fall = 0;     // d_eq fallen per cycle
  double amplitude_change = 0;  // of the swing signal between the window's halves
  double net_turns = 0;         // net rotation of the axis about horizontal axes / 360 degrees
  double tilt_mean = 0;         // mean angle of the axis from the vertical, degrees
  double phi_max = 0;           // largest |phi| in the window, degrees (0 where phi_is_yaw)
  bool phi_is_yaw = false;      // axis near horizontal: phi turns the disk about the vertical,
                                // a neutral direction, left out of steadiness and planarity
  double x_range = 0;           // range of X* in the window, d_eq
  double omega_ratio = 0;       // mean omega_l/omega_d in the window (Figure 19)
  std::string swing_signal;     // "theta" or "phi": the one the spectrum is taken of
};

struct Features {
  std::size_t rows = 0, window_rows = 0;
  std::int64_t last_step = 0, window_first_step = 0;
  double total_fall = 0, window_fall = 0;  // d_eq
  double re_measured = 0;
  std::vector<BodyFeatures> bodies;
  ContactFeatures contact;
};

// Episodes rebuilt from the interactions recorded at output rows, for trajectories written
// before the per-step log existed: a contact shorter than the output interval can be missed.
std::vector<io::ContactEpisode> sampled_episodes(const io::Trajectory& t);

// weight: (rho_s - rho_f) g V of one disk, to scale the episodes' forces.
Features compute_features(const Observables& o, const std::vector<io::ContactEpisode>& episodes,
                          bool episodes_logged, double weight, const Thresholds& t = {});

nlohmann::json to_json(const Features& f);
nlohmann::json to_json(const Thresholds& t);

}  // namespace settler::analysis
