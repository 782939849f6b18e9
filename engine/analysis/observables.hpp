// The observables of the paper's section 5, per trajectory row, from a run's trajectory:
//   Y*        fall of the leading (lowest) body since release, / d_eq (positive downwards)
//   Z*_i      z displacement of body i since release, / d_eq
//   X*_i      x displacement (out of the plane of release, y-z), / d_eq
//   theta_i   pitch: angle from the vertical y to the projection l' of the axis on the y-z
//             plane (Figure 6a), in (-90, 90] degrees (the axis is a line: a and -a agree)
//   phi_i     yaw: angle from l' to the axis, in [-90, 90] degrees, positive towards +x
//   F_H*_i    eq 5.1: F_H^i . n_ji / ((rho_s - rho_f) g V), n_ji from body j to body i
//   F_L*_i    the same for lubrication plus solid contact (section 5.2 counts both in F_L)
//   D*        centre distance / d_eq
//   omega_l/omega_d  spin about the axis over the rate about a diameter (Figure 19)
// and the measured Re of eq 5.2, along the direction of gravity (the paper's is -y). For one
// body the pair quantities are absent. Every body's position, velocity and hydrodynamic force
// and torque are kept as well, in lattice units and, for a scene written in SI, in SI.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/trajectory.hpp"

namespace settler::analysis {

struct BodySeries {
  std::string name;
  std::vector<double> z_star, x_star, theta, phi, fh_star, fl_star, omega_ratio;
  std::vector<body::Vec3> position, velocity, force, torque;  // lattice units, hydrodynamic
};

// Lattice to SI: metres per cell, seconds per step, kilograms per lattice mass unit.
struct SiScale {
  double dx = 1, dt = 1, mass = 1;
};

struct Observables {
  std::vector<std::int64_t> step;
  std::vector<double> y_star, d_star;  // d_star empty for one body
  std::vector<BodySeries> bodies;
  std::vector<double> time;   // lattice time of each row
  int leading = 0;            // index of the lowest body (farthest along gravity), second half
  double re_measured = 0;     // eq 5.2 over the second half of the rows, along gravity
  double settling_speed = 0;  // the leading body's mean speed along gravity, second half
};

// weight: (rho_s - rho_f) g V of one body, for the scaled forces. down: the direction of
// gravity (any length; zero means the paper's -y).
Observables observables(const io::Trajectory& t, double deq, double weight, double nu,
                        const body::Vec3& down = body::Vec3(0, -1, 0));

// Pitch and yaw (degrees) of an axis, as defined above.
double pitch_degrees(const body::Vec3& axis);
double yaw_degrees(const body::Vec3& axis);

// With `si`, every body's position (m), velocity (m/s), force (N) and torque (N m) in SI beside
// the lattice columns, and the time in seconds.
void write_csv(const Observables& o, const std::filesystem::path& path,
               const SiScale* si = nullptr);

}  // namespace settler::analysis
