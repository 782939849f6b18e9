// Pictures of the motion: outlines traced by the support function match the shape's own
// bounding box and its analytic silhouettes, frames sit at equal intervals of fall, and frames
// inside a contact episode are marked.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/motion.hpp"
#include "contact/contact_model.hpp"

using namespace settler;
using body::Vec3;

namespace {

std::array<double, 4> bounds(const analysis::Outline& o) {
  std::array<double, 4> b{1e300, -1e300, 1e300, -1e300};
  for (const auto& p : o) {
    b[0] = std::min(b[0], p[0]), b[1] = std::max(b[1], p[0]);
    b[2] = std::min(b[2], p[1]), b[3] = std::max(b[3], p[1]);
  }
  return b;
}

}  // namespace

TEST(Motion, AnOutlineSpansTheShapesBoundingBoxInItsPlane) {
  const body::Cylinder disk(10.0, 1.0);
  const body::Sphere sphere(6.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  for (int k = 0; k < 20; ++k) {
    body::Pose pose;
    pose.position = Vec3(n(rng), n(rng), n(rng));
    pose.orientation = body::Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    const body::Mat3 R = pose.orientation.toRotationMatrix();
    for (const body::Shape* s :
         {static_cast<const body::Shape*>(&disk), static_cast<const body::Shape*>(&sphere)}) {
      const Vec3 half = s->aabb_half_extent(R);
      for (const auto plane : {analysis::kPlaneYZ, analysis::kPlaneXY}) {
        const auto b = bounds(analysis::outline(*s, pose, plane));
        const int h = plane.horizontal, v = plane.vertical;
        EXPECT_NEAR(b[0], pose.position[h] - half[h], 1e-9) << s->kind() << " " << k;
        EXPECT_NEAR(b[1], pose.position[h] + half[h], 1e-9) << s->kind() << " " << k;
        EXPECT_NEAR(b[2], pose.position[v] - half[v], 1e-9) << s->kind() << " " << k;
        EXPECT_NEAR(b[3], pose.position[v] + half[v], 1e-9) << s->kind() << " " << k;
      }
    }
  }
}

TEST(Motion, ADiskWithItsAxisAlongZIsARectangleInYZAndACircleInXY) {
  const body::Cylinder disk(10.0, 1.0);
  const body::Pose pose;  // axis along z
  const auto yz = analysis::outline(disk, pose, analysis::kPlaneYZ);
  // Edge-on: the rectangle 1 x 10 (z across, y up): every point on its boundary, each corner
  // present, no point twice.
  int corners = 0;
  for (const auto& p : yz) {
    const bool on_side = std::abs(std::abs(p[0]) - 0.5) < 1e-12 && std::abs(p[1]) <= 5 + 1e-12;
    const bool on_face = std::abs(std::abs(p[1]) - 5.0) < 1e-12 && std::abs(p[0]) <= 0.5 + 1e-12;
    EXPECT_TRUE(on_side || on_face) << p[0] << ", " << p[1];
    corners += on_side && on_face;
  }
  EXPECT_EQ(corners, 4);
  EXPECT_LE(yz.size(), 8u);
  const auto xy = analysis::outline(disk, pose, analysis::kPlaneXY, 64);
  ASSERT_EQ(xy.size(), 64u);
  for (const auto& p : xy) EXPECT_NEAR(std::hypot(p[0], p[1]), 5.0, 1e-9);
}

TEST(Motion, FramesSitAtEqualIntervalsOfFall) {
  auto shape = std::make_shared<body::Sphere>(4.0);
  body::Pose a, b;
  b.position = Vec3(0, -6, 1);
  std::vector<body::RigidBody> bodies{body::RigidBody(shape, 1.2, a),
                                      body::RigidBody(shape, 1.2, b)};
  io::Trajectory t({"trailing", "leading"});
  const std::vector<body::Wrench> hydro(2);
  for (int k = 0; k <= 400; ++k) {
    // Accelerating: equal steps are not equal falls.
    for (int i = 0; i < 2; ++i) {
      body::Pose p = bodies[std::size_t(i)].pose();
      p.position.y() = (i == 0 ? 0.0 : -6.0) - 1e-4 * k * k;
      bodies[std::size_t(i)].set_pose(p);
    }
    t.record(10 * k, k, bodies, hydro, nullptr);
  }
  const double deq = 4;
  const auto m = analysis::motion({shape.get(), shape.get()}, t, deq, Vec3(0, -1e-5, 0), 9);
  ASSERT_EQ(m.frames.size(), 9u);
  EXPECT_NEAR(m.total_fall, 1e-4 * 400 * 400 / deq, 1e-12);
  for (std::size_t i = 0; i < 9; ++i) {
    const double mark = m.total_fall * double(i) / 8;
    // The first row at or past the mark: within one row's fall (at most 0.2 d_eq here).
    EXPECT_GE(m.frames[i].fall, mark - 1e-12) << i;
    EXPECT_LT(m.frames[i].fall - mark, 2e-4 * 400 / deq) << i;
    // Centres in d_eq from the mean starting centre (0, -3, 0.5).
    EXPECT_NEAR(m.frames[i].centre[1][1], (-6 + 3) / deq - m.frames[i].fall, 1e-12);
    EXPECT_NEAR(m.frames[i].centre[1][2], 0.5 / deq, 1e-12);
    ASSERT_EQ(m.frames[i].yz.size(), 2u);
    const auto box = bounds(m.frames[i].yz[0]);  // the trailing sphere: 0.5 d_eq across
    EXPECT_NEAR(box[3] - box[2], 1.0, 1e-9);
    EXPECT_FALSE(m.frames[i].touching);
  }
  EXPECT_TRUE(m.contacts.empty());
}

TEST(Motion, FramesInsideAContactEpisodeAreMarked) {
  // Two disks driven into each other without gravity: frames at equal steps, the collision's
  // episode spans some of them.
  auto shape = std::make_shared<body::Cylinder>(10.0, 1.0);
  body::Pose a, b;
  a.velocity = Vec3(0, 0, 0.01);
  b.position = Vec3(0.3, 0.1, 1.3);
  b.velocity = Vec3(0, 0, -0.01);
  std::vector<body::RigidBody> bodies{body::RigidBody(shape, 1.2, a),
                                      body::RigidBody(shape, 1.2, b)};
  contact::ContactSettings s;
  s.pair.lubrication = false;
  contact::ContactModel model(s);
  io::Trajectory t({"a", "b"});
  const std::vector<body::Wrench> hydro(2);
  for (int k = 0; k < 60; ++k) {
    model.advance(bodies, hydro, k, 1.0);
    t.log_contacts(k + 1, &model);
    t.record(k + 1, k + 1.0, bodies, hydro, &model);
  }
  ASSERT_FALSE(t.episodes().empty());
  const auto m = analysis::motion({shape.get(), shape.get()}, t, 10, Vec3::Zero(), 60);
  ASSERT_EQ(m.frames.size(), 60u);
  ASSERT_EQ(m.contacts.size(), t.episodes().size());
  std::size_t marked = 0;
  for (const auto& f : m.frames) {
    bool inside = false;
    for (const auto& e : t.episodes()) inside = inside || (f.step >= e.first && f.step <= e.last);
    EXPECT_EQ(f.touching, inside) << f.step;
    marked += f.touching;
  }
  EXPECT_GT(marked, 0u);
  EXPECT_LT(marked, 60u);
}
