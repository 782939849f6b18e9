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
// and the measured Re of eq 5.2. For one body the pair quantities are absent.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/trajectory.hpp"

namespace settler::analysis {

struct BodySeries {
  std::string name;
  std::vector<double> z_star, x_star, theta, phi, fh_star, fl_star, omega_ratio;
};

struct Observables {
  std::vector<std::int64_t> step;
  std::vector<double> y_star, d_star;  // d_star empty for one body
  std::vector<BodySeries> bodies;
  int leading = 0;         // index of the lowest body over the second half
  double re_measured = 0;  // eq 5.2 over the second half of the rows
};

// weight: (rho_s - rho_f) g V of one body, for the scaled forces.
Observables observables(const io::Trajectory& t, double deq, double weight, double nu);

// Pitch and yaw (degrees) of an axis, as defined above.
double pitch_degrees(const body::Vec3& axis);
double yaw_degrees(const body::Vec3& axis);

void write_csv(const Observables& o, const std::filesystem::path& path);

}  // namespace settler::analysis
