// Cylinder and sphere geometry (see shape.hpp).
#include "body/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::body {

namespace {
void check_size(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0)
    throw std::invalid_argument(fmt::format("{}: {} must be a positive finite length", field, v));
}
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Cylinder::Cylinder(double diameter, double length) : r_(0.5 * diameter), l_(length) {
  check_size("cylinder.diameter", diameter);
  check_size("cylinder.length", length);
}

double Shape::equivalent_diameter() const {
  return std::cbrt(6 / std::numbers::pi * volume());
}

double Cylinder::volume() const {
  return std::numbers::pi * r_ * r_ * l_;
}

Mat3 Cylinder::unit_inertia() const {
  const double m = volume();
  const double ixx = m * (3 * r_ * r_ + l_ * l_) / 12.0;
  return Vec3(ixx, ixx, 0.5 * m * r_ * r_).asDiagonal();
}

bool Cylinder::inside(const Vec3& p) const {
  return p.x() * p.x() + p.y() * p.y() <= r_ * r_ && std::abs(p.z()) <= 0.5 * l_;
}

double Cylinder::bounding_radius() const {
  return std::hypot(r_, 0.5 * l_);
}

Vec3 Cylinder::aabb_half_extent(const Mat3& R) const {
  // The axis a = R e_z; along world axis i the disk of radius r spans r sqrt(1 - a_i^2) and the
  // axis spans (l/2) |a_i|.
  const Vec3 a = R.col(2);
  Vec3 h;
  for (int i = 0; i < 3; ++i)
    h[i] = r_ * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i])) + 0.5 * l_ * std::abs(a[i]);
  return h;
}

double Cylinder::entry_fraction(const Vec3& p0, const Vec3& p1) const {
  // The cylinder is the convex set {x^2 + y^2 <= r^2} and {|z| <= l/2}: the segment is inside
  // both on an interval, and it enters at the later of the two entry times (slab method).
  const Vec3 d = p1 - p0;
  double t_in = 0.0;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = 2 * (p0.x() * d.x() + p0.y() * d.y());
  const double c = p0.x() * p0.x() + p0.y() * p0.y() - r_ * r_;
  if (c > 0) {  // radially outside at t = 0: enter at the first root
    const double disc = b * b - 4 * a * c;
    t_in = (a > 0 && disc >= 0) ? (-b - std::sqrt(disc)) / (2 * a) : kInf;
  }
  const double h = 0.5 * l_;
  if (std::abs(p0.z()) > h) {
    const double tz = d.z() != 0 ? ((p0.z() > 0 ? h : -h) - p0.z()) / d.z() : kInf;
    t_in = std::max(t_in, tz);
  }
  // p1 is inside, so t_in <= 1; round-off may push it a hair outside (0, 1].
  return std::clamp(t_in, std::numeric_limits<double>::min(), 1.0);
}

Vec3 Cylinder::closest_surface_point(const Vec3& p) const {
  const double rho = std::hypot(p.x(), p.y());
  const double h = 0.5 * l_;
  const Vec3 radial = rho > 0 ? Vec3(p.x() / rho, p.y() / rho, 0) : Vec3(1, 0, 0);
  if (!inside(p)) {  // clamp in the (rho, z) half plane
    const double rc = std::min(rho, r_), zc = std::clamp(p.z(), -h, h);
    return Vec3(radial.x() * rc, radial.y() * rc, zc);
  }
  if (r_ - rho < h - std::abs(p.z())) return Vec3(radial.x() * r_, radial.y() * r_, p.z());
  return Vec3(p.x(), p.y(), p.z() >= 0 ? h : -h);
}

Vec3 Cylinder::outward_normal(const Vec3& p) const {
  if (!inside(p)) {
    const Vec3 n = p - closest_surface_point(p);
    if (n.norm() > 0) return n.normalized();
  }
  const double rho = std::hypot(p.x(), p.y());
  const double h = 0.5 * l_;
  if (r_ - rho < h - std::abs(p.z()) && rho > 0) return Vec3(p.x() / rho, p.y() / rho, 0);
  return Vec3(0, 0, p.z() >= 0 ? 1 : -1);
}

Sphere::Sphere(double diameter) : r_(0.5 * diameter) {
  check_size("sphere.diameter", diameter);
}

double Sphere::volume() const {
  return 4.0 / 3.0 * std::numbers::pi * r_ * r_ * r_;
}

Mat3 Sphere::unit_inertia() const {
  return Mat3::Identity() * 0.4 * volume() * r_ * r_;
}

double Sphere::entry_fraction(const Vec3& p0, const Vec3& p1) const {
  const Vec3 d = p1 - p0;
  const double a = d.squaredNorm(), b = 2 * p0.dot(d), c = p0.squaredNorm() - r_ * r_;
  const double disc = std::max(0.0, b * b - 4 * a * c);
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  return std::clamp(t, std::numeric_limits<double>::min(), 1.0);
}

Vec3 Sphere::closest_surface_point(const Vec3& p) const {
  const double n = p.norm();
  return n > 0 ? Vec3(p * (r_ / n)) : Vec3(r_, 0, 0);
}

Vec3 Sphere::outward_normal(const Vec3& p) const {
  const double n = p.norm();
  return n > 0 ? Vec3(p / n) : Vec3(1, 0, 0);
}

double dimensionless_inertia(double ar, double rr) {
  return std::numbers::pi * rr * ar / 64.0 + std::numbers::pi * rr * ar * ar * ar / 48.0;
}

double aspect_ratio_from_inertia(double istar, double rr) {
  if (!std::isfinite(rr) || rr <= 0)
    throw std::invalid_argument(fmt::format("density ratio {} must be positive", rr));
  // AR from 1e-3 (a sheet) to 10 (a long rod) covers every disk the scenes describe.
  const double lo_i = dimensionless_inertia(1e-3, rr), hi_i = dimensionless_inertia(10.0, rr);
  if (!std::isfinite(istar) || istar < lo_i || istar > hi_i)
    throw std::invalid_argument(fmt::format(
        "istar: {} is outside [{:.3g}, {:.3g}], the range of aspect ratios 0.001..10 at "
        "rho_s/rho_f = {}",
        istar, lo_i, hi_i, rr));
  double lo = 1e-3, hi = 10.0;  // bisection: monotonic, and exact to round-off in 60 halvings
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (dimensionless_inertia(mid, rr) < istar ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Vec3 Cylinder::support(const Vec3& d) const {
  // Rim point in the direction of d's radial part; on a face (d along the axis) its centre.
  const double radial = std::hypot(d.x(), d.y());
  const double z = d.z() > 0 ? 0.5 * l_ : (d.z() < 0 ? -0.5 * l_ : 0.0);
  if (radial < 1e-14 * d.norm()) return Vec3(0, 0, z);
  return Vec3(r_ * d.x() / radial, r_ * d.y() / radial, z);
}

Vec3 Sphere::support(const Vec3& d) const {
  const double n = d.norm();
  return n > 0 ? Vec3(r_ / n * d) : Vec3::Zero();
}

}  // namespace settler::body
