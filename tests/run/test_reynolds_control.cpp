// Points at their target Re (issue 17): the controller scales gravity until the lowest free body
// falls at the target speed; a run says in result.json whether it landed within the tolerance,
// and a resumed run continues the controller bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/trajectory.hpp"
#include "run/run.hpp"
#include "scene/reynolds_control.hpp"
#include "scene/simulation.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / "settler-test-reynolds" / name;
  fs::remove_all(d);
  return d;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// A sphere of 6 cells in a 24 x 96 x 24 column (walls in x and z, periodic in y, a tank bottom)
// aimed at Re 5 (u = 0.02, nu = 0.024, tau 0.572) under 1.8 times the gravity whose Stokes drag
// with Schiller-Naumann's correction would balance it at that speed: the uncontrolled sphere
// falls well above its target.
scene::Scene sphere_column(double target) {
  const double d = 6, u = 0.02, re = 5, nu = u * d / re;
  const double cd_ratio = 1 + 0.15 * std::pow(re, 0.687);
  const double volume = M_PI / 6 * d * d * d, drag = 3 * M_PI * nu * d * u * cd_ratio;
  const double g = 1.8 * drag / (0.5 * volume);  // density ratio 1.5
  json doc = {
      {"settler_scene", 1},
      {"domain", {{"cells", {24, 96, 24}}}},
      {"fluid", {{"viscosity", nu}}},
      {"boundaries", {{"x_lo", "wall"}, {"x_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}}},
      {"gravity", {0, -g, 0}},
      {"tank_bottom", true},
      {"bodies", json::array({{{"name", "sphere"},
                               {"shape", {{"kind", "sphere"}, {"diameter", d}}},
                               {"density", 1.5},
                               {"position", {12, 80, 12}}}})},
      {"run", {{"steps", 6000}}},
      {"output", {{"trajectory_every", 20}}}};
  if (target > 0) doc["reynolds_control"] = {{"target", target}, {"block", 1.0}};
  return scene::scene_from_json(doc);
}

}  // namespace

TEST(ReynoldsControl, ASphereAimedAtRe5LandsThereWhileTheUncontrolledOneOvershoots) {
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("uncontrolled");
  ASSERT_EQ(run::run_scene(sphere_column(0), o).status, run::RunStatus::done);
  const json free = read_json(o.out / "result.json");
  o.out = scratch("controlled");
  ASSERT_EQ(run::run_scene(sphere_column(5), o).status, run::RunStatus::done);
  const json aimed = read_json(o.out / "result.json");

  // Without control it is well off (it has no target, so it is not judged).
  EXPECT_GT(free["re_measured"].get<double>(), 5 * 1.15) << free["re_measured"];
  EXPECT_FALSE(free.contains("re_target"));
  // With control: within the 3 % tolerance, and it says so.
  const double re = aimed["re_measured"];
  EXPECT_NEAR(re, 5, 0.03 * 5) << aimed.dump(1);
  EXPECT_EQ(aimed["re_target"], 5);
  EXPECT_EQ(aimed["re_on_target"], true);
  // The gravity used is stored, lower than the one given, and agrees with the effect's report.
  json report;
  for (const auto& e : aimed["effects"])
    if (e["name"] == "reynolds_control") report = e["report"];
  ASSERT_TRUE(report.is_object()) << aimed["effects"].dump();
  EXPECT_GT(report["corrections"].get<int>(), 3);
  const double scale = report["gravity_scale"];
  EXPECT_LT(scale, 0.9);
  const double g0 = sphere_column(5).gravity.y(), g_used = aimed["gravity_used"][1];
  EXPECT_DOUBLE_EQ(g_used, scale * g0);
}

TEST(ReynoldsControl, TheTankBottomFollowsTheScaledGravity) {
  auto s = sphere_column(5);
  s.steps = 1000;
  s.reynolds_control.block = 0.1;  // 30 steps a block: corrections once the start is over
  scene::Simulation<float> sim(s);
  const auto base = sim.fluid().config().body_force;
  ASSERT_GT(base[1], 0);  // the tank bottom holds the fluid up against the sphere's weight
  for (int k = 0; k < 1000; ++k) sim.step();
  const double scale = sim.loop().world().shared.get<scene::GravityScale>().now;
  ASSERT_NE(scale, 1.0);
  EXPECT_DOUBLE_EQ(sim.fluid().config().body_force[1], base[1] * scale);
}

TEST(ReynoldsControl, AnUncontrollableSceneIsRefusedNamingTheField) {
  auto s = sphere_column(5);
  s.gravity = body::Vec3::Zero();
  s.tank_bottom = false;
  try {
    scene::Simulation<float> sim(s);
    FAIL() << "a scene without gravity was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reynolds_control.target"), std::string::npos) << e.what();
  }
  s = sphere_column(5);
  s.bodies[0].motion = body::Motion::fixed;
  EXPECT_THROW(scene::Simulation<float> sim(s), std::invalid_argument);
}

// The controller's memory (scale, block sums, whether it has started) is in the checkpoint: a
// run stopped after a correction and resumed continues bit for bit.
TEST(ReynoldsControl, AResumedRunContinuesTheControllerBitForBit) {
  auto s = sphere_column(5);
  s.steps = 900;
  s.checkpoint_every = 300;
  s.reynolds_control.block = 0.1;
  s.reynolds_control.fast_until = 0.5;
  s.reynolds_control.window_block = 0.2;
  s.output.trajectory_every = 1;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("straight");
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.out = scratch("interrupted");
  o.steps = 750;  // its last checkpoint at 600, in the window phase
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.steps = 0;
  o.resume = true;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  const json straight = read_json(o.out.parent_path() / "straight" / "result.json");
  const json resumed = read_json(o.out / "result.json");
  EXPECT_EQ(resumed["resumed_from"], 600);
  EXPECT_EQ(straight["gravity_used"], resumed["gravity_used"]);
  const auto a = io::Trajectory::read(o.out.parent_path() / "straight" / "trajectory.h5");
  const auto b = io::Trajectory::read(o.out / "trajectory.h5");
  ASSERT_EQ(a.bodies()[0].size(), b.bodies()[0].size());
  for (std::size_t i = 0; i < a.bodies()[0].size(); ++i) {
    ASSERT_EQ(a.bodies()[0][i].pose.position, b.bodies()[0][i].pose.position) << i;
    ASSERT_EQ(a.bodies()[0][i].pose.velocity, b.bodies()[0][i].pose.velocity) << i;
  }
  bool found = false;
  for (const auto& e : straight["effects"]) {
    if (e["name"] != "reynolds_control") continue;
    found = true;
    EXPECT_GT(e["report"]["corrections"].get<int>(), 2);
  }
  EXPECT_TRUE(found) << straight["effects"].dump();
}
