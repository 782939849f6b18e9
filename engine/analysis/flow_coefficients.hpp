// Drag and lift coefficients and the Strouhal number of a body held in a stream (a velocity
// inlet), from its hydrodynamic force in the trajectory:
//   C_D = 2 F . e_U / (rho U^2 A),   C_L = 2 F . e_L / (rho U^2 A),   St = f D / U,
// A the body's area projected on the plane normal to the stream, D its diameter, e_L the
// transverse direction along which the force fluctuates most (the mean transverse force's
// direction if it does not fluctuate), f the frequency of the lift's upward crossings of its
// mean. Means over the second half of the rows, as for the settling Re (eq 5.2).
#pragma once

#include <optional>

#include "body/shape.hpp"
#include "io/trajectory.hpp"

namespace settler::analysis {

// The lift's rms, as a share of the drag, below which the wake counts as steady (no St).
inline constexpr double kLiftFluctuationShare = 0.01;

struct FlowCoefficients {
  double drag = 0;                     // mean C_D
  double lift_mean = 0, lift_rms = 0;  // C_L: mean, and rms about it
  body::Vec3 lift_direction{0, 0, 0};  // e_L
  std::optional<double> strouhal;      // none if the lift crosses its mean fewer than 3 times
  double area = 0, length = 0, speed = 0;
  int rows = 0;  // rows in the window
};

// Projected area of a shape with axis `axis` (world) on the plane normal to unit e.
double projected_area(const body::Shape& s, const body::Vec3& axis, const body::Vec3& e);

// body: index in the trajectory; stream: the free-stream velocity (lattice units); density of
// the fluid (1 in lattice units). Throws std::invalid_argument for a zero stream.
FlowCoefficients flow_coefficients(const io::Trajectory& t, int body, const body::Shape& shape,
                                   const body::Vec3& stream, double density = 1);

}  // namespace settler::analysis
