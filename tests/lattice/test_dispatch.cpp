// Highway's dynamic dispatch (issue 19): the kernels exist for several SIMD targets and the best
// one the CPU runs is chosen at run time. The same lattice stepped on every target this build
// has and this CPU runs gives the same populations: bit for bit between the targets with fused
// multiply-add (AVX3, AVX2: each cell's arithmetic is the same, the lanes only change how many
// cells go at once), within round-off on SSE4 and the scalar fallback, which have none.
// SETTLER_SIMD_TARGET's switch is refused for names the build lacks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lattice/fluid_lattice.hpp"

using namespace settler::lattice;

namespace {

template <class T>
std::vector<double> stepped(CollisionKind kind, bool walls) {
  FluidConfig c;
  c.shape = {21, 10, 7};  // 21 + 2 ghosts: a row that ends inside a vector on every target
  c.collision.kind = kind;
  c.collision.tau = 0.56;
  c.force_field = true;
  if (walls)
    for (int f : {2, 3}) c.boundaries.faces[std::size_t(f)].kind = FaceKind::wall;
  FluidLattice<T> L(c);
  L.initialize([](int x, int y, int z) -> std::array<double, 4> {
    return {1e-3 * std::sin(0.3 * x + 0.2 * z), 0.02 * std::sin(0.6 * y), 0.01 * std::cos(0.29 * x),
            0.015 * std::sin(0.9 * z + y)};
  });
  L.set_fluid(4, 5, 3, false);  // a solid cell: masked lanes
  for (int x = 0; x < 21; ++x) L.set_force(x, 2, 2, {1e-5, -2e-5, 3e-6});
  for (int s = 0; s < 25; ++s) L.step();
  std::vector<double> out;
  for (int z = 0; z < 7; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 21; ++x)
        for (int q = 0; q < 19; ++q) out.push_back(double(L.post_collision(x, y, z, q)));
  return out;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

struct LiftLimit {
  ~LiftLimit() { limit_simd_target(""); }
};

}  // namespace

TEST(Dispatch, EveryTargetStepsTheLatticeAlike) {
  LiftLimit lift;
  const auto targets = simd_targets_built();
  ASSERT_FALSE(targets.empty());
  std::printf("targets built and runnable here: ");
  for (const auto& t : targets) std::printf("%s ", t.c_str());
  std::printf("\n");
  for (const auto kind : {CollisionKind::mrt, CollisionKind::trt}) {
    for (const bool walls : {false, true}) {
      std::vector<double> best_f, best_d;
      for (const auto& name : targets) {
        std::string lower = name;
        for (auto& ch : lower) ch = char(std::tolower(static_cast<unsigned char>(ch)));
        ASSERT_EQ(limit_simd_target(lower), "");
        ASSERT_EQ(simd_target(), name);
        const auto f = stepped<float>(kind, walls);
        const auto d = stepped<double>(kind, walls);
        if (best_f.empty()) {
          best_f = f, best_d = d;
          continue;
        }
        const double df = largest_difference(f, best_f), dd = largest_difference(d, best_d);
        if (lower == "sse4" || lower == "scalar" || lower == "emu128") {
          // No fused multiply-add on these: a*b+c rounds twice, so round-off only.
          EXPECT_LT(df, 2e-7) << name;
          EXPECT_LT(dd, 1e-15) << name;
        } else {
          EXPECT_EQ(df, 0.0) << name << " against " << targets[0];
          EXPECT_EQ(dd, 0.0) << name << " against " << targets[0];
        }
      }
    }
  }
}

TEST(Dispatch, ALimitToAnUnknownTargetIsRefusedNamingTheKnownOnes) {
  LiftLimit lift;
  const std::string why = limit_simd_target("avx9000");
  EXPECT_NE(why.find("'avx9000'"), std::string::npos) << why;
  std::string first = simd_targets_built().at(0);
  for (auto& ch : first) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  EXPECT_NE(why.find(first), std::string::npos) << why;
  // The scalar fallback exists in every build and runs everywhere.
  EXPECT_EQ(limit_simd_target("scalar"), "");
  EXPECT_EQ(simd_target(), "SCALAR");
  EXPECT_EQ(simd_lanes<float>(), 1u);
}
