// The squeeze film between two flat faces that close on each other nearly parallel: a disk's
// face on another disk's face, or on a domain wall.
//
// The paper's law (interaction_law.hpp) is a sphere's, on R_c = l/2: between two disks face on
// face it is three orders of magnitude below the film it stands for, and the lattice's own
// force, of the film's order while a layer of fluid nodes is left in the gap, drops by two
// orders when the face covers the last layer (docs/CONTACTS.md, "Disks face-on"). The film is
// Reynolds' squeeze film on the faces' overlap,
//   F = -(3 mu A^2 / 2 pi) v_n [1/h^3 - 1/h_c^3]          for h < h_c,
// exact for a circular plate of area A at a uniform gap h (3 pi mu R^4 v / 2 h^3), with h the
// mean gap over the overlap (a tilt raises it, so the film fades smoothly into the rim's sphere
// law) and h_c the hand-off in cells, as for the sphere law: the lattice carries the film above
// h_c and the model adds only the increment below. The overlap, its mean gap and its centroid
// are found by sampling the smaller face on equal-area rings (624 points).
#pragma once

#include <optional>

#include "body/rigid_body.hpp"
#include "contact/contact_geometry.hpp"

namespace settler::contact {

struct FaceFilm {
  double area = 0;         // the faces' overlap, projected on the sampled face
  double gap = 0;          // mean gap over the overlap, along the contact normal
  Vec3 centroid{0, 0, 0};  // of the overlap, midway between the faces: where the film acts
};

// Faces tilted more than this from the contact normal form no film (radians).
inline constexpr double kFaceFilmMaxTilt = 0.25;

// A film between the faces of a and b that face each other across the normal n (from a
// towards b), or none (a shape is not a cylinder, the faces are tilted past kFaceFilmMaxTilt,
// or they do not overlap).
std::optional<FaceFilm> face_film(const body::Shape& a, const body::Pose& pa, const body::Shape& b,
                                  const body::Pose& pb, const Vec3& n);
// The same against a wall (the first partner; n is the wall's normal).
std::optional<FaceFilm> face_film(const Wall& wall, const body::Shape& b, const body::Pose& pb);

// The film's damping c (F = -c v_n) at mean gap h: (3 mu A^2 / 2 pi)(1/h^3 - 1/h_c^3) for
// h < h_c, 0 above; h is floored at h_min (the film saturates, as the sphere law does at eps1).
double squeeze_film_damping(double viscosity, double area, double h, double h_c, double h_min);

// The damping that a linearly implicit step of length dt applies for a damping c on a contact
// point of effective mass m: c / (1 + c dt / m), to be multiplied by the approach speed the
// step would end with under the other forces (v + dt a). It equals c while c dt << m, never
// removes more than that speed in one step however thin the film (c grows as 1/h^3), and under
// a steady force F leaves the faces closing at F / c.
inline double implicit_damping(double c, double dt, double m) {
  return c / (1 + c * dt / m);
}

}  // namespace settler::contact
