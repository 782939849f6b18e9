// Hard corners of the coupling: a body too fast for the lattice is stopped with a message that
// says which knob to turn. A thin light disk (AR 0.1, 1.5 cells thick, rho_s/rho_f = 1.2) pushed
// through fluid at tau = 0.502 meets the added-mass instability of explicit coupling: without
// averaging the hydrodynamic force it runs away within ~90 steps, with averaging within ~1250;
// either way the loop stops it with its speed, never with NaN. With averaging it is bounded from
// tau = 0.51. A fast-spinning thin disk stays bounded.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "scene/effects.hpp"
#include "scene/simulation.hpp"

using namespace settler;
using body::Vec3;
using nlohmann::json;

namespace {

// A periodic box of n^3 cells at tau with one free body, as a scene document: the cases run
// the step a campaign runs (scene::Simulation), with every fidelity default but those given.
scene::Scene periodic_box(int n, double tau, const json& body, const json& fidelity,
                          const json& gravity = {0, 0, 0}) {
  return scene::scene_from_json({{"settler_scene", 1},
                                 {"domain", {{"cells", {n, n, n}}}},
                                 {"fluid", {{"viscosity", lattice::viscosity_from_tau(tau)}}},
                                 {"gravity", gravity},
                                 {"fidelity", fidelity},
                                 {"bodies", json::array({body})},
                                 {"run", {{"steps", 1}}}});
}

struct Outcome {
  double max_speed = 0, mass_drift = 0;
  bool healthy = true;
};

// A disk (AR 0.1, d_eq 8: 1.5 cells thick) free in a periodic box, given a push and a spin.
Outcome run_disk(double tau, const Vec3& v, const Vec3& w, int steps, bool average) {
  const body::Quat q(Eigen::AngleAxisd(0.5, Vec3::UnitX()));
  const json disk = {{"name", "disk"},
                     {"shape", {{"diameter", 15.05}, {"length", 1.505}}},
                     {"density", 1.2},
                     {"position", {16.1, 15.8, 16.3}},
                     {"orientation", {q.w(), q.x(), q.y(), q.z()}},
                     {"velocity", {v.x(), v.y(), v.z()}},
                     {"angular_velocity", {w.x(), w.y(), w.z()}}};
  scene::Simulation<double> sim(
      periodic_box(32, tau, disk, {{"precision", "double"}, {"force_averaging", average}}));
  auto& fluid = sim.fluid();
  const double m0 = fluid.total_mass();
  Outcome o;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    if (s % 50 == 49) {
      const auto h = fluid.check_health(0.3);
      o.healthy = o.healthy && h.ok && sim.bodies()[0].pose().velocity.allFinite();
      o.max_speed = std::max(o.max_speed, h.max_speed);
    }
  }
  o.mass_drift = std::abs(fluid.total_mass() - m0) / (32.0 * 32 * 32);
  return o;
}

}  // namespace

TEST(HardCases, BodyTooFastForTheLatticeIsStoppedWithAMessage) {
  const json sphere = {{"name", "ball"},
                       {"shape", {{"kind", "sphere"}, {"diameter", 4.0}}},
                       {"density", 1.5},
                       {"position", {8, 8, 8}}};
  scene::Simulation<double> sim(
      periodic_box(16, 0.8, sphere, {{"precision", "double"}}, {0, -0.5, 0}));  // absurd gravity
  try {
    for (int s = 0; s < 10; ++s) sim.step();
    ADD_FAILURE() << "a body at several cells per step was not stopped";
  } catch (const scene::BodyTooFast& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("body 0"), std::string::npos) << m;
    EXPECT_NE(m.find("cells per step"), std::string::npos) << m;
    EXPECT_NE(m.find("raise the resolution"), std::string::npos) << m;
  }
}

TEST(HardCases, LightThinDiskAtTauCloseToOneHalf) {
  const Vec3 push(0.02, -0.03, 0.01);
  EXPECT_THROW(run_disk(0.502, push, Vec3::Zero(), 400, false), scene::BodyTooFast);
  EXPECT_THROW(run_disk(0.502, push, Vec3::Zero(), 1500, true), scene::BodyTooFast);
  const auto o = run_disk(0.51, push, Vec3::Zero(), 1500, true);
  EXPECT_TRUE(o.healthy);
  EXPECT_LT(o.max_speed, 0.1);
  EXPECT_LT(o.mass_drift, 1e-12);  // the coupler's mass return (issue 21): 1e-19
}

TEST(HardCases, FastSpinningThinDiskStaysBounded) {
  // Rim speed 0.1 cells per step about a diameter, 1.5-cell-thick disk.
  const auto o = run_disk(0.6, Vec3::Zero(), Vec3(0.1 / 7.5, 0, 0), 1500, true);
  EXPECT_TRUE(o.healthy);
  EXPECT_LT(o.max_speed, 0.15);
  // Refilling as the rim sweeps cells takes and gives mass; the coupler's mass return (issue 21)
  // puts it back: 1e-20 per cell over these 1500 steps (2.3e-4 before it, when this bound was
  // set).
  EXPECT_LT(o.mass_drift, 1e-12);
}
