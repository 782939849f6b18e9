// Issue 21: the near-contact model hands over where the lattice stops resolving the gap, in
// cells. The law: nothing above the hand-off, the analytic increment below it, continuous at
// it. The references: Brenner's series against the lubrication asymptotes and the far field.
// And one real approach (a sphere of radius 8 driven into a wall): with the hand-off in cells
// the total force stays within 15 % of Brenner's at every gap; the paper's threshold in body
// sizes (1.2 cells here) adds its increment where the lattice still resolves the gap.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/interaction_law.hpp"
#include "near_contact.hpp"
#include "stokes_resistance.hpp"

using namespace settler;
using namespace settler::contact;
using namespace settler::validation;

TEST(StokesResistance, BrennerSeriesMeetsTheLubricationAsymptotesAndTheFarField) {
  for (double e : {1e-3, 1e-2}) {
    // Cox & Brenner (1967) for the wall; twice the gap for two spheres (the law's eq 2.16a/b).
    const double wall = 1 / e - 0.2 * std::log(e) - e * std::log(e) / 21 + 0.9713;
    const double pair = 1 / (2 * e) - 0.45 * std::log(e) - 3.0 / 56 * e * std::log(e) + 1.346;
    EXPECT_NEAR(brenner_lambda_wall(1 + e) / wall, 1, 2e-5) << e;
    EXPECT_NEAR(brenner_lambda_free(1 + e / 2) / pair, 1, 3e-5) << e;
  }
  // Method of reflections far away: 1 + 9/8 a/h (rigid), 1 + 3/4 a/h (free).
  EXPECT_NEAR(brenner_lambda_wall(100), 1 + 9.0 / 800, 2e-4);
  EXPECT_NEAR(brenner_lambda_free(100), 1 + 3.0 / 400, 2e-4);
  // Brenner's own table: lambda = 3.036 at alpha = 1 (h/a = cosh 1).
  EXPECT_NEAR(brenner_lambda_wall(std::cosh(1.0)), 3.036, 2e-3);
  EXPECT_THROW(brenner_lambda_wall(1.0), std::invalid_argument);
}

TEST(NearContactLaw, AHandOffInCellsActsBelowItsGapWhateverTheBodySize) {
  LawSettings law{paper_layers(Partner::wall)};
  law.viscosity = 0.1;
  law.handoff_cells = 0.5;
  for (double rc : {1.5, 4.0, 12.0}) {
    const double below = normal_force(Partner::wall, law, 0.49, -1e-3, rc, rc, 1).lubrication;
    const double above = normal_force(Partner::wall, law, 0.51, -1e-3, rc, rc, 1).lubrication;
    EXPECT_GT(below, 0) << rc;
    EXPECT_EQ(above, 0) << rc;
    // Continuous at the hand-off: the increment starts from zero.
    const double at = normal_force(Partner::wall, law, 0.5 - 1e-9, -1e-3, rc, rc, 1).lubrication;
    EXPECT_LT(at, 1e-7) << rc;
  }
  // The paper's threshold is a fraction of R_c: 0.15 R_c, 1.8 cells for R_c = 12.
  law.handoff_cells = 0;
  EXPECT_GT(normal_force(Partner::wall, law, 1.7, -1e-3, 12, 12, 1).lubrication, 0);
  EXPECT_EQ(normal_force(Partner::wall, law, 1.7, -1e-3, 1.5, 1.5, 1).lubrication, 0);
  law.handoff_cells = -1;
  EXPECT_THROW(law.validate(), std::invalid_argument);
}

TEST(NearContactFlow, ASphereDrivenIntoAWallMeetsBrennerWithTheHandOffInCells) {
  // tau 1, where the lattice's own near-wall force is right to about 0.75 cells; radius 8 in a
  // small box, whose factor is measured at gaps of 1.5-2 radii and divided out as the tables do.
  ApproachSetup s;
  s.kind = Approach::sphere_wall;
  s.size = 8;
  s.tau = 1;
  s.speed = 0.005;
  s.box = 8;
  s.start_gap = 2.25;
  s.handoff_cells = 0.5;
  const ApproachRun run = run_approach(s);
  const auto resolved = [&](const ApproachStep& st) {
    return st.resolved / exact_force(run, st.gap);
  };
  const double box = mean_over_cell(run, 1.75 * s.size, resolved);
  EXPECT_NEAR(box, 1, 0.2);
  double worst_cells = 0, worst_paper = 0;
  for (double g : {0.02, 0.05, 0.1, 0.2, 0.5, 1.0}) {
    const double gap = g * s.size;
    const auto total = [&](double h) {
      return mean_over_cell(run, gap, [&](const ApproachStep& st) {
        return (st.resolved / box + model_force(run, st.gap, h)) / exact_force(run, st.gap);
      });
    };
    worst_cells = std::max(worst_cells, std::abs(total(0.5) - 1));
    worst_paper = std::max(worst_paper, std::abs(total(0) - 1));
    // The run's own model recorded the law at its hand-off (the step's mean gap).
    const double recorded =
        mean_over_cell(run, gap, [&](const ApproachStep& st) { return st.lubrication; });
    const double offline = mean_over_cell(run, gap, [&](const ApproachStep& st) {
      return model_force(run, st.gap - 0.5 * s.speed, 0.5);
    });
    EXPECT_NEAR(recorded, offline, 0.02 * std::abs(offline) + 1e-12) << g;
  }
  std::printf(
      "sphere a = 8 into a wall, tau 1: box factor %.3f, worst |total/exact - 1| %.3f "
      "with the hand-off at 0.5 cells, %.3f with the paper's 0.15 a (1.2 cells)\n",
      box, worst_cells, worst_paper);
  EXPECT_LT(worst_cells, 0.15);
  EXPECT_GT(worst_paper, 0.2);  // the double count of issue 21
}
