// Thin disks and narrow gaps: every lattice link that passes from one face of a disk 1.5 cells
// thick to the other is a boundary link (no fluid leaks through the disk), and where the fluid
// between two bodies is one cell wide the bounce-back falls back to the linear and half-way
// rules and stays stable. Links that only clip the rim, both ends outside, cannot be bounced
// (no cell of the body lies on them); they are counted, and are a few per cent of the links.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "coupling/body_coupling.hpp"

using namespace settler;
using body::Vec3;

namespace {

lattice::FluidConfig box(int n) {
  lattice::FluidConfig c;
  c.shape = {n, n, n};
  c.collision.kind = lattice::CollisionKind::mrt;
  c.body_force = {1e-6, 2e-7, 0};
  return c;
}

}  // namespace

namespace {

struct Crossings {
  int through = 0;  // links from above the top face to below the bottom face, inside the rim
  int grazing = 0;  // links that clip the body with both ends outside
  std::size_t links = 0;
};

Crossings count_crossings(double d, double l) {
  lattice::FluidLattice<double> fluid(box(24));
  std::vector<body::RigidBody> bodies;
  body::Pose p;
  p.position = Vec3(12.2, 11.9, 12.4);
  p.orientation = body::Quat(Eigen::AngleAxisd(0.7, Vec3(1, 0.3, 0.2).normalized()));
  bodies.emplace_back(std::make_shared<body::Cylinder>(d, l), 1.2, p);
  coupling::BodyCoupler<double> coupler(fluid, coupling::Interpolation::quadratic);
  coupler.update_geometry(bodies);
  const auto& b = bodies[0];
  Crossings out;
  out.links = coupler.links(0).size();
  for (int z = 0; z < 24; ++z)
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        if (!fluid.is_fluid(x, y, z)) continue;
        const Vec3 c(x + 0.5, y + 0.5, z + 0.5);
        for (int q = 1; q < 19; ++q) {
          const auto& e = lattice::d3q19::kE[q];
          const Vec3 src = c - Vec3(e[0], e[1], e[2]);
          if (!fluid.is_fluid(int(std::floor(src.x())) % 24, int(std::floor(src.y())) % 24,
                              int(std::floor(src.z())) % 24))
            continue;  // a solid source: this is a boundary link
          const Vec3 p0 = b.to_body(c), p1 = b.to_body(src);
          const Vec3 m = p0 + (p1 - p0) * (p0.z() / (p0.z() - p1.z()));
          if (std::abs(p0.z()) > 0.5 * l && std::abs(p1.z()) > 0.5 * l && p0.z() * p1.z() < 0 &&
              std::hypot(m.x(), m.y()) < 0.5 * d) {
            ++out.through;
            continue;
          }
          bool meets = false;
          for (int k = 1; k < 200 && !meets; ++k)
            meets = b.shape().inside(p0 + (p1 - p0) * (k / 200.0));
          if (meets) ++out.grazing;
        }
      }
  return out;
}

}  // namespace

// AR = 0.1 at d_eq = 8 (paper I* = 5.97e-3 at the coarsest resolution): d = 15.05, l = 1.505.
// Thicker than the longest link (sqrt 2), so no fluid-to-fluid link can pass through the disk;
// at l = 1.2 some do, which is why scene validation must refuse disks thinner than sqrt 2 cells.
TEST(ThinDisk, NoLinkPassesThroughADiskThickerThanTheLongestLink) {
  const double deq = 8, ar = 0.1;
  const double d = deq * std::cbrt(2.0 / (3.0 * ar)), l = ar * d;
  ASSERT_GT(l, std::sqrt(2.0));
  const auto ok = count_crossings(d, l);
  EXPECT_EQ(ok.through, 0);
  // Measured: 158 of 2348 links (6.7 %) clip the rim of this tilted disk; they concentrate where
  // the body is thinnest, so a jump here means the geometry changed.
  EXPECT_LT(ok.grazing, 0.10 * ok.links) << ok.grazing << " rim-clipping links of " << ok.links;
  const auto thin = count_crossings(d, 1.2);
  EXPECT_GT(thin.through, 0);
}

TEST(NarrowGap, FallbackRulesAreUsedAndStayStable) {
  lattice::FluidLattice<double> fluid(box(20));
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0.01, 0, 0}; });
  std::vector<body::RigidBody> bodies;
  // Spheres of diameter 6, surfaces at x = 9.2 and 10.2: the one fluid cell of the gap (centre
  // 9.5) has q_w = 0.3 towards the left sphere and a solid x_ff: the half-way fallback.
  for (double x : {6.2, 13.2}) {
    body::Pose p;
    p.position = Vec3(x, 10.0, 10.0);
    bodies.emplace_back(std::make_shared<body::Sphere>(6.0), 1.2, p, body::Motion::fixed);
  }
  coupling::BodyCoupler<double> coupler(fluid, coupling::Interpolation::quadratic);
  coupler.update_geometry(bodies);
  const auto& st = coupler.stats();
  EXPECT_GT(st.links_by_order[0], 0u);  // only x_f fluid, q <= 1/2: half-way bounce-back
  EXPECT_GT(st.links_by_order[1], 0u);
  EXPECT_GT(st.links_by_order[2], st.links_by_order[0]);
  std::vector<coupling::Wrench> w;
  for (int s = 0; s < 2000; ++s) {
    coupler.apply(bodies, w);
    fluid.step();
  }
  const auto h = fluid.check_health();
  EXPECT_TRUE(h.ok) << h.message();
  EXPECT_LT(h.max_speed, 0.05);
  // The gap pushes the two spheres apart or together symmetrically: equal and opposite y-free.
  EXPECT_TRUE(w[0].force.allFinite() && w[1].force.allFinite());
}

TEST(BodyCoupler, BodyOutsideANonPeriodicFaceIsRefused) {
  auto c = box(12);
  c.boundaries.faces[lattice::x_lo].kind = c.boundaries.faces[lattice::x_hi].kind =
      lattice::FaceKind::wall;
  lattice::FluidLattice<double> fluid(c);
  std::vector<body::RigidBody> bodies;
  body::Pose p;
  p.position = Vec3(1.0, 6.0, 6.0);  // radius 3 pokes through x_lo
  bodies.emplace_back(std::make_shared<body::Sphere>(6.0), 1.2, p);
  coupling::BodyCoupler<double> coupler(fluid, coupling::Interpolation::quadratic);
  EXPECT_THROW(coupler.update_geometry(bodies), std::invalid_argument);
  // Through a periodic face the body wraps instead.
  p.position = Vec3(6.0, 0.5, 6.0);
  bodies[0].set_pose(p);
  EXPECT_NO_THROW(coupler.update_geometry(bodies));
  EXPECT_FALSE(fluid.is_fluid(6, 11, 6));  // the image across y
}

TEST(BodyCoupler, OverlappingBodiesShareNoSolidCell) {
  lattice::FluidLattice<double> fluid(box(20));
  std::vector<body::RigidBody> bodies;
  for (double x : {8.0, 11.0}) {  // spheres of diameter 6 overlapping by 3 cells
    body::Pose p;
    p.position = Vec3(x, 10.0, 10.0);
    bodies.emplace_back(std::make_shared<body::Sphere>(6.0), 1.2, p);
  }
  coupling::BodyCoupler<double> coupler(fluid, coupling::Interpolation::quadratic);
  coupler.update_geometry(bodies);
  std::set<std::pair<std::size_t, int>> slots;  // (solid cell, direction) written by links
  for (std::size_t b = 0; b < 2; ++b)
    for (const auto& l : coupler.links(b)) EXPECT_TRUE(slots.insert({l.solid, l.q}).second);
  std::vector<coupling::Wrench> w;
  coupler.apply(bodies, w);
  EXPECT_TRUE(w[0].force.allFinite() && w[1].force.allFinite());
}

// The link rebuild visits only the cells on a body's surface (cells_inside marks the cells whose
// 18 neighbours all lie inside as deep): every pair (fluid cell, direction) whose source is solid
// must still get its link, for a sphere, a thin tilted disk, a thick cylinder and a body that
// wraps across the periodic faces, and after the body has moved.
TEST(BodyCoupler, EveryLinkFromASolidCellIsBuiltWhereverTheBodyIs) {
  const int n = 24;
  struct Case {
    std::shared_ptr<body::Shape> shape;
    Vec3 position;
  };
  const std::vector<Case> cases = {
      {std::make_shared<body::Sphere>(11.3), Vec3(12.2, 11.9, 12.4)},
      {std::make_shared<body::Cylinder>(15.05, 1.505), Vec3(12.2, 11.9, 12.4)},
      {std::make_shared<body::Cylinder>(9.0, 9.0), Vec3(11.7, 12.3, 12.1)},
      {std::make_shared<body::Sphere>(10.0), Vec3(1.3, 23.1, 12.6)},  // across two faces
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    lattice::FluidLattice<double> fluid(box(n));
    coupling::BodyCoupler<double> coupler(fluid, coupling::Interpolation::quadratic);
    body::Pose p;
    p.position = cases[k].position;
    p.orientation = body::Quat(Eigen::AngleAxisd(0.7, Vec3(1, 0.3, 0.2).normalized()));
    std::vector<body::RigidBody> bodies;
    bodies.emplace_back(cases[k].shape, 1.2, p);
    for (int move = 0; move < 2; ++move) {
      coupler.update_geometry(bodies);
      std::set<std::pair<std::size_t, int>> expected, built;
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) {
            if (!fluid.is_fluid(x, y, z)) continue;
            for (int q = 1; q < 19; ++q) {
              const auto& e = lattice::d3q19::kE[q];
              if (!fluid.is_fluid((x - e[0] + n) % n, (y - e[1] + n) % n, (z - e[2] + n) % n))
                expected.insert({fluid.cell_index(x, y, z), q});
            }
          }
      for (const auto& l : coupler.links(0)) built.insert({l.cell, l.q});
      EXPECT_EQ(built, expected) << "case " << k << ", move " << move;
      EXPECT_EQ(coupler.links(0).size(), expected.size()) << "case " << k;
      body::Pose moved = bodies[0].pose();
      moved.position += Vec3(0.37, -0.61, 0.23);
      moved.orientation = body::Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ())) * moved.orientation;
      bodies[0].set_pose(moved);
    }
  }
}
