// The seeded release perturbation (issue 17): reproducible from its seed (bit-identical runs for
// equal seeds, different for different ones), bounded by its sizes, and a zero perturbation is
// the unperturbed run bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene/perturbation.hpp"
#include "scene/simulation.hpp"

using namespace settler;
using nlohmann::json;

namespace {

body::Pose pitched_release() {
  body::Pose p;
  p.position = body::Vec3(10, 20, 10);
  // The axis 60 deg from y in the y-z plane, as the two-disk builder releases it.
  p.orientation = body::Quat(
      Eigen::AngleAxisd(60 * std::numbers::pi / 180 - std::numbers::pi / 2, body::Vec3::UnitX()));
  return p;
}

// Two free disks in a small walled box, released pitched, 30 steps.
scene::Scene pair(json perturbation) {
  const auto disk = [](const std::string& name, double y) {
    return json{{"name", name},
                {"shape", {{"diameter", 8}, {"length", 1.6}}},
                {"density", 1.2},
                {"position", {10, y, 10}},
                {"orientation", {{"axis", {1, 0, 0}}, {"angle_deg", -30}}}};
  };
  json d = {
      {"settler_scene", 1},
      {"domain", {{"cells", {20, 48, 20}}}},
      {"fluid", {{"viscosity", 0.05}}},
      {"boundaries", {{"x_lo", "wall"}, {"x_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}}},
      {"gravity", {0, -2e-4, 0}},
      {"bodies", json::array({disk("trailing", 34), disk("leading", 16)})},
      {"run", {{"steps", 30}}}};
  if (!perturbation.is_null()) d["perturbation"] = perturbation;
  return scene::scene_from_json(d);
}

std::vector<body::Pose> run_pair(const scene::Scene& s) {
  scene::Simulation<float> sim(s);
  for (int k = 0; k < 30; ++k) sim.step();
  std::vector<body::Pose> out;
  for (const auto& b : sim.bodies()) out.push_back(b.pose());
  return out;
}

bool same_bits(const std::vector<body::Pose>& a, const std::vector<body::Pose>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position || a[i].velocity != b[i].velocity ||
        a[i].orientation.coeffs() != b[i].orientation.coeffs() ||
        a[i].angular_velocity != b[i].angular_velocity)
      return false;
  return true;
}

}  // namespace

TEST(Perturbation, AZeroPerturbationLeavesTheReleaseAsGivenWhateverTheSeed) {
  const auto p = pitched_release();
  for (std::int64_t seed : {0, 1, 99}) {
    const auto q = scene::perturbed_release(p, {0, 0, seed}, 1, 8);
    EXPECT_EQ(q.position, p.position);
    EXPECT_EQ(q.orientation.coeffs(), p.orientation.coeffs());
  }
}

TEST(Perturbation, ItTurnsTheAxisOutOfTheReleasePlaneWithinItsSizeAndIsReproducible) {
  const auto p = pitched_release();
  const scene::ReleasePerturbation r{0.5, 0.02, 7};
  double largest_tilt = 0;
  for (std::size_t i = 0; i < 50; ++i) {
    const auto q = scene::perturbed_release(p, r, i, 8);
    const body::Vec3 axis = q.orientation * body::Vec3::UnitZ();
    const double out_of_plane = std::asin(std::abs(axis.x())) * 180 / std::numbers::pi;
    EXPECT_LE(out_of_plane, 0.5 + 1e-9) << i;
    largest_tilt = std::max(largest_tilt, out_of_plane);
    EXPECT_LE(std::abs(q.position.x() - p.position.x()), 0.02 * 8 + 1e-12) << i;
    EXPECT_EQ(q.position.y(), p.position.y());
    // The same seed and index: the same bits.
    const auto again = scene::perturbed_release(p, r, i, 8);
    EXPECT_EQ(again.orientation.coeffs(), q.orientation.coeffs());
    EXPECT_EQ(again.position, q.position);
  }
  EXPECT_GT(largest_tilt, 0.3);  // the draws fill the range, not a corner of it
  // Another seed, another release.
  const auto a = scene::perturbed_release(p, r, 0, 8);
  const auto b = scene::perturbed_release(p, {0.5, 0.02, 8}, 0, 8);
  EXPECT_NE(a.orientation.coeffs(), b.orientation.coeffs());
}

TEST(Perturbation, EqualSeedsRunBitIdenticalOthersDifferAndZeroIsTheUnperturbedRun) {
  const auto plain = run_pair(pair(nullptr));
  const auto seed1 = run_pair(pair({{"tilt", 0.5}, {"seed", 1}}));
  EXPECT_TRUE(same_bits(seed1, run_pair(pair({{"tilt", 0.5}, {"seed", 1}}))));
  EXPECT_FALSE(same_bits(seed1, run_pair(pair({{"tilt", 0.5}, {"seed", 2}}))));
  EXPECT_FALSE(same_bits(seed1, plain));
  EXPECT_TRUE(same_bits(plain, run_pair(pair({{"tilt", 0}, {"offset", 0}, {"seed", 7}}))));
  // The perturbation moved the bodies out of the y-z plane; the plain release stays in it.
  EXPECT_NE(seed1[0].angular_velocity.y(), 0.0);
  EXPECT_EQ(plain[0].position.x(), 10.0f);
}

TEST(Perturbation, OutOfRangeSizesAreRefusedNamingTheField) {
  try {
    pair({{"tilt", 45}});
    FAIL() << "a tilt of 45 degrees was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scene.perturbation.tilt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pair({{"offset", -0.1}}), std::invalid_argument);
  EXPECT_THROW(pair({{"spin", 1}}), std::invalid_argument);
}
