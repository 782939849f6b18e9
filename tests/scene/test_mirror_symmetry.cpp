// A mirror-symmetric scene stays mirror-symmetric (issue 35). Two disks whose axes lie in the
// y-z plane, centred on the cell-centre plane x = nx/2 of an odd-width box with walls at x and z,
// the upper one sent down onto the lower. The mirror x -> nx - x maps each disk onto itself, so
// every body's x velocity and y, z spin must stay zero, and the fluid's velocity field mirrored,
// to round-off in double. The refill used to keep the first of two equally aligned mirror-image
// neighbours (the lower q), which broke the symmetry at the 1e-6 level where the gap between
// the disks left a refilled cell only such neighbours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scene/simulation.hpp"

using namespace settler;
using nlohmann::json;

namespace {

json disk(const std::string& name, double y, double vy, double pitch_deg, double density) {
  return {{"name", name},
          {"shape", {{"diameter", 10}, {"length", 2}}},
          {"density", density},
          {"position", {12.5, y, 12.5}},
          {"orientation", {{"axis", {1, 0, 0}}, {"angle_deg", pitch_deg}}},
          {"velocity", {0, vy, 0}},
          {"motion", "free"}};
}

// The lower disk lies flat (axis along y) or pitched by `lower_pitch`, the upper one stands on
// its rim (axis along z) or pitched by `upper_pitch` above it, and is sent down onto it with
// `speed`.
scene::Scene symmetric_pair(double upper_density, double speed, double lower_pitch = -90,
                            double upper_pitch = 0, double upper_y = 23.5,
                            json fidelity = json::object(), json contacts = json::object()) {
  return scene::scene_from_json(
      {{"settler_scene", 1},
       {"domain", {{"cells", {25, 48, 25}}}},
       {"fluid", {{"viscosity", 0.04}}},
       {"boundaries", {{"x_lo", "wall"}, {"x_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}}},
       {"gravity", {0, -1e-4, 0}},
       {"bodies", json::array({disk("leading", 16, 0, lower_pitch, 1.5),
                               disk("trailing", upper_y, -speed, upper_pitch, upper_density)})},
       {"fidelity", fidelity},
       {"contacts", contacts},
       {"run", {{"steps", 10}}}});
}

struct Asymmetry {
  double body = 0;   // largest |v_x|, |omega_y|, |omega_z| of the bodies
  double field = 0;  // largest |u(x) - M u(nx-1-x)| over the fluid cells
};

template <class T>
Asymmetry asymmetry_of(scene::Simulation<T>& sim) {
  Asymmetry a;
  for (const auto& b : sim.bodies()) {
    const auto& p = b.pose();
    a.body = std::max({a.body, std::abs(p.velocity.x()), std::abs(p.angular_velocity.y()),
                       std::abs(p.angular_velocity.z())});
  }
  auto& f = sim.fluid();
  const auto& s = f.shape();
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        const std::size_t i = f.cell_index(x, y, z), j = f.cell_index(s.nx - 1 - x, y, z);
        if (!f.is_fluid_index(i) || !f.is_fluid_index(j)) {
          if (f.is_fluid_index(i) != f.is_fluid_index(j)) a.field = 1;  // the solid cells differ
          continue;
        }
        const auto m = f.moments(i), n = f.moments(j);
        a.field = std::max({a.field, std::abs(m[0] - n[0]), std::abs(m[1] + n[1]),
                            std::abs(m[2] - n[2]), std::abs(m[3] - n[3])});
      }
  return a;
}

struct Case {
  const char* name;
  double upper_density, speed;
  int steps;
  bool touches;  // solid contact (else lubrication only, gap under a cell)
  double lower_pitch = -90, upper_pitch = 0, upper_y = 23.5;
  json fidelity = json::object();
  json contacts = json::object();
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class MirrorSymmetry : public ::testing::TestWithParam<Case> {};

// "near": the case that broke the symmetry before the fix (at step ~220: bodies 7e-9, field
// 6e-7, then solid cells that were no longer mirror images). "contact": a heavy upper disk lands
// on the lower one and rides it in solid contact. "tilted": the same with both disks pitched, as
// in the Y-configuration, the upper one's rim on the lower one's face: the contact normal is
// then off the lattice axes, and its search ended 1e-14 off the mirror plane (bodies 1e-15 by
// step ~100 before the contact geometry kept it in the plane).
template <class T>
void run_pair(const Case& c) {
  scene::Simulation<T> sim(symmetric_pair(c.upper_density, c.speed, c.lower_pitch, c.upper_pitch,
                                          c.upper_y, c.fidelity, c.contacts));
  ASSERT_NE(sim.contacts(), nullptr);
  double closest = 1e9, worst_body = 0, worst_field = 0;
  bool touched = false;
  for (int step = 1; step <= c.steps; ++step) {
    sim.step();
    for (const auto& r : sim.contacts()->records())
      if (r.a >= 0) closest = std::min(closest, r.gap), touched = touched || r.touching;
    if (step % 20 == 0) {
      const Asymmetry a = asymmetry_of(sim);
      worst_body = std::max(worst_body, a.body);
      worst_field = std::max(worst_field, a.field);
    }
  }
  EXPECT_LT(closest, 1.0);
  EXPECT_EQ(touched, c.touches) << "closest gap " << closest;
  EXPECT_LT(worst_body, 1e-16);   // (about 1e-20 with the fixes)
  EXPECT_LT(worst_field, 1e-15);  // (about 1e-18)
}

}  // namespace

TEST_P(MirrorSymmetry, APairThatComesCloseOrTouchesStaysSymmetricToRoundOff) {
  const Case c = GetParam();
  if (c.fidelity.value("precision", "double") == "float")
    run_pair<float>(c);
  else
    run_pair<double>(c);
}

// The tilted pair under another fidelity or contact law.
Case tilted(const char* name, json fidelity, json contacts = json::object()) {
  return Case{name, 10, 0.05, 600, true, -80, -30, 22.6, std::move(fidelity), std::move(contacts)};
}

INSTANTIATE_TEST_SUITE_P(
    Pairs, MirrorSymmetry,
    ::testing::Values(Case{"near", 1.5, 0.03, 400, false}, Case{"contact", 4, 0.05, 600, true},
                      tilted("tilted", json::object()),
                      tilted("tilted_trt", {{"collision", "trt"}}),
                      tilted("tilted_linear", {{"interpolation", "linear"}}),
                      tilted("tilted_bgk", {{"collision", "bgk"}}),
                      tilted("tilted_float", {{"precision", "float"}}),
                      tilted("tilted_trt_float", {{"collision", "trt"}, {"precision", "float"}}),
                      tilted("tilted_bgk_float", {{"collision", "bgk"}, {"precision", "float"}}),
                      tilted("tilted_rr", {{"collision", "rr"}}),
                      tilted("tilted_rr_float", {{"collision", "rr"}, {"precision", "float"}}),
                      // The rim sliding on the face under Coulomb friction (contact/friction).
                      tilted("tilted_friction", json::object(), {{"friction", 0.5}})),
    [](const auto& info) { return std::string(info.param.name); });

// The friction case above is not the frictionless one again: the tangential force acts.
TEST(MirrorSymmetry, FrictionChangesTheTiltedPairsSlide) {
  const auto run = [](double mu) {
    scene::Simulation<double> sim(
        symmetric_pair(10, 0.05, -80, -30, 22.6, json::object(), {{"friction", mu}}));
    for (int step = 0; step < 600; ++step) sim.step();
    return sim.bodies()[1].pose().angular_velocity.x();
  };
  const double dry = run(0), rough = run(0.5);
  EXPECT_GT(std::abs(rough - dry), 1e-3 * std::abs(dry)) << dry << " " << rough;
}
