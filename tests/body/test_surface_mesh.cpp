// Body surface meshes (pictures): closed, wound outward, on the shape's surface, placed at the
// pose.
#include <gtest/gtest.h>

#include <map>

#include "body/surface_mesh.hpp"

using namespace settler::body;

namespace {

// Each undirected edge used by exactly two triangles, once in each direction (consistent
// winding); the signed volume (divergence theorem) is positive and close to the shape's.
void expect_closed_and_outward(const SurfaceMesh& m, double volume, double tolerance) {
  std::map<std::pair<int, int>, int> directed;
  double signed_volume = 0;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) directed[{t[k], t[(k + 1) % 3]}]++;
    signed_volume += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << edge.first << "->" << edge.second;
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << edge.first << "-" << edge.second;
  }
  EXPECT_NEAR(signed_volume / volume, 1.0, tolerance);
}

}  // namespace

TEST(SurfaceMesh, CylinderAndSphereAreClosedAndWoundOutward) {
  const Cylinder disk(15.05, 1.505);
  const Sphere ball(12.0);
  // An inscribed polygon of 48 sides holds 1 - 2 pi^2 / (3 48^2) of the circle's area.
  expect_closed_and_outward(surface_mesh(disk), disk.volume(), 0.004);
  expect_closed_and_outward(surface_mesh(ball), ball.volume(), 0.01);
  for (const auto& p : surface_mesh(ball).points) EXPECT_NEAR(p.norm(), 6.0, 1e-12);
  for (const auto& p : surface_mesh(disk).points) {
    const bool on_face = std::abs(std::abs(p.z()) - 0.7525) < 1e-12;
    const bool on_rim = std::abs(std::hypot(p.x(), p.y()) - 7.525) < 1e-12;
    EXPECT_TRUE(on_face || on_rim) << p.transpose();
  }
  EXPECT_THROW(surface_mesh(disk, 4), std::invalid_argument);
}

TEST(SurfaceMesh, ABodysMeshSitsAtItsPose) {
  Pose p;
  p.position = Vec3(10.5, 20.25, 7.0);
  p.orientation = Quat(Eigen::AngleAxisd(0.8, Vec3(0.2, 1, 0.4).normalized()));
  const RigidBody b(std::make_shared<Cylinder>(12.0, 3.0), 1.1, p);
  const SurfaceMesh m = surface_mesh(b);
  Vec3 mean = Vec3::Zero();
  for (const auto& q : m.points) {
    mean += q;
    const Vec3 local = b.to_body(q);
    EXPECT_LE(std::hypot(local.x(), local.y()), 6.0 + 1e-9);
    EXPECT_LE(std::abs(local.z()), 1.5 + 1e-9);
  }
  EXPECT_LT((mean / double(m.points.size()) - p.position).norm(), 1e-9);
}
