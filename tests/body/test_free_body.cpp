// A free sphere thrown through fluid at rest in a periodic box: fluid and body exchange momentum
// through the links, the cells the body covers and the cells refilled behind it. With the
// conventional momentum exchange the total is conserved to round-off; with the Galilean-invariant
// one (the paper's) the departure is measured and small; either way the sphere ends at the common
// velocity the momentum balance predicts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling/body_coupling.hpp"
#include "scene/simulation.hpp"

using namespace settler;
using body::Vec3;

namespace {

struct Run {
  double max_drift = 0;  // |P(t) - P(0)| / |P(0)|
  Vec3 final_velocity, common_velocity;
  std::size_t refilled = 0;
  bool healthy = true;
};

// The sphere as a scene run by scene::Simulation, the step a campaign runs: no force averaging
// and the cover impulses handed over at once, so that the momentum balance is step by step.
Run throw_sphere(coupling::MomentumExchange exchange, int steps, bool cover_impulses = true) {
  const int n = 16;
  scene::Scene sc;
  sc.shape = {n, n, n};
  sc.viscosity = lattice::viscosity_from_tau(0.6);
  sc.steps = steps;
  scene::BodySpec ball;
  ball.name = "ball";
  ball.shape = "sphere";
  ball.diameter = 5.0;
  ball.density = 3.0;
  ball.initial.position = Vec3(8.3, 7.6, 8.1);
  ball.initial.velocity = Vec3(0.05, 0.02, -0.01);
  ball.initial.angular_velocity = Vec3(0, 0, 0.002);
  sc.bodies.push_back(ball);
  auto& f = sc.fidelity;
  f.precision = lattice::Precision::double_;
  f.exchange = exchange;
  f.cover_impulses = cover_impulses ? coupling::CoverImpulses::on : coupling::CoverImpulses::off;
  f.impulse_relaxation = 1;
  f.force_averaging = false;
  scene::Simulation<double> sim(sc);
  auto& fluid = sim.fluid();
  auto& bodies = sim.bodies();
  auto total = [&] {
    Vec3 P = bodies[0].mass() * bodies[0].pose().velocity;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          if (!fluid.is_fluid(x, y, z)) continue;
          for (int q = 1; q < 19; ++q) {
            const auto& e = lattice::d3q19::kE[q];
            P += fluid.post_collision(x, y, z, q) * Vec3(e[0], e[1], e[2]);
          }
        }
    return P;
  };
  const Vec3 P0 = total();
  Run r;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    if (s % 20 == 0) r.max_drift = std::max(r.max_drift, (total() - P0).norm() / P0.norm());
  }
  r.final_velocity = bodies[0].pose().velocity;
  // All of the box moves together in the end: fluid mass n^3 (rho0 = 1) minus the body's volume.
  const double fluid_mass = double(n) * n * n - bodies[0].shape().volume();
  r.common_velocity = P0 / (bodies[0].mass() + fluid_mass);
  for (const auto& e : sim.loop().timings())
    if (e.name == "bounce_back+refill") r.refilled = e.report.at("refilled_cells");
  r.healthy = fluid.check_health().ok;
  return r;
}

}  // namespace

TEST(FreeBody, ConventionalExchangeConservesMomentumToRoundOff) {
  const auto r = throw_sphere(coupling::MomentumExchange::conventional, 1500);
  EXPECT_TRUE(r.healthy);
  EXPECT_GT(r.refilled, 100u);  // the sphere crossed cells
  EXPECT_LT(r.max_drift, 1e-12);
  std::printf("conventional: max momentum drift %.2e, %zu cells refilled\n", r.max_drift,
              r.refilled);
}

TEST(FreeBody, GalileanExchangeDepartsLittleAndBothReachTheCommonVelocity) {
  const auto g = throw_sphere(coupling::MomentumExchange::galilean, 6000);
  const auto c = throw_sphere(coupling::MomentumExchange::conventional, 6000);
  EXPECT_TRUE(g.healthy);
  EXPECT_LT(g.max_drift, 2e-2);  // measured 8.5e-3: the Galilean term has no fluid counterpart
  std::printf("galilean: max momentum drift %.2e\n", g.max_drift);
  // As settler runs it (scene::CoverImpulses::automatic): without the cover/uncover lumps.
  const auto n = throw_sphere(coupling::MomentumExchange::galilean, 6000, false);
  EXPECT_TRUE(n.healthy);
  std::printf("galilean without cover impulses: max momentum drift %.2e\n", n.max_drift);
  EXPECT_LT(n.max_drift, 2e-2);  // measured 6.5e-3: less than with the lumps
  for (const auto* r : {&g, &c, &n})
    EXPECT_LT((r->final_velocity - r->common_velocity).norm(), 0.05 * r->common_velocity.norm())
        << r->final_velocity.transpose() << " vs " << r->common_velocity.transpose();
}
