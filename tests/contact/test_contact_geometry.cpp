// Contact geometry against closed forms and brute force, for every contact type of the paper's
// Figure 4, walls, spheres, nearly parallel faces, touching edges and deep overlaps.
//
// Two independent references: (1) the signed gap as the largest separation over all directions
// of the two support functions, max_n [n.s_B(-n) - n.s_A(n)], searched over 40 000 directions
// and refined (valid apart and overlapping); (2) for bodies apart, a dense sampling of A's
// surface (faces, side and rims) against the exact distance to B.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/contact_geometry.hpp"

using namespace settler;
using namespace settler::contact;
using body::Pose;
using body::Quat;

namespace {

constexpr double pi = std::numbers::pi;

Pose at(Vec3 x, Quat q = Quat::Identity()) {
  Pose p;
  p.position = x;
  p.orientation = q;
  return p;
}

Quat rot(double deg, Vec3 axis) {
  return Quat(Eigen::AngleAxisd(deg * pi / 180, axis.normalized()));
}

double separation(const body::Shape& a, const Pose& pa, const body::Shape& b, const Pose& pb,
                  const Vec3& n) {
  return n.dot(support_point(b, pb, -n)) - n.dot(support_point(a, pa, n));
}

// Reference (1): brute-force search over directions, then a shrinking random refinement.
double gap_by_directions(const body::Shape& a, const Pose& pa, const body::Shape& b, const Pose& pb,
                         Vec3* best_n = nullptr) {
  const int n = 40000;
  std::vector<std::pair<double, Vec3>> best;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
    const double phi = i * pi * (3 - std::sqrt(5.0));
    const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
    best.push_back({separation(a, pa, b, pb, d), d});
  }
  std::partial_sort(best.begin(), best.begin() + 8, best.end(),
                    [](auto& x, auto& y) { return x.first > y.first; });
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  double top = -1e300;
  Vec3 top_n;
  for (int k = 0; k < 8; ++k) {
    auto [val, d] = best[k];
    for (double step = 0.03; step > 1e-9; step *= 0.7)
      for (int t = 0; t < 30; ++t) {
        const Vec3 trial = (d + step * Vec3(g(rng), g(rng), g(rng))).normalized();
        const double v = separation(a, pa, b, pb, trial);
        if (v > val) val = v, d = trial;
      }
    if (val > top) top = val, top_n = d;
  }
  // The separation has ridges on each cylinder's great circle normal to its axis (there the
  // support point jumps from one face to the other): sample those circles densely too.
  for (const auto* sp : {&pa, &pb}) {
    const Vec3 axis = sp->orientation * Vec3::UnitZ(), u = axis.unitOrthogonal(), w = axis.cross(u);
    for (int i = 0; i < 200000; ++i) {
      const double phi = 2 * pi * i / 200000;
      const Vec3 d = std::cos(phi) * u + std::sin(phi) * w;
      const double v = separation(a, pa, b, pb, d);
      if (v > top) top = v, top_n = d;
    }
    for (const Vec3& d : {axis, Vec3(-axis)}) {
      const double v = separation(a, pa, b, pb, d);
      if (v > top) top = v, top_n = d;
    }
  }
  if (best_n) *best_n = top_n;
  return top;
}

// Reference (2): A's surface sampled densely, each point's exact distance to B.
double gap_by_surface_sampling(const body::Cylinder& a, const Pose& pa, const body::Shape& b,
                               const Pose& pb, int n = 400) {
  const double r = a.radius(), l = a.length();
  double best = 1e300;
  auto visit = [&](const Vec3& local) {
    const Vec3 x = pa.position + pa.orientation * local;
    const Vec3 in_b = pb.orientation.conjugate() * (x - pb.position);
    EXPECT_FALSE(b.inside(in_b)) << "the surface-sampling reference needs bodies apart";
    best = std::min(best, (b.closest_surface_point(in_b) - in_b).norm());
  };
  for (int i = 0; i < 4 * n; ++i) {  // rims and side
    const double phi = 2 * pi * i / (4 * n);
    const Vec3 rad(r * std::cos(phi), r * std::sin(phi), 0);
    for (int k = 0; k <= n / 8; ++k) visit(rad + Vec3(0, 0, l * (double(k) / (n / 8) - 0.5)));
  }
  for (int i = 0; i <= n; ++i)  // faces
    for (int j = 0; j <= n; ++j) {
      const Vec3 q(r * (2.0 * i / n - 1), r * (2.0 * j / n - 1), 0);
      if (q.squaredNorm() > r * r) continue;
      visit(q + Vec3(0, 0, 0.5 * l));
      visit(q - Vec3(0, 0, 0.5 * l));
    }
  return best;
}

const body::Cylinder disk(10.0, 1.0);  // AR 0.1
const body::Cylinder rod(2.0, 8.0);    // AR 4

}  // namespace

TEST(ContactGeometry, FaceFaceCoaxialAndOffset) {
  for (double dz : {3.0, 1.2, 1.0 + 1e-6, 0.97, 0.6}) {
    const auto g = between(disk, at({0, 0, 0}), disk, at({3, 0, dz}));
    EXPECT_NEAR(g.gap, dz - 1.0, 1e-8) << dz;
    EXPECT_NEAR((g.normal - Vec3::UnitZ()).norm(), 0, 1e-8);
    EXPECT_EQ(g.first, Feature::face);
    EXPECT_EQ(g.second, Feature::face);
    // Two equal faces offset by 3: the lens is symmetric about x = 1.5, halfway in z.
    EXPECT_NEAR((g.point - Vec3(1.5, 0, 0.5 * dz)).norm(), 0, 1e-7) << dz;
  }
  // Unequal faces: the small one lies wholly inside, its centre is the patch centre.
  const body::Cylinder small(2.0, 1.0);
  const auto g = between(disk, at({0, 0, 0}), small, at({2, 1, 1.5}));
  EXPECT_NEAR(g.gap, 0.5, 1e-8);
  EXPECT_NEAR((g.point - Vec3(2, 1, 0.75)).norm(), 0, 1e-7);
}

TEST(ContactGeometry, FaceEdgeMatchesClosedForm) {
  for (double tilt : {10.0, 30.0, 60.0, 89.0})
    for (double h : {8.0, 6.0, 4.0}) {
      const Pose pb = at({0.3, 0, h}, rot(tilt, Vec3::UnitX()));  // lowest rim point over A
      const double b = tilt * pi / 180;
      const double expected = h - 0.5 - (5 * std::sin(b) + 0.5 * std::cos(b));
      const auto g = between(disk, at({0, 0, 0}), disk, pb);
      EXPECT_NEAR(g.gap, expected, 1e-7) << tilt << " " << h;
      EXPECT_EQ(g.second, Feature::rim);
      EXPECT_NEAR(g.point.z(), 0.5 + 0.5 * expected, 1e-6);
    }
}

TEST(ContactGeometry, SideSideParallelAndCrossed) {
  // Two rods lying along x, one above the other, offset along x by 3: parallel sides.
  const Quat along_x = rot(90, Vec3::UnitY()), along_y = rot(90, Vec3::UnitX());
  for (double dz : {2.5, 2.0 + 1e-7, 1.9}) {
    auto g = between(rod, at({0, 0, 0}, along_x), rod, at({3, 0, dz}, along_x));
    EXPECT_NEAR(g.gap, dz - 2, 1e-7) << dz;
    EXPECT_EQ(g.first, Feature::side);
    EXPECT_EQ(g.second, Feature::side);
    // The sides share x in [-1, 4]: the force acts in the middle of that stretch.
    EXPECT_NEAR((g.point - Vec3(1.5, 0, 0.5 * dz)).norm(), 0, 1e-6) << dz;
    g = between(rod, at({0, 0, 0}, along_x), rod, at({1, 2, dz}, along_y));
    EXPECT_NEAR(g.gap, dz - 2, 1e-7) << dz;
    EXPECT_NEAR((g.point - Vec3(1, 0, 0.5 * dz)).norm(), 0, 1e-6) << dz;  // the crossing
  }
}

TEST(ContactGeometry, EveryContactTypeAgreesWithBothReferences) {
  struct Case {
    const char* name;
    const body::Cylinder* a;
    Pose pa;
    const body::Cylinder* b;
    Pose pb;
  };
  const Case cases[] = {
      {"face-edge", &disk, at({0, 0, 0}), &disk, at({1, 0, 5.5}, rot(40, {1, 0, 0}))},
      {"edge-edge", &disk, at({0, 0, 0}, rot(35, {1, 0, 0})), &disk,
       at({0.4, 9.5, 0.3}, rot(-50, {1, 0.2, 0}))},
      {"edge-side", &rod, at({0, 0, 0}, rot(90, {0, 1, 0})), &disk,
       at({1.0, 0.5, 6.3}, rot(30, {1, 1, 0}))},
      {"side-rim", &rod, at({0, 0, 0}), &disk, at({6.2, 0, 1.5}, rot(75, {0, 1, 0}))},
      {"rod-rod skew", &rod, at({0, 0, 0}, rot(70, {1, 0, 0})), &rod,
       at({0.5, 0.2, 6.0}, rot(20, {0, 1, 1}))},
  };
  for (const auto& c : cases) {
    const auto g = between(*c.a, c.pa, *c.b, c.pb);
    ASSERT_GT(g.gap, 0) << c.name;
    EXPECT_NEAR(g.gap, gap_by_directions(*c.a, c.pa, *c.b, c.pb), 1e-6) << c.name;
    const double sampled = gap_by_surface_sampling(*c.a, c.pa, *c.b, c.pb);
    EXPECT_GE(sampled, g.gap - 1e-9) << c.name;  // a sample can never be closer than the gap
    EXPECT_NEAR(sampled, g.gap, 2e-3) << c.name;
    // The normal separates the bodies by exactly the gap.
    EXPECT_NEAR(separation(*c.a, c.pa, *c.b, c.pb, g.normal), g.gap, 1e-6) << c.name;
  }
}

TEST(ContactGeometry, RandomPosesApartTouchingAndDeepOverlap) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int overlapping = 0, deep = 0;
  for (int k = 0; k < 60; ++k) {
    const Quat qa = Quat(Eigen::AngleAxisd(pi * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    const Quat qb = Quat(Eigen::AngleAxisd(pi * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    const Vec3 d = Vec3(u(rng), u(rng), u(rng)).normalized() * (4 + 6 * (u(rng) + 1) / 2);
    const auto& b = (k % 2) ? disk : rod;
    const auto g = between(disk, at({0, 0, 0}, qa), b, at(d, qb));
    const double ref = gap_by_directions(disk, at({0, 0, 0}, qa), b, at(d, qb));
    // Any direction's separation is a lower bound of the gap, so the search must reach at least
    // the brute-force best; and the brute force comes within its sampling error of it.
    EXPECT_GE(g.gap, ref - 1e-10) << k;
    EXPECT_NEAR(g.gap, ref, 2e-4) << k;
    if (g.gap > 0) {
      const double sampled = gap_by_surface_sampling(disk, at({0, 0, 0}, qa), b, at(d, qb), 200);
      EXPECT_LE(g.gap, sampled + 1e-12) << k;  // never beyond an actual pair of points
      EXPECT_NEAR(g.gap, sampled, 1e-2) << k;
    } else {
      // Moving B out along the normal by the depth (and a hair) parts the bodies exactly.
      Pose moved = at(d + (-g.gap + 1e-7) * g.normal, qb);
      EXPECT_NEAR(between(disk, at({0, 0, 0}, qa), b, moved).gap, 1e-7, 1e-9) << k;
    }
    overlapping += g.gap < 0;
    deep += g.gap < -1.0;
  }
  EXPECT_GT(overlapping, 10);  // the sample covers overlaps, deep ones included
  EXPECT_GT(deep, 3);
}

TEST(ContactGeometry, NearlyParallelFacesTouchAtTheRimAndStayContinuous) {
  double last_gap = 0;
  for (double tilt : {0.0, 1e-5, 1e-4, 5e-4, 2e-3, 1e-2}) {
    const Pose pb = at({0, 0, 1.05}, Quat(Eigen::AngleAxisd(tilt, Vec3::UnitX())));
    const auto g = between(disk, at({0, 0, 0}), disk, pb);
    const double expected = 1.05 - 0.5 - (5 * std::sin(tilt) + 0.5 * std::cos(tilt));
    EXPECT_NEAR(g.gap, expected, 1e-8) << tilt;
    if (tilt > 0) {
      EXPECT_LE(g.gap, last_gap);
    }
    last_gap = g.gap;
    // Below the flat tolerance the faces count as parallel: the force acts at the middle.
    // (The tilted face's centre sits l/2 sin(tilt) off the axis of the lower disk.)
    if (tilt < kFlatTolerance) {
      EXPECT_LE(std::hypot(g.point.x(), g.point.y()), 0.5 * tilt + 1e-9) << tilt;
    } else {
      EXPECT_NEAR(std::abs(g.point.y()), 5, 3 * tilt) << "the rim point";
    }
  }
}

TEST(ContactGeometry, CylinderAgainstWall) {
  const Wall floor{{0, 0, -2}, {0, 0, 1}};
  for (double tilt : {0.0, 20.0, 90.0}) {
    for (double h : {7.0, 3.0, 2.4, 1.0}) {
      const Pose p = at({1, 2, h}, rot(tilt, {1, 0, 0}));
      const auto g = against_wall(floor, disk, p);
      const double b = tilt * pi / 180;
      EXPECT_NEAR(g.gap, h + 2 - (5 * std::sin(b) + 0.5 * std::cos(b)), 1e-12);
      EXPECT_EQ(g.first, Feature::wall);
      EXPECT_NEAR(g.point.z(), -2 + 0.5 * g.gap, 1e-12);
      if (tilt == 0.0) {  // flat on the floor: the middle of the face
        EXPECT_EQ(g.second, Feature::face);
        EXPECT_NEAR((g.point.head<2>() - Vec3(1, 2, 0).head<2>()).norm(), 0, 1e-12);
      }
      if (tilt == 90.0) {  // on its side: the middle of the side line
        EXPECT_EQ(g.second, Feature::side);
        EXPECT_NEAR(g.point.x(), 1, 1e-12);
        EXPECT_NEAR(g.point.y(), 2, 1e-9);
      }
    }
  }
  // A tilted wall against brute force over the support function.
  const Wall slanted{{0, 0, 0}, Vec3(0.3, -0.2, 1).normalized()};
  const Pose p = at({0.4, 0.1, 6}, rot(33, {1, 2, 0}));
  const Vec3 low = support_point(disk, p, -slanted.normal);
  EXPECT_NEAR(against_wall(slanted, disk, p).gap, slanted.normal.dot(low), 1e-12);
}

TEST(ContactGeometry, Spheres) {
  const body::Sphere ball(4.0), pebble(2.0);
  auto g = between(ball, at({0, 0, 0}), pebble, at({1, 2, 2}));
  EXPECT_NEAR(g.gap, 3 - 3, 1e-12);
  g = between(ball, at({0, 0, 0}), pebble, at({0, 0, 3.5}));
  EXPECT_NEAR(g.gap, 0.5, 1e-12);
  EXPECT_NEAR((g.point - Vec3(0, 0, 2.25)).norm(), 0, 1e-12);
  g = between(ball, at({0, 0, 0}), pebble, at({0, 0, 2}));
  EXPECT_NEAR(g.gap, -1, 1e-12);
  const Wall floor{{0, 0, 0}, {0, 0, 1}};
  EXPECT_NEAR(against_wall(floor, ball, at({5, 5, 2.5})).gap, 0.5, 1e-12);
  // Sphere against a disk: above the face, beside the rim, and against brute force.
  EXPECT_NEAR(between(disk, at({0, 0, 0}), ball, at({1, 1, 3})).gap, 3 - 0.5 - 2, 1e-8);
  EXPECT_NEAR(between(disk, at({0, 0, 0}), ball, at({7.5, 0, 0.2})).gap, 0.5, 1e-8);
  const Pose tilted = at({3, 4, 3}, rot(25, {1, 1, 0}));
  EXPECT_NEAR(between(disk, tilted, ball, at({0, 0, 0})).gap,
              gap_by_directions(disk, tilted, ball, at({0, 0, 0})), 1e-6);
}

TEST(ContactGeometry, TrackingFromLastNormalAgreesWithTheFullSearch) {
  // A disk rolls and slides over another through face-edge, edge-edge and side contacts, in
  // small steps as a simulation would move it; seeded by the last normal the search must find
  // what the full search finds.
  Vec3 last(0, 0, 1);
  for (int k = 0; k <= 200; ++k) {
    const double t = k / 200.0;
    const Pose pb = at({8 * t - 2, 0.5, 1.2 + 4 * t}, rot(120 * t, Vec3(1, 0.3, 0)));
    const auto full = between(disk, at({0, 0, 0}), disk, pb);
    const auto tracked = between(disk, at({0, 0, 0}), disk, pb, kFlatTolerance, &last);
    EXPECT_NEAR(tracked.gap, full.gap, 1e-9) << "step " << k;
    last = tracked.normal;
  }
}

TEST(ContactGeometry, APairSymmetricAboutAPlaneHasItsNormalAndPointInThatPlane) {
  // Two disks whose axes and centres lie in the plane x = 37.5 (as in a two-disk scene released
  // in the plane), in every contact of the Y-configuration: a rim on a face, rim on rim, apart,
  // touching and overlapping, tracked and searched afresh. The mirror x -> 75 - x maps the pair
  // onto itself, so the normal and the point must lie in the plane exactly: a search that ends
  // 1e-14 off it gave the contact force an x component, and a released-in-plane pair left the
  // plane from it (issue 35: Fig 12 at d_eq 8 unperturbed, from step 2 201).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-90, 90), offset(-12, 12), u(0, 1);
  int cases = 0, off_plane = 0;
  for (int k = 0; k < 400; ++k) {
    const Pose pa = at({37.5, 228.28 - 10 * u(rng), 37.5 + 3 * u(rng)}, rot(angle(rng), {1, 0, 0}));
    const Quat qb = rot(angle(rng), {1, 0, 0});
    // The trailing disk above, placed where the pair is near contact: move it down the line of
    // centres until the gap is about a cell or less.
    Pose pb = at(pa.position + Vec3(0, 16, offset(rng)), qb);
    for (int i = 0; i < 200 && between(disk, pa, disk, pb).gap > 0.5; ++i) pb.position.y() -= 0.1;
    pb.position.y() -= 0.6 * u(rng);  // apart, touching or overlapping
    Vec3 hint(0, 1, 0);
    for (const bool tracked : {false, true}) {
      const auto g = between(disk, pa, disk, pb, kFlatTolerance, tracked ? &hint : nullptr);
      ++cases;
      off_plane += g.normal.x() != 0 || g.point.x() != 37.5;
      EXPECT_EQ(g.normal.x(), 0) << "case " << k << " gap " << g.gap;
      EXPECT_EQ(g.point.x(), 37.5) << "case " << k << " gap " << g.gap;
      hint = g.normal;
    }
  }
  EXPECT_EQ(off_plane, 0) << "of " << cases;
}
