// A body's surface as a closed triangle mesh, for pictures (the bodies inside ParaView's fields).
//
// Cylinders: two caps (a fan around each face's centre) and the side as a band of quads, split in
// two triangles each; spheres: latitude-longitude rings with a vertex at each pole. Every mesh
// is closed (each edge shared by exactly two triangles) and its triangles wind outward.
#pragma once

#include <array>
#include <vector>

#include "body/rigid_body.hpp"

namespace settler::body {

struct SurfaceMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;  // indices into points, counter-clockwise outside
};

// In the body frame; `segments` around the axis (cylinders) or the equator (spheres), >= 8.
SurfaceMesh surface_mesh(const Shape& shape, int segments = 48);

// The same mesh placed at the body's pose (world frame).
SurfaceMesh surface_mesh(const RigidBody& body, int segments = 48);

}  // namespace settler::body
