// Narrow phase: the signed gap between two bodies, or a body and a flat domain wall, with the
// contact normal and the point where lubrication and contact forces act (paper section 2.2,
// Figure 4: face-face, face-edge, edge-edge, edge-side, side-side parallel and crossed).
//
// The signed gap is the largest separation of the two support functions over all directions,
//   gap = max over unit n of [ n . s_B(-n) - n . s_A(n) ],
// which is the distance when the bodies are apart and minus the penetration depth (the
// shortest translation that parts them) when they overlap; the maximising n is the contact
// normal. It needs only each shape's closed-form support point, is exact to round-off for every
// configuration of Figure 4, and is searched on the sphere from a few seeds (see the .cpp).
// FCL (Debian libfcl-dev 0.7) was tried first: its cylinder distances were off by up to 2e-3
// cells for a tilted disk above a face (the lubrication acts below 5e-4 cells) and its EPA
// aborted the process on an assertion for deep overlaps.
//
// The support points are some point of the closest features: for the flat contacts of disks
// (face on face, side on side, face on a wall) any point of a whole patch, and a force applied
// there would twist the pair at random. So the point where the force acts is the centre of the
// patch where the two closest features meet: each cylinder offers a face (a disk), a side (a
// segment) or a rim point along the normal, within an angle `flat_tolerance`; the point is the
// centroid of their overlap in the contact plane.
#pragma once

#include "body/rigid_body.hpp"

namespace settler::contact {

using body::Vec3;

// A flat domain wall: a point on it and its unit normal pointing into the fluid.
struct Wall {
  Vec3 point;
  Vec3 normal;
};

enum class Feature { face, side, rim, sphere, wall };
inline const EnumNames<Feature>& enum_names(Feature) {
  static const EnumNames<Feature> t{{Feature::face, "face"},
                                    {Feature::side, "side"},
                                    {Feature::rim, "rim"},
                                    {Feature::sphere, "sphere"},
                                    {Feature::wall, "wall"}};
  return t;
}

struct ContactGeometry {
  double gap = 0;        // signed: > 0 apart, < 0 overlapping by that depth
  Vec3 normal{0, 0, 1};  // unit, from the first body (or the wall) towards the second
  Vec3 point{0, 0, 0};   // where the interaction acts, midway between the two surfaces
  Feature first = Feature::rim, second = Feature::rim;
};

// Angle within which a face or a side counts as parallel to the contact plane (radians).
inline constexpr double kFlatTolerance = 1e-3;

// `hint`: last step's normal of this pair, a seed that keeps the search on the same maximum.
ContactGeometry between(const body::Shape& a, const body::Pose& pa, const body::Shape& b,
                        const body::Pose& pb, double flat_tolerance = kFlatTolerance,
                        const Vec3* hint = nullptr);

// The wall is the first partner: the normal is the wall's.
ContactGeometry against_wall(const Wall& wall, const body::Shape& s, const body::Pose& p,
                             double flat_tolerance = kFlatTolerance);

// Support point of a placed shape along a world direction (farthest point of the body).
Vec3 support_point(const body::Shape& s, const body::Pose& p, const Vec3& direction);

}  // namespace settler::contact
