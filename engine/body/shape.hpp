// Rigid shapes in their body frame: cylinder (a disk of any aspect ratio) and sphere.
//
// The body frame has its origin at the centre of mass and, for the cylinder, its z axis along
// the axis of symmetry (the paper's "major axis": theta = 0 is broadside-on falling). Besides
// volume and inertia, a shape answers the questions the coupling asks of every lattice link:
// is a point inside, and where does the segment from an outside point to an inside point first
// meet the surface (the q of interpolated bounce-back, paper eqs 2.8-2.11).
#pragma once

#include <Eigen/Dense>

#include <memory>
#include <string>

namespace settler::body {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

class Shape {
 public:
  virtual ~Shape() = default;
  virtual std::string kind() const = 0;
  virtual double volume() const = 0;
  // Inertia tensor about the centre of mass, body frame, for unit density.
  virtual Mat3 unit_inertia() const = 0;
  virtual bool inside(const Vec3& p) const = 0;  // points on the surface count as inside
  virtual double bounding_radius() const = 0;
  // Half extents of the axis-aligned box around the shape rotated by R (body to world).
  virtual Vec3 aabb_half_extent(const Mat3& R) const = 0;
  // For p0 outside and p1 inside: the fraction t in (0, 1] of the way from p0 to p1 where the
  // segment enters the shape.
  virtual double entry_fraction(const Vec3& p0, const Vec3& p1) const = 0;
  // Closest point of the surface to p, and the outward unit normal there.
  virtual Vec3 closest_surface_point(const Vec3& p) const = 0;
  virtual Vec3 outward_normal(const Vec3& p) const = 0;
  // Characteristic size of the lubrication model, R_c = min(r, l/2) (paper section 2.1.2).
  virtual double characteristic_size() const = 0;
  // The diameter of the sphere of the same volume (the paper's d_eq).
  double equivalent_diameter() const;
  // Support function: a point of the shape farthest along direction d (body frame); the
  // contact geometry and its brute-force tests are built on it.
  virtual Vec3 support(const Vec3& d) const = 0;
};

class Cylinder final : public Shape {
 public:
  Cylinder(double diameter, double length);  // throws std::invalid_argument
  std::string kind() const override { return "cylinder"; }
  double volume() const override;
  Mat3 unit_inertia() const override;
  bool inside(const Vec3& p) const override;
  double bounding_radius() const override;
  Vec3 aabb_half_extent(const Mat3& R) const override;
  double entry_fraction(const Vec3& p0, const Vec3& p1) const override;
  Vec3 closest_surface_point(const Vec3& p) const override;
  Vec3 outward_normal(const Vec3& p) const override;
  double characteristic_size() const override { return std::min(r_, 0.5 * l_); }
  Vec3 support(const Vec3& d) const override;
  double diameter() const { return 2 * r_; }
  double radius() const { return r_; }
  double length() const { return l_; }

 private:
  double r_, l_;
};

class Sphere final : public Shape {
 public:
  explicit Sphere(double diameter);  // throws std::invalid_argument
  std::string kind() const override { return "sphere"; }
  double volume() const override;
  Mat3 unit_inertia() const override;
  bool inside(const Vec3& p) const override { return p.squaredNorm() <= r_ * r_; }
  double bounding_radius() const override { return r_; }
  Vec3 aabb_half_extent(const Mat3&) const override { return Vec3::Constant(r_); }
  double entry_fraction(const Vec3& p0, const Vec3& p1) const override;
  Vec3 closest_surface_point(const Vec3& p) const override;
  Vec3 outward_normal(const Vec3& p) const override;
  double characteristic_size() const override { return r_; }
  Vec3 support(const Vec3& d) const override;
  double diameter() const { return 2 * r_; }
  double radius() const { return r_; }

 private:
  double r_;
};

// Dimensionless moment of inertia of a disk about a diameter, paper eq 1.1:
// I* = I_d / (rho_f d^5) = pi rho_s l / (64 rho_f d) + pi rho_s l^3 / (48 rho_f d^3).
double dimensionless_inertia(double aspect_ratio, double density_ratio);
// The aspect ratio l/d whose disk has a given I* (eq 1.1 inverted; I* grows monotonically with
// l/d). Throws std::invalid_argument for I* or the density ratio outside their ranges.
double aspect_ratio_from_inertia(double istar, double density_ratio);

}  // namespace settler::body
