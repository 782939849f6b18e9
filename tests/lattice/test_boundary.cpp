// Domain boundaries: periodic images, link bookkeeping at edges, uniform flow preserved.
#include <gtest/gtest.h>

#include <omp.h>
#include <cmath>

#include <cstring>
#include <random>

#include "lattice/fluid_lattice.hpp"

using namespace settler::lattice;

namespace {

std::array<double, 4> smooth_field(double x, double y, double z, double period) {
  const double k = 2 * M_PI / period;
  return {0.01 * std::sin(k * x + 0.3), 0.02 * std::cos(k * y), 0.015 * std::sin(k * z + 1.0),
          0.01 * std::cos(k * x) * std::sin(k * z)};
}

}  // namespace

// A periodic box and the same box doubled along one axis with the field repeated must evolve
// identically: the wrap carries exactly what the neighbour image would.
TEST(PeriodicFaces, DoubledBoxEvolvesLikeItsImage) {
  const int n = 6;
  for (int axis = 0; axis < 3; ++axis) {
    FluidConfig small, big;
    small.shape = {n, n, n};
    big.shape = small.shape;
    (axis == 0 ? big.shape.nx : axis == 1 ? big.shape.ny : big.shape.nz) *= 2;
    small.collision.kind = big.collision.kind = CollisionKind::mrt;
    FluidLattice<double> a(small), b(big);
    auto init = [&](int x, int y, int z) { return smooth_field(x, y, z, n); };
    a.initialize(init);
    b.initialize(init);
    for (int s = 0; s < 25; ++s) a.step(), b.step();
    double worst = 0;
    for (int z = 0; z < big.shape.nz; ++z)
      for (int y = 0; y < big.shape.ny; ++y)
        for (int x = 0; x < big.shape.nx; ++x) {
          const auto mb = b.macroscopic_at(x, y, z);
          const auto ma = a.macroscopic_at(x % n, y % n, z % n);
          for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(ma[k] - mb[k]));
        }
    EXPECT_LT(worst, 1e-15) << "axis " << axis;
  }
}

TEST(PeriodicFaces, UniformFlowStaysUniform) {
  FluidConfig c;
  c.shape = {5, 4, 3};
  FluidLattice<double> lat(c);
  lat.initialize([](int, int, int) { return std::array<double, 4>{0.001, 0.03, -0.02, 0.01}; });
  for (int s = 0; s < 50; ++s) lat.step();
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 5; ++x) {
        const auto m = lat.macroscopic_at(x, y, z);
        EXPECT_NEAR(m[0], 0.001, 1e-15);
        EXPECT_NEAR(m[1], 0.03, 1e-15);
        EXPECT_NEAR(m[2], -0.02, 1e-15);
        EXPECT_NEAR(m[3], 0.01, 1e-15);
      }
}

// Every (interior cell, direction) whose source lies outside the interior has exactly one link,
// and where a link leaves through a wall and a periodic face at once, the wall takes it.
TEST(BoundaryLinks, OneLinkPerMissingPopulationWallsWinAtEdges) {
  const int nx = 5, ny = 4, nz = 3;
  Layout L({nx, ny, nz}, 8);
  DomainBoundaries b;  // walls in x, periodic y and z
  b.faces[x_lo].kind = b.faces[x_hi].kind = FaceKind::wall;
  const auto links = build_boundary_links<double>(L, b);
  std::size_t missing = 0, through_x = 0;
  for (int z = 1; z <= nz; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x)
        for (int q = 1; q < 19; ++q) {
          const auto& e = d3q19::kE[q];
          const int sx = x - e[0], sy = y - e[1], sz = z - e[2];
          if (L.interior(sx, sy, sz)) continue;
          ++missing;
          if (sx < 1 || sx > nx) ++through_x;
        }
  EXPECT_EQ(links.copies.size() + links.pressure.size(), missing);
  EXPECT_EQ(links.count_by_kind[static_cast<int>(FaceKind::wall)], through_x);
  EXPECT_EQ(links.count_by_kind[static_cast<int>(FaceKind::periodic)], missing - through_x);
}

// The boundary pass runs over the links merged into runs (rows of a face in one array); it must
// write exactly what the link table says, link by link, at both step parities, for every kind
// of face including a velocity profile that varies along the face (no two links of a row share
// the added constant there). With the x faces' links left to the pass: test_walls_in_sweep.cpp
// holds the sweep's own application of them to this pass.
TEST(BoundaryLinks, ThePassWritesEveryLinkOfTheTableAtBothParities) {
  FluidConfig c;
  c.shape = {9, 7, 5};
  c.boundaries.faces[x_lo].kind = FaceKind::wall;
  c.boundaries.faces[x_hi].kind = FaceKind::wall;
  c.boundaries.faces[x_hi].velocity = {0, 0.01, -0.02};
  c.boundaries.faces[y_lo].kind = FaceKind::velocity_inlet;
  c.boundaries.faces[y_lo].profile = [](const Vec3& p) { return Vec3{0.001 * p[0], 0.03, 0}; };
  c.boundaries.faces[y_hi].kind = FaceKind::outflow;
  FluidLattice<double> lat(c);
  lat.set_walls_in_sweep(false);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const auto& table = lat.boundary_links().copies;
  ASSERT_GT(table.size(), 0u);
  for (int parity = 0; parity < 2; ++parity) {
    for (int z = 0; z < 5; ++z)
      for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x)
          for (int q = 0; q < 19; ++q) lat.set_post_collision(x, y, z, q, u(rng));
    lat.apply_domain_boundaries();
    for (std::size_t k = 0; k < table.size(); ++k) {
      const double want = lat.slot(Slot::q(table.src[k]), Slot::i(table.src[k])) + table.add[k];
      ASSERT_EQ(lat.slot(Slot::q(table.dst[k]), Slot::i(table.dst[k])), want)
          << "link " << k << " at parity " << parity;
    }
    lat.collide_stream();
  }
}

// In a closed box the links of a y or z face merge into rows along x and those of an x face into
// columns: the pass runs over a table a small fraction of the links' size.
TEST(BoundaryLinks, AClosedBoxsLinksMergeIntoRows) {
  FluidConfig c;
  c.shape = {32, 24, 16};
  c.boundaries = DomainBoundaries::closed_box();
  FluidLattice<float> lat(c);
  const std::size_t links = lat.boundary_links().copies.size();
  EXPECT_LT(lat.boundary_runs() * 8, links) << lat.boundary_runs() << " runs for " << links;
}

TEST(BoundaryLinks, OutflowCopiesFromTheGhostsInnerNeighbour) {
  // A linear shear u_y(x... ) leaving through x_hi by zero-gradient outflow: with walls absent
  // and the shear along y periodic, the outflow of a field uniform in x is exact.
  FluidConfig c;
  c.shape = {6, 8, 1};
  c.boundaries.faces[x_lo].kind = FaceKind::velocity_inlet;
  c.boundaries.faces[x_lo].velocity = {0.02, 0, 0};
  c.boundaries.faces[x_hi].kind = FaceKind::outflow;
  FluidLattice<double> lat(c);
  lat.initialize([](int, int, int) { return std::array<double, 4>{0, 0.02, 0, 0}; });
  for (int s = 0; s < 200; ++s) lat.step();
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 6; ++x) {
      const auto m = lat.macroscopic_at(x, y, 0);
      EXPECT_NEAR(m[1], 0.02, 1e-14) << x << "," << y;
      EXPECT_NEAR(m[2], 0.0, 1e-14);
    }
}

// The sweep computes every cell the same way whatever the thread split: 1 and 2 threads give
// bit-identical fields (restarts and cluster runs rely on it).
TEST(Threads, ResultsDoNotDependOnTheThreadCount) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    FluidConfig c;
    c.shape = {13, 9, 7};
    c.boundaries = DomainBoundaries::closed_box();
    c.boundaries.faces[z_hi].velocity = {0.05, 0.01, 0};
    c.body_force = {1e-5, 0, 0};
    FluidLattice<float> lat(c);
    lat.initialize([](int x, int y, int z) {
      return std::array<double, 4>{0.001 * x, 0.01 * std::sin(y), 0.0, 0.01 * std::cos(z)};
    });
    for (int s = 0; s < 51; ++s) lat.step();
    std::vector<float> state;
    for (int z = 0; z < 7; ++z)
      for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 13; ++x)
          for (int q = 0; q < 19; ++q) state.push_back(lat.post_collision(x, y, z, q));
    return state;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(1);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
}

// A per-cell force field equal everywhere is the uniform force, bit for bit; a field that acts
// only on part of the domain drives only that part.
TEST(ForceField, UniformFieldEqualsUniformForceAndALocalFieldActsLocally) {
  auto run = [](bool field, bool local) {
    FluidConfig c;
    c.shape = {9, 6, 5};
    c.boundaries.faces[x_lo].kind = c.boundaries.faces[x_hi].kind = FaceKind::wall;
    c.collision.kind = CollisionKind::mrt;
    const Vec3 F{0, 2e-5, -1e-5};
    if (!field) c.body_force = F;
    c.force_field = field;
    FluidLattice<double> lat(c);
    if (field)
      for (int z = 0; z < 5; ++z)
        for (int y = 0; y < 6; ++y)
          for (int x = 0; x < 9; ++x) lat.set_force(x, y, z, (!local || x < 3) ? F : Vec3{0, 0, 0});
    lat.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
    for (int s = 0; s < 40; ++s) lat.step();
    return lat;
  };
  const auto a = run(false, false), b = run(true, false), local = run(true, true);
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 9; ++x) {
        for (int q = 0; q < 19; ++q)
          EXPECT_EQ(a.post_collision(x, y, z, q), b.post_collision(x, y, z, q));
        EXPECT_EQ(a.macroscopic_at(x, y, z), b.macroscopic_at(x, y, z));
      }
  // Momentum builds up where the force acts and spreads from there by viscosity only.
  EXPECT_GT(local.macroscopic_at(1, 2, 2)[2], 10 * std::abs(local.macroscopic_at(7, 2, 2)[2]));
  FluidConfig no_field;
  no_field.shape = {4, 4, 4};
  FluidLattice<double> plain(no_field);
  EXPECT_THROW(plain.set_force(0, 0, 0, {0, 0, 0}), std::logic_error);
}
