// Lubrication in a real flow: a disk driven at constant speed towards a wall or a fixed disk
// through fluid. The recorded lubrication force must be eq 2.15 at the geometric gap (averaged
// over the DEM sub-steps as the model integrates it), and the total normal force, resolved
// plus modelled, must not jump when the gap crosses eps0 and the model takes over.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "scene/simulation.hpp"

using namespace settler;
using namespace settler::contact;
using nlohmann::json;

namespace {

struct Approach {
  std::vector<double> gap, lubrication, total;  // per step: mid gap, F_L,z, hydro + F_L (z)
  std::vector<double> expected;                 // eq 2.15, sub-step averaged
  int first_in_range = -1;
};

// The scene: walls at z, periodic x and y, tau 0.8, the paper's contact model (hand-offs 0, so
// eps0 is its layer's; no squeeze film), run by scene::Simulation as a campaign is.
Approach drive(bool towards_wall) {
  const double v = -0.002, dc = 12, lc = 3, rc = 1.5;
  // The surface the disk approaches: the wall at z = 0 (half a cell below node 0, which sits
  // at z = 0.5) or the fixed disk's top face.
  const double target = towards_wall ? 0.0 : 8.0 + 0.5 * lc;
  const double gap0 = 2.0, z0 = target + gap0 + 0.5 * lc;
  const json shape = {{"diameter", dc}, {"length", lc}};
  json bodies = json::array();
  if (!towards_wall)
    bodies.push_back({{"name", "lower"},
                      {"shape", shape},
                      {"density", 1.2},
                      {"position", {15.7, 16.2, 8.0}},
                      {"motion", "fixed"}});
  bodies.push_back({{"name", "mover"},
                    {"shape", shape},
                    {"density", 1.2},
                    {"position", {15.7, 16.2, z0}},
                    {"velocity", {0, 0, v}},
                    {"motion", "prescribed"}});
  scene::Simulation<double> sim(scene::scene_from_json(
      {{"settler_scene", 1},
       {"domain", {{"cells", {32, 32, towards_wall ? 20 : 28}}}},
       {"fluid", {{"viscosity", lattice::viscosity_from_tau(0.8)}}},
       {"boundaries", {{"z_lo", "wall"}, {"z_hi", "wall"}}},
       {"fidelity", {{"precision", "double"}, {"force_averaging", false}}},
       {"contacts", {{"handoff_body", 0}, {"handoff_wall", 0}, {"handoff_face", 0}}},
       {"bodies", bodies},
       {"run", {{"steps", 1}}}}));
  auto& fluid = sim.fluid();
  if (!sim.contacts()) throw std::logic_error("the scene built no contact model");
  const ContactModel& model = *sim.contacts();
  const ContactSettings& cs = model.settings();
  const Partner partner = towards_wall ? Partner::wall : Partner::body;
  const LawSettings& law = towards_wall ? cs.wall : cs.pair;
  const double r_star = towards_wall ? rc : 0.5 * rc;
  const int mover = int(sim.bodies().size()) - 1;
  Approach a;
  const int steps = int(gap0 / -v) - 5;  // stop just short of solid contact
  for (int s = 0; s < steps; ++s) {
    sim.step();
    double lub = 0;
    for (const auto& r : model.records())
      if (r.b == mover) lub += r.lubrication.z();
    // What the model should have applied: eq 2.15 at each sub-step's exact gap, trapezoid mean.
    double expected = 0;
    const int n = model.last_substeps();
    for (int k = 0; k <= n && n > 0; ++k) {
      const double gap = gap0 + v * (s + double(k) / n);
      const double w = (k == 0 || k == n ? 0.5 : 1.0) / n;
      expected += w * normal_force(partner, law, gap, v, rc, r_star, 1.0).lubrication;
    }
    if (a.first_in_range < 0 && lub != 0) a.first_in_range = s;
    a.gap.push_back(gap0 + v * (s + 0.5));
    a.lubrication.push_back(lub);
    a.expected.push_back(expected);
    a.total.push_back(sim.loop().world().hydro[mover].force.z() + lub);
  }
  EXPECT_TRUE(fluid.check_health().ok);
  return a;
}

void check(const Approach& a, double eps0_gap, const char* what) {
  ASSERT_GT(a.first_in_range, 0) << what;
  // The model acts from eps0 on, not before.
  EXPECT_LT(a.gap[a.first_in_range], eps0_gap) << what;
  EXPECT_GT(a.gap[a.first_in_range - 1], eps0_gap - 0.002) << what;
  double worst = 0;
  for (std::size_t s = 0; s < a.gap.size(); ++s)
    worst = std::max(worst, std::abs(a.lubrication[s] - a.expected[s]) /
                                std::max(std::abs(a.expected[s]), 1e-12));
  EXPECT_LT(worst, 1e-9) << what << ": recorded F_L against eq 2.15";
  // Hand-over: the change of the total force across eps0 is no bigger than its changes over
  // the 40 steps before (the resolved force steps as the face passes lattice planes).
  double before = 0;
  for (int s = a.first_in_range - 40; s < a.first_in_range - 1; ++s)
    before = std::max(before, std::abs(a.total[s + 1] - a.total[s]));
  const double jump = std::abs(a.total[a.first_in_range] - a.total[a.first_in_range - 1]);
  EXPECT_LE(jump, 1.5 * before) << what;
  // And the model resists the approach, more and more as the gap closes.
  EXPECT_GT(a.lubrication.back(), a.lubrication[a.first_in_range + 5]) << what;
  EXPECT_GT(a.lubrication.back(), 0) << what;
  std::printf(
      "%s: F_L from gap %.3f, jump across eps0 %.2e (steps before up to %.2e), "
      "F_L at gap %.3f: %.3e, resolved %.3e\n",
      what, a.gap[a.first_in_range], jump, before, a.gap.back(), a.lubrication.back(),
      a.total.back() - a.lubrication.back());
}

}  // namespace

TEST(LubricationFlow, DiskTowardsAWallFollowsEquationTwoFifteen) {
  check(drive(true), 0.15 * 1.5, "disk-wall");
}

TEST(LubricationFlow, DiskTowardsAFixedDiskFollowsEquationTwoFifteen) {
  check(drive(false), 0.125 * 1.5, "disk-disk");
}
