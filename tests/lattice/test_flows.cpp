// Analytic flows with every collision operator in both precisions: measured convergence order
// of Poiseuille (body force and inlet-driven), exact Couette, Taylor-Green decay rate, and mass
// conservation in a closed box.
#include <gtest/gtest.h>

#include "fluid_cases.hpp"

using namespace settler;
using namespace settler::validation;

class Flows
    : public ::testing::TestWithParam<std::tuple<lattice::CollisionKind, lattice::Precision>> {
 protected:
  CaseOptions options() const {
    CaseOptions o;
    o.kind = std::get<0>(GetParam());
    o.precision = std::get<1>(GetParam());
    if (o.kind == lattice::CollisionKind::trt) o.trt_magic = 0.25;  // 3/16 would be exact
    return o;
  }
  bool single() const { return std::get<1>(GetParam()) == lattice::Precision::single; }
};

TEST_P(Flows, BodyForcePoiseuilleConvergesAtSecondOrder) {
  std::vector<ProfileError> runs;
  for (int n : {8, 16, 32}) runs.push_back(poiseuille_body_force(n, options()));
  EXPECT_GE(convergence_order(runs), 1.8);
  EXPECT_LT(runs.back().l2, 2e-3);
}

TEST_P(Flows, InletDrivenChannelConvergesAtSecondOrder) {
  std::vector<ProfileError> runs;
  for (int n : {8, 16, 32}) runs.push_back(channel_inlet(n, options()));
  EXPECT_GE(convergence_order(runs), 1.8);
  EXPECT_LT(runs.back().l2, 1e-3);
}

TEST_P(Flows, CouetteIsExactToRoundOff) {
  const auto r = couette(16, options());
  // rr alone is not exact: its rebuilt third moment (a1_xxz = 2 u_x A_xz, O(u Du)) is not the
  // one BGK's own populations carry, which costs 5e-9 here.
  const bool rr = options().kind == lattice::CollisionKind::rr;
  EXPECT_LT(r.l2, single() ? 2e-5 : (rr ? 1e-8 : 1e-10));
}

TEST_P(Flows, TaylorGreenDecaysAtNuKSquared) {
  const auto r = taylor_green(32, options());
  EXPECT_LT(r.rel_error, 0.01) << r.measured_rate << " vs " << r.expected_rate;
}

TEST_P(Flows, ClosedBoxConservesMassOverTenThousandSteps) {
  auto o = options();
  o.tau = 0.55;
  const auto r = closed_box_mass(12, 10000, o);
  EXPECT_GT(r.final_max_speed, 1e-3);  // the flow is still alive
  // Round-off: double ~1e-16, float ~1e-7 of the population scale, accumulated over steps.
  EXPECT_LT(r.max_abs_drift / r.sum_abs_f, single() ? 1e-5 : 1e-13);
}

INSTANTIATE_TEST_SUITE_P(
    AllOperatorsBothPrecisions, Flows,
    ::testing::Combine(::testing::Values(lattice::CollisionKind::bgk, lattice::CollisionKind::trt,
                                         lattice::CollisionKind::mrt, lattice::CollisionKind::rr),
                       ::testing::Values(lattice::Precision::double_, lattice::Precision::single)),
    [](const auto& info) {
      return name_of(std::get<0>(info.param)) + "_" + name_of(std::get<1>(info.param));
    });

TEST(Flows, TrtWithMagicThreeSixteenthsIsExactForPoiseuille) {
  CaseOptions o;
  o.kind = lattice::CollisionKind::trt;
  EXPECT_LT(poiseuille_body_force(8, o).l2, 1e-10);
  EXPECT_LT(poiseuille_body_force(16, o).l2, 1e-10);
}
