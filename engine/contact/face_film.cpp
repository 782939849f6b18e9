// Squeeze film between two faces (see face_film.hpp).
#include "contact/face_film.hpp"

#include <cmath>
#include <numbers>

#include "body/shape.hpp"

namespace settler::contact {

namespace {

using body::Cylinder;

struct Face {
  Vec3 centre, normal;  // outward normal
  double radius;
};

// The face of a cylinder whose outward normal is within kFaceFilmMaxTilt of direction d.
std::optional<Face> facing(const body::Shape& s, const body::Pose& p, const Vec3& d) {
  const auto* cyl = dynamic_cast<const Cylinder*>(&s);
  if (!cyl) return std::nullopt;
  const Vec3 axis = p.orientation * Vec3::UnitZ();
  const Vec3 f = axis.dot(d) >= 0 ? axis : Vec3(-axis);
  if (f.dot(d) < std::cos(kFaceFilmMaxTilt)) return std::nullopt;
  return Face{p.position + 0.5 * cyl->length() * f, f, cyl->radius()};
}

// Samples `sampled` and measures along u (pointing from it to the other surface) to the plane
// of `other`; `other_radius` < 0: an unbounded plane (a wall).
std::optional<FaceFilm> sample_film(const Face& sampled, const Vec3& u, const Vec3& other_centre,
                                    const Vec3& other_normal, double other_radius) {
  constexpr int kRings = 12, kPointsFirstRing = 8;
  const double un = u.dot(other_normal);
  if (!(un < -1e-6)) return std::nullopt;  // the other face does not face this one
  const Vec3 e1 = sampled.normal.unitOrthogonal(), e2 = sampled.normal.cross(e1);
  const double r = sampled.radius, ring_area = std::numbers::pi * r * r / kRings;
  double area = 0, gap = 0;
  Vec3 centroid = Vec3::Zero();
  for (int k = 0; k < kRings; ++k) {
    const int points = kPointsFirstRing * (k + 1);
    const double rho = r * std::sqrt((k + 0.5) / kRings), w = ring_area / points;
    for (int j = 0; j < points; ++j) {
      const double phi = 2 * std::numbers::pi * (j + 0.5) / points;
      const Vec3 p = sampled.centre + rho * (std::cos(phi) * e1 + std::sin(phi) * e2);
      const double t = -(p - other_centre).dot(other_normal) / un;
      const Vec3 q = p + t * u;
      if (other_radius >= 0 && (q - other_centre).squaredNorm() > other_radius * other_radius)
        continue;
      area += w;
      gap += w * t;
      centroid += w * (p + 0.5 * t * u);
    }
  }
  if (area <= 0) return std::nullopt;
  return FaceFilm{area, gap / area, centroid / area};
}

}  // namespace

std::optional<FaceFilm> face_film(const body::Shape& a, const body::Pose& pa, const body::Shape& b,
                                  const body::Pose& pb, const Vec3& n) {
  const auto fa = facing(a, pa, n), fb = facing(b, pb, -n);
  if (!fa || !fb) return std::nullopt;
  // The smaller face is sampled, so that every sample can fall inside the other.
  if (fb->radius <= fa->radius) return sample_film(*fb, -n, fa->centre, fa->normal, fa->radius);
  return sample_film(*fa, n, fb->centre, fb->normal, fb->radius);
}

std::optional<FaceFilm> face_film(const Wall& wall, const body::Shape& b, const body::Pose& pb) {
  const auto fb = facing(b, pb, -wall.normal);
  if (!fb) return std::nullopt;
  return sample_film(*fb, -wall.normal, wall.point, wall.normal, -1);
}

double squeeze_film_damping(double viscosity, double area, double h, double h_c, double h_min) {
  if (!(h < h_c) || !(viscosity > 0) || !(area > 0)) return 0;
  const double g = std::max(h, h_min);
  return 3 * viscosity * area * area / (2 * std::numbers::pi) *
         (1 / (g * g * g) - 1 / (h_c * h_c * h_c));
}

}  // namespace settler::contact
