// Mass in closed boxes (issue 21): a body moving through the fluid covers compressed fluid
// ahead of it and refills behind it at a lower density, so the fluid lost mass with every cell
// travelled (-5.5e-5 per cell over 2 500 steps of examples/scenes/sphere-settling-si.json).
// The coupler now puts the difference back around the body; these runs hold the fluid's mass
// to round-off with it, and show the loss without it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "run/run.hpp"
#include "scene/scene.hpp"

using namespace settler;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json closed_box(const std::string& motion) {
  json doc = json::parse(R"({
    "settler_scene": 1, "name": "closed-box",
    "domain": {"cells": [28, 28, 40]},
    "fluid": {"viscosity": 0.03},
    "boundaries": {"x_lo": "wall", "x_hi": "wall", "y_lo": "wall", "y_hi": "wall",
                   "z_lo": "wall", "z_hi": "wall"},
    "gravity": [0, 0, -4e-5],
    "bodies": [{"name": "ball", "shape": {"kind": "sphere", "diameter": 8}, "density": 2,
                "position": [14.1, 13.8, 30.2]}],
    "run": {"steps": 500}, "output": {"trajectory_every": 50}
  })");
  doc["bodies"][0]["motion"] = motion;
  if (motion == "prescribed") doc["bodies"][0]["velocity"] = {0.003, -0.002, -0.03};
  return doc;
}

json run_box(json doc, bool conserve, const char* name) {
  doc["fidelity"] = {{"conserve_mass", conserve}};
  const auto dir = fs::temp_directory_path() / "settler-test-mass" / name;
  fs::remove_all(dir);
  run::RunOptions o;
  o.out = dir;
  o.progress = false;
  const auto r = run::run_scene(scene::scene_from_json(doc), o);
  EXPECT_EQ(r.status, run::RunStatus::done) << r.message;
  std::ifstream in(dir / "result.json");
  return json::parse(in);
}

double drift(const json& result) {
  return result["mass_drift"].get<double>();
}

}  // namespace

TEST(MassConservation, ABodyDrivenThroughAClosedBoxLeavesTheFluidsMassAsItWas) {
  const json on = run_box(closed_box("prescribed"), true, "prescribed-on");
  const json off = run_box(closed_box("prescribed"), false, "prescribed-off");
  // 15 cells of travel: without the return the fluid loses mass; with it, round-off remains.
  EXPECT_LT(drift(off), -1e-6) << off["mass_drift"];
  EXPECT_LT(std::abs(drift(on)), 1e-7) << on["mass_drift"];
  EXPECT_LT(std::abs(drift(on)), 0.02 * std::abs(drift(off)));
  // What was returned is what covering and refilling took.
  for (const auto& e : on["effects"])
    if (e["name"] == "bounce_back+refill") {
      const auto& r = e["report"];
      EXPECT_NEAR(r["mass_returned"].get<double>(),
                  r["mass_covered"].get<double>() - r["mass_refilled"].get<double>() -
                      r["mass_links"].get<double>(),
                  1e-6);
      EXPECT_GT(std::abs(r["mass_returned"].get<double>()), 0.0);
    }
}

TEST(MassConservation, ASphereSettlingInAClosedBoxKeepsTheFluidsMass) {
  const json on = run_box(closed_box("free"), true, "free-on");
  const json off = run_box(closed_box("free"), false, "free-off");
  EXPECT_LT(std::abs(drift(on)), 0.05 * std::abs(drift(off)))
      << on["mass_drift"] << " vs " << off["mass_drift"];
}

TEST(MassConservation, AFixedBodyNeedsNothingReturned) {
  const json on = run_box(closed_box("fixed"), true, "fixed-on");
  EXPECT_LT(std::abs(drift(on)), 1e-8) << on["mass_drift"];
}
