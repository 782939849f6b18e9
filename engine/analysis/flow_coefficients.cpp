// Drag, lift and Strouhal number of a body in a stream (see flow_coefficients.hpp).
#include "analysis/flow_coefficients.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace settler::analysis {

using body::Vec3;

double projected_area(const body::Shape& s, const Vec3& axis, const Vec3& e) {
  if (const auto* c = dynamic_cast<const body::Cylinder*>(&s)) {
    // The two faces' shadow plus the side's: pi r^2 |cos| + 2 r l |sin|.
    const double cosine = std::abs(axis.normalized().dot(e.normalized()));
    const double sine = std::sqrt(std::max(0.0, 1 - cosine * cosine));
    return std::numbers::pi * c->radius() * c->radius() * cosine +
           2 * c->radius() * c->length() * sine;
  }
  const double r = s.bounding_radius();  // a sphere
  return std::numbers::pi * r * r;
}

FlowCoefficients flow_coefficients(const io::Trajectory& t, int body, const body::Shape& shape,
                                   const Vec3& stream, double density) {
  const double speed = stream.norm();
  if (!(speed > 0)) throw std::invalid_argument("flow coefficients: the stream has no velocity");
  const auto& rows = t.bodies().at(std::size_t(body));
  FlowCoefficients out;
  out.speed = speed;
  const std::size_t first = rows.size() / 2;
  out.rows = int(rows.size() - first);
  if (out.rows < 1) return out;
  const Vec3 e = stream / speed;
  const Vec3 axis = rows.back().pose.orientation * Vec3::UnitZ();
  out.area = projected_area(shape, axis, e);
  out.length = 2 * shape.bounding_radius();
  if (const auto* c = dynamic_cast<const body::Cylinder*>(&shape)) out.length = c->diameter();
  const double q = 0.5 * density * speed * speed * out.area;  // dynamic pressure x area

  // Transverse force: mean and covariance, whose main axis is the lift direction.
  Vec3 mean = Vec3::Zero();
  double drag = 0;
  for (std::size_t i = first; i < rows.size(); ++i) {
    const Vec3 f = rows[i].hydro.force;
    drag += f.dot(e);
    mean += f - f.dot(e) * e;
  }
  drag /= out.rows;
  mean /= out.rows;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = first; i < rows.size(); ++i) {
    const Vec3 f = rows[i].hydro.force, d = f - f.dot(e) * e - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Vec3 lift = eig.eigenvalues()(2) > 1e-24 * out.rows ? Vec3(eig.eigenvectors().col(2)) : mean;
  if (!(lift.norm() > 0)) lift = e.unitOrthogonal();
  lift = (lift - lift.dot(e) * e).normalized();
  if (lift.dot(mean) < 0) lift = -lift;  // the mean lift, if any, counts positive
  out.lift_direction = lift;
  out.drag = drag / q;

  double lift_mean = 0, lift_sq = 0;
  for (std::size_t i = first; i < rows.size(); ++i) lift_mean += rows[i].hydro.force.dot(lift);
  lift_mean /= out.rows;
  for (std::size_t i = first; i < rows.size(); ++i) {
    const double d = rows[i].hydro.force.dot(lift) - lift_mean;
    lift_sq += d * d;
  }
  out.lift_mean = lift_mean / q;
  out.lift_rms = std::sqrt(lift_sq / out.rows) / q;

  // Frequency from the upward crossings of the mean, interpolated between rows.
  std::vector<double> crossings;
  for (std::size_t i = first + 1; i < rows.size(); ++i) {
    const double a = rows[i - 1].hydro.force.dot(lift) - lift_mean;
    const double b = rows[i].hydro.force.dot(lift) - lift_mean;
    if (a < 0 && b >= 0)
      crossings.push_back(rows[i - 1].time + (rows[i].time - rows[i - 1].time) * (-a / (b - a)));
  }
  // Only a lift that fluctuates (rms above 1 % of the drag) has a frequency: a steady wake's
  // round-off crosses its mean too.
  if (crossings.size() >= 3 && out.lift_rms > kLiftFluctuationShare * std::abs(out.drag)) {
    const double f = double(crossings.size() - 1) / (crossings.back() - crossings.front());
    out.strouhal = f * out.length / speed;
  }
  return out;
}

}  // namespace settler::analysis
