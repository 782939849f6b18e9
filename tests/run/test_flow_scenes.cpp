// Scenes with open and moving faces (issue 21): a document can ask for velocity inlets,
// pressure outlets, outflow and moving walls, in lattice units or SI, with named errors; a body
// held in the stream gets its drag and lift coefficients and Strouhal number in result.json;
// a sphere settling along z has its Re measured along gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "analysis/flow_coefficients.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"

using namespace settler;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json stream_doc() {
  return json::parse(R"({
    "settler_scene": 1, "name": "sphere-in-stream",
    "domain": {"cells": [48, 24, 24]},
    "fluid": {"viscosity": 0.05},
    "boundaries": {"x_lo": {"kind": "velocity_inlet", "velocity": [0.04, 0, 0]},
                   "x_hi": {"kind": "pressure_outlet", "delta_rho": 0}},
    "bodies": [{"name": "ball", "shape": {"kind": "sphere", "diameter": 8}, "density": 1.5,
                "position": [16, 12.1, 12.2], "motion": "fixed"}],
    "run": {"steps": 600}, "output": {"trajectory_every": 10}
  })");
}

void refused(const json& doc, const std::string& field, const std::string& also) {
  try {
    scene::scene_from_json(doc);
    ADD_FAILURE() << "accepted; expected an error at " << field;
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("scene." + field, 0), 0u) << m;
    EXPECT_NE(m.find(also), std::string::npos) << m;
  }
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(FlowScenes, InletsOutletsAndMovingWallsAreReadWrittenAndReachTheLattice) {
  auto doc = stream_doc();
  doc["boundaries"]["y_lo"] = "wall";
  doc["boundaries"]["y_hi"] = {{"kind", "wall"}, {"velocity", {0.02, 0, 0.01}}};
  doc["boundaries"]["z_lo"] = doc["boundaries"]["z_hi"] = "outflow";
  const auto s = scene::scene_from_json(doc);
  EXPECT_EQ(s.faces[lattice::x_lo], lattice::FaceKind::velocity_inlet);
  EXPECT_EQ(s.faces[lattice::x_hi], lattice::FaceKind::pressure_outlet);
  EXPECT_EQ(s.faces[lattice::z_lo], lattice::FaceKind::outflow);
  const auto cfg = scene::fluid_config(s);
  EXPECT_DOUBLE_EQ(cfg.boundaries.faces[lattice::x_lo].velocity[0], 0.04);
  EXPECT_DOUBLE_EQ(cfg.boundaries.faces[lattice::y_hi].velocity[2], 0.01);
  ASSERT_TRUE(scene::stream_velocity(s));
  EXPECT_DOUBLE_EQ(scene::stream_velocity(s)->x(), 0.04);
  // Written and read back the same.
  const auto again = scene::scene_from_json(scene::to_json(s));
  EXPECT_EQ(scene::to_json(again), scene::to_json(s));
  EXPECT_DOUBLE_EQ(again.face_flow[lattice::y_hi].velocity[0], 0.02);
}

TEST(FlowScenes, BadFacesAreNamedWithWhatIsAllowed) {
  auto doc = stream_doc();
  doc["boundaries"]["x_lo"]["velocity"] = {-0.04, 0, 0};
  refused(doc, "boundaries.x_lo.velocity", "must point into the box (+x)");
  doc = stream_doc();
  doc["boundaries"]["x_lo"]["velocity"] = {0.5, 0, 0};
  refused(doc, "boundaries.x_lo.velocity", "up to 0.2");
  doc = stream_doc();
  doc["boundaries"]["y_lo"] =
      doc["boundaries"]["y_hi"] = {{"kind", "wall"}, {"velocity", {0, 0.01, 0}}};
  refused(doc, "boundaries.y_lo.velocity", "the y component must be 0");
  doc = stream_doc();
  doc["boundaries"]["x_hi"]["velocity"] = {0.01, 0, 0};
  refused(doc, "boundaries.x_hi.velocity", "only a wall or a velocity_inlet");
  doc = stream_doc();
  doc["boundaries"]["x_lo"]["delta_rho"] = 0.01;
  refused(doc, "boundaries.x_lo.delta_rho", "only a pressure_outlet");
  doc = stream_doc();
  doc["boundaries"]["x_lo"] = {{"velocity", {0.04, 0, 0}}};
  refused(doc, "boundaries.x_lo.kind", "missing");
  doc = stream_doc();
  doc["boundaries"]["x_lo"] = "inlet";
  refused(doc, "boundaries.x_lo", "velocity_inlet");
}

TEST(FlowScenes, AnSiInletIsConvertedToCellsPerStep) {
  auto doc = stream_doc();
  doc["units"] = {{"system", "si"}, {"dx", 0.001}, {"tau", 0.8}};
  doc["fluid"] = {{"viscosity", 1e-6}, {"density", 1000}};
  doc["domain"] = {{"size", {0.048, 0.024, 0.024}}};
  doc["bodies"][0]["shape"]["diameter"] = 0.008;
  doc["bodies"][0]["density"] = 1500;
  doc["bodies"][0]["position"] = {0.016, 0.012, 0.012};
  // dt = dx^2 nu_lattice / nu = 1e-6 * 0.1 / 1e-6 = 0.1 s: 1 mm/s is 0.1 cells per step.
  doc["boundaries"]["x_lo"]["velocity"] = {0.001, 0, 0};
  const auto s = scene::scene_from_json(doc);
  EXPECT_NEAR(s.face_flow[lattice::x_lo].velocity[0], 0.1, 1e-12);
  // 1 cm/s would be 1 cell per step: refused, in the document's own terms.
  doc["boundaries"]["x_lo"]["velocity"] = {0.01, 0, 0};
  refused(doc, "boundaries.x_lo.velocity", "up to 0.2");
}

TEST(FlowScenes, ABodyInAStreamGetsItsDragLiftAndStrouhal) {
  const auto dir = fs::temp_directory_path() / "settler-test-flow" / "stream";
  fs::remove_all(dir);
  run::RunOptions o;
  o.out = dir;
  o.progress = false;
  const auto r = run::run_scene(scene::scene_from_json(stream_doc()), o);
  ASSERT_EQ(r.status, run::RunStatus::done) << r.message;
  const auto j = read_json(dir / "result.json");
  ASSERT_TRUE(j.contains("flow")) << j.dump();
  const auto& ball = j["flow"]["bodies"]["ball"];
  // Re = U D / nu = 6.4: a steady wake, drag of the order of the standard curve's (24/Re (1 +
  // 0.15 Re^0.687) = 5.8) raised by the box's blockage and periodic images (D/W = 1/3), no lift.
  EXPECT_NEAR(ball["reynolds"].get<double>(), 0.04 * 8 / 0.05, 1e-9);
  EXPECT_GT(ball["C_D"].get<double>(), 5.0);
  EXPECT_LT(ball["C_D"].get<double>(), 40.0);
  EXPECT_LT(std::abs(ball["C_L_mean"].get<double>()), 0.1 * ball["C_D"].get<double>());
  EXPECT_NEAR(ball["projected_area"].get<double>(), std::numbers::pi * 16, 1e-9);
  EXPECT_TRUE(ball["strouhal"].is_null()) << ball;  // a steady wake has no frequency
}

TEST(FlowScenes, TheStrouhalNumberIsTheLiftsFrequency) {
  // A hand-made signal: drag 2, lift 0.5 sin(2 pi f t) + 0.1 along y, stream 0.05 along x.
  io::Trajectory t({"cyl"});
  auto shape = std::make_shared<body::Cylinder>(10.0, 4.0);
  const double f = 1.0 / 400, U = 0.05;
  for (int k = 0; k <= 4000; ++k) {
    body::Pose p;
    p.position = body::Vec3(20, 20, 2);
    std::vector<body::RigidBody> bodies;
    bodies.emplace_back(shape, 1.0, p, body::Motion::fixed);
    const double lift = 0.1 + 0.5 * std::sin(2 * std::numbers::pi * f * k + 0.3);
    t.record(k, double(k), bodies, {{body::Vec3(2, lift, 0), body::Vec3::Zero()}}, nullptr);
  }
  const auto c = analysis::flow_coefficients(t, 0, *shape, body::Vec3(U, 0, 0));
  // The axis is z, normal to the stream: the side's shadow 2 r l = 40.
  EXPECT_NEAR(c.area, 40, 1e-9);
  const double q = 0.5 * U * U * 40;
  EXPECT_NEAR(c.drag, 2 / q, 1e-9);
  EXPECT_NEAR(c.lift_direction.y(), 1, 1e-9);
  EXPECT_NEAR(c.lift_mean, 0.1 / q, 1e-3 / q);
  EXPECT_NEAR(c.lift_rms, 0.5 / std::sqrt(2) / q, 2e-3 / q);
  ASSERT_TRUE(c.strouhal);
  EXPECT_NEAR(*c.strouhal, f * 10 / U, 1e-3 * f * 10 / U);
}

// Issue 21: result.json's Re was -u_y whatever the gravity; a sphere settling along -z got ~0.
TEST(FlowScenes, ReIsMeasuredAlongGravity) {
  const auto dir = fs::temp_directory_path() / "settler-test-flow" / "settle-z";
  fs::remove_all(dir);
  const auto doc = json::parse(R"({
    "settler_scene": 1, "name": "settle-z",
    "domain": {"cells": [24, 24, 48]},
    "fluid": {"viscosity": 0.05},
    "boundaries": {"z_lo": "wall", "z_hi": "wall"},
    "gravity": [0, 0, -2e-4],
    "bodies": [{"name": "ball", "shape": {"kind": "sphere", "diameter": 6}, "density": 1.5,
                "position": [12, 12, 36]}],
    "run": {"steps": 300}, "output": {"trajectory_every": 10}
  })");
  run::RunOptions o;
  o.out = dir;
  o.progress = false;
  const auto r = run::run_scene(scene::scene_from_json(doc), o);
  ASSERT_EQ(r.status, run::RunStatus::done) << r.message;
  const auto j = read_json(dir / "result.json");
  ASSERT_TRUE(j["re_measured"].is_number()) << j.dump();
  EXPECT_GT(j["re_measured"].get<double>(), 0.1);  // falling along -z, not ~0
  EXPECT_GT(j["settling_speed"].get<double>(), 0.0);
  EXPECT_NEAR(j["re_measured"].get<double>(), j["settling_speed"].get<double>() * 6 / 0.05, 1e-9);
}
