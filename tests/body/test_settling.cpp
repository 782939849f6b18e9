// A free sphere released from rest settles through the periodic array under gravity and
// buoyancy, driven by the step a campaign runs (the sphere as a scene, run by scene::Simulation);
// its terminal drag is the fixed array's. Down to rho_s/rho_f = 1.05, the light-body limit of
// explicit coupling, with and without averaging the hydrodynamic force over two steps.
#include <gtest/gtest.h>

#include "body_cases.hpp"
#include "scene/effects.hpp"

using namespace settler;
using namespace settler::validation;

TEST(Settling, LightSphereReachesTheFixedArrayDrag) {
  for (bool average : {false, true}) {
    CaseOptions o;
    const auto r = settling_sphere(12, 0.125, 1.05, average, o);
    ASSERT_TRUE(r.healthy) << r.health;
    EXPECT_LT(r.terminal_velocity, 0.0);  // it falls
    EXPECT_LT(r.rel_difference, 0.01) << r.k_settling << " vs " << r.k_fixed;
    // The scene's own assembly (scene::Simulation), in the registry's order.
    EXPECT_EQ(r.effects,
              (std::vector<std::string>{"gravity_buoyancy", "bounce_back+refill", "periodic",
                                        "collide_stream", "integrate_bodies"}));
  }
}

TEST(Settling, ConventionalExchangeWithCoverImpulsesRelaxedOrNot) {
  // Ladd's exchange hands the body the momentum of the cells it covers and uncovers; spreading
  // those lumps over 16 steps gives the same momentum, only later: the terminal drag is the
  // fixed array's either way.
  for (int relaxation : {1, 16}) {
    CaseOptions o;
    o.conventional_exchange = true;
    o.impulse_relaxation = relaxation;
    const auto r = settling_sphere(12, 0.125, 1.05, true, o);
    ASSERT_TRUE(r.healthy) << r.health;
    EXPECT_LT(r.rel_difference, 0.01) << relaxation << ": " << r.k_settling << " vs " << r.k_fixed;
  }
}

TEST(Settling, ImpulseRelaxationBelowOneStepIsRefused) {
  lattice::FluidConfig cfg;
  cfg.shape = {8, 8, 8};
  lattice::FluidLattice<double> fluid(cfg);
  try {
    scene::make_bounce_back<double>(fluid, coupling::Interpolation::quadratic,
                                    coupling::MomentumExchange::galilean, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coupling.impulse_relaxation"), std::string::npos);
  }
}
