// The x faces' links applied inside the sweep (issue 16, WallPatch): the sweep with its patches
// gives the populations of the boundary pass bit for bit, for every storage type, on every SIMD
// target this CPU runs, at both parities, for rows that end anywhere in a vector, with moving
// walls, profiles, periodic wraps and solid cells on the walls; links that cannot go in the
// sweep (an outflow copies from a cell the sweep rewrites) stay in the pass.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "lattice/fluid_lattice.hpp"

using namespace settler::lattice;

namespace {

struct LiftLimit {
  ~LiftLimit() { limit_simd_target(""); }
};

enum class Box { paper, periodic, open, x_periodic };

FluidConfig config(int nx, Box box) {
  FluidConfig c;
  c.shape = {nx, 5, 4};
  c.collision.kind = CollisionKind::mrt;
  c.collision.tau = 0.58;
  c.body_force = {2e-6, -1e-5, 3e-6};
  auto& f = c.boundaries.faces;
  if (box == Box::paper) {
    for (int face : {x_lo, x_hi, z_lo, z_hi}) f[std::size_t(face)].kind = FaceKind::wall;
    f[x_lo].velocity = {0, 0.01, -0.02};  // tangential: a moving wall adds to its links
    f[x_hi].profile = [](const Vec3& p) { return Vec3{0, 0.003 * p[2], 0.001 * p[1]}; };
  } else if (box == Box::x_periodic) {
    // Walls on y and z around a periodic x: at the edges a wall wins over the wrap, so some
    // links on an x ghost bounce back while the others wrap.
    for (int face : {y_lo, y_hi, z_lo, z_hi}) f[std::size_t(face)].kind = FaceKind::wall;
    f[y_hi].velocity = {0.02, 0, 0.01};
  } else if (box == Box::open) {
    f[x_lo].kind = FaceKind::velocity_inlet;
    f[x_lo].velocity = {0.02, 0, 0};
    f[x_hi].kind = FaceKind::outflow;
    f[z_lo].kind = FaceKind::wall;
    f[z_hi].kind = FaceKind::pressure_outlet;
  }
  return c;
}

// Random populations in every interior slot (and solid cells at both walls).
template <class T>
void scramble(FluidLattice<T>& L, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  const auto& s = L.shape();
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x)
        for (int q = 0; q < 19; ++q) L.set_post_collision(x, y, z, q, T(u(rng)));
  L.set_fluid(0, 2, 1, false);
  L.set_fluid(s.nx - 1, 3, 2, false);
}

template <class T>
std::vector<std::uint8_t> interior_bits(const FluidLattice<T>& L) {
  std::vector<std::uint8_t> out;
  const auto& s = L.shape();
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x)
        for (int q = 0; q < 19; ++q) {
          const T v = L.post_collision(x, y, z, q);
          const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
          out.insert(out.end(), b, b + sizeof(T));
        }
  return out;
}

// Steps two copies of one scrambled lattice, patches on and off, and compares after each step.
template <class T>
void expect_same_as_the_pass(int nx, Box box, const std::string& target) {
  FluidLattice<T> in_sweep(config(nx, box)), in_pass(config(nx, box));
  in_pass.set_walls_in_sweep(false);
  scramble(in_sweep, unsigned(nx));
  scramble(in_pass, unsigned(nx));
  for (int s = 1; s <= 4; ++s) {
    in_sweep.step();
    in_pass.step();
    ASSERT_TRUE(interior_bits(in_sweep) == interior_bits(in_pass))
        << "nx " << nx << ", box " << int(box) << ", storage of " << sizeof(T) << " bytes, target "
        << target << ", after step " << s;
  }
}

template <class T>
void for_every_target_and_row_length(Box box) {
  LiftLimit lift;
  for (const std::string& name : simd_targets_built()) {
    std::string lower = name;
    for (auto& ch : lower) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    ASSERT_EQ(limit_simd_target(lower), "");
    // Rows of one cell, ending before, at and after a vector's end (8 and 16 lanes).
    for (int nx : {1, 2, 6, 7, 8, 13, 14, 15, 16, 17, 29, 30, 31, 33})
      expect_same_as_the_pass<T>(nx, box, name);
  }
}

}  // namespace

TEST(WallsInSweep, BounceBackWallsGiveThePassBitsInFloat) {
  for_every_target_and_row_length<float>(Box::paper);
}
TEST(WallsInSweep, BounceBackWallsGiveThePassBitsInDouble) {
  for_every_target_and_row_length<double>(Box::paper);
}
TEST(WallsInSweep, BounceBackWallsGiveThePassBitsInHalf) {
  for_every_target_and_row_length<Fp16s>(Box::paper);
}
TEST(WallsInSweep, PeriodicWrapsGiveThePassBits) {
  for_every_target_and_row_length<float>(Box::periodic);
  for_every_target_and_row_length<Fp16s>(Box::periodic);
}
TEST(WallsInSweep, OpenFacesGiveThePassBits) {
  for_every_target_and_row_length<float>(Box::open);
  for_every_target_and_row_length<Fp16s>(Box::open);
}
TEST(WallsInSweep, APeriodicXBetweenWallsGivesThePassBits) {
  for_every_target_and_row_length<float>(Box::x_periodic);
  for_every_target_and_row_length<double>(Box::x_periodic);
}

// Which links move: on the paper's box all five entering directions of both x faces for every
// row, none of the z faces' or the periodic y wrap's. An inlet's links (bounce-back with a
// velocity) move; an outflow face's stay in the pass, except at its edges, where the cell it
// copies from streams into a ghost row (or a wall wins) and no lane rewrites the source.
TEST(WallsInSweep, TheSweepTakesTheXFacesLinksAndNoOthers) {
  const int nx = 9, ny = 5, nz = 4;
  FluidLattice<float> paper(config(nx, Box::paper));
  EXPECT_EQ(paper.links_in_sweep(), std::size_t(2 * 5 * ny * nz));
  const std::size_t runs_with = paper.boundary_runs();
  paper.set_walls_in_sweep(false);
  EXPECT_EQ(paper.links_in_sweep(), 0u);
  EXPECT_GT(paper.boundary_runs(), runs_with);

  FluidLattice<float> open(config(nx, Box::open));
  EXPECT_GT(open.links_in_sweep(), std::size_t(5 * ny * nz));
  EXPECT_LT(open.links_in_sweep(), std::size_t(5 * ny * nz + 2 * 5 * (ny + nz)));

  FluidLattice<float> periodic(config(nx, Box::periodic));
  EXPECT_EQ(periodic.links_in_sweep(), std::size_t(2 * 5 * ny * nz));
}

// A resumed run of the paper's box continues bit for bit: the patches read only slots that the
// raw state holds, so nothing outside the arrays needs saving.
TEST(WallsInSweep, ARawCopyOfTheStateContinuesBitForBit) {
  FluidLattice<Fp16s> a(config(13, Box::paper));
  scramble(a, 7);
  for (int s = 0; s < 3; ++s) a.step();  // an odd step count: the odd sweep is next
  FluidLattice<Fp16s> b(config(13, Box::paper));
  for (int q = 0; q < 19; ++q)
    std::memcpy(b.raw_array(q), a.raw_array(q), a.raw_elements() * sizeof(Fp16s));
  std::memcpy(b.raw_fluid_bits(), a.raw_fluid_bits(), a.raw_fluid_bytes());
  b.restore_raw_steps(a.steps());
  for (int s = 0; s < 3; ++s) {
    a.step();
    b.step();
  }
  EXPECT_TRUE(interior_bits(a) == interior_bits(b));
}
