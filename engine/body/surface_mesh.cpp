// Triangulated body surfaces (see surface_mesh.hpp).
#include "body/surface_mesh.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::body {

namespace {

SurfaceMesh cylinder_mesh(const Cylinder& c, int n) {
  SurfaceMesh m;
  const double r = c.radius(), h = 0.5 * c.length();
  // Rim points: bottom ring 0..n-1, top ring n..2n-1, then the two face centres.
  for (double z : {-h, h})
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      m.points.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  const int bottom = 2 * n, top = 2 * n + 1;
  m.points.emplace_back(0, 0, -h);
  m.points.emplace_back(0, 0, h);
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    m.triangles.push_back({bottom, k1, k});       // bottom face, normal -z
    m.triangles.push_back({top, n + k, n + k1});  // top face, normal +z
    m.triangles.push_back({k, k1, n + k1});       // side
    m.triangles.push_back({k, n + k1, n + k});
  }
  return m;
}

SurfaceMesh sphere_mesh(const Sphere& s, int n) {
  SurfaceMesh m;
  const double r = s.bounding_radius();
  const int rings = n / 2;  // latitude bands; rings - 1 rings of n points between the poles
  m.points.emplace_back(0, 0, -r);
  for (int i = 1; i < rings; ++i) {
    const double t = M_PI * i / rings - M_PI / 2;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      m.points.emplace_back(r * std::cos(t) * std::cos(a), r * std::cos(t) * std::sin(a),
                            r * std::sin(t));
    }
  }
  m.points.emplace_back(0, 0, r);
  const int south = 0, north = int(m.points.size()) - 1;
  const auto at = [&](int ring, int k) { return 1 + (ring - 1) * n + (k % n); };
  for (int k = 0; k < n; ++k) m.triangles.push_back({south, at(1, k + 1), at(1, k)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int k = 0; k < n; ++k) {
      m.triangles.push_back({at(i, k), at(i, k + 1), at(i + 1, k + 1)});
      m.triangles.push_back({at(i, k), at(i + 1, k + 1), at(i + 1, k)});
    }
  for (int k = 0; k < n; ++k)
    m.triangles.push_back({north, at(rings - 1, k), at(rings - 1, k + 1)});
  return m;
}

}  // namespace

SurfaceMesh surface_mesh(const Shape& shape, int segments) {
  if (segments < 8)
    throw std::invalid_argument(fmt::format("surface_mesh: {} segments (at least 8)", segments));
  if (const auto* c = dynamic_cast<const Cylinder*>(&shape)) return cylinder_mesh(*c, segments);
  if (const auto* s = dynamic_cast<const Sphere*>(&shape)) return sphere_mesh(*s, segments);
  throw std::invalid_argument(fmt::format("surface_mesh: no mesh for shape '{}'", shape.kind()));
}

SurfaceMesh surface_mesh(const RigidBody& body, int segments) {
  SurfaceMesh m = surface_mesh(body.shape(), segments);
  const Mat3 R = body.rotation();
  for (auto& p : m.points) p = body.pose().position + R * p;
  return m;
}

}  // namespace settler::body
