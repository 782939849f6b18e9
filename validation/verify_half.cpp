// settler-verify-half: 16-bit population storage against float (issue 16), on the analytic
// cases: Poiseuille's error and order, the Taylor-Green decay rate, the mass of a closed box over
// 10^5 steps, and the Zick-Homsy drag of a sphere array at N = 16 and 32. MRT throughout (the
// presets' operator). Prints Markdown tables for docs/ACCURACY.md. Usage:
//   settler-verify-half [--quick]     (--quick: smaller sizes and 10^4 steps of the box)
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "body_cases.hpp"
#include "fluid_cases.hpp"

using namespace settler;
using namespace settler::validation;

namespace {

const lattice::Precision kPrecisions[] = {lattice::Precision::single, lattice::Precision::half};

CaseOptions mrt(lattice::Precision p) {
  CaseOptions o;
  o.kind = lattice::CollisionKind::mrt;
  o.precision = p;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<int> sizes = quick ? std::vector<int>{8, 16} : std::vector<int>{8, 16, 32, 64};

  fmt::print(
      "\n### Body-force Poiseuille (walls in x), MRT, tau = 0.8, u_max = 0.4/N\n\n"
      "Relative L2 error of the velocity.\n\n| precision | ");
  for (int n : sizes) fmt::print("N = {} | ", n);
  fmt::print("order |\n|---|");
  for (std::size_t i = 0; i <= sizes.size(); ++i) fmt::print("---|");
  fmt::print("\n");
  for (auto p : kPrecisions) {
    std::vector<ProfileError> runs;
    for (int n : sizes) runs.push_back(poiseuille_body_force(n, mrt(p)));
    fmt::print("| {} | ", name_of(p));
    for (const auto& r : runs) fmt::print("{:.3e} | ", r.l2);
    fmt::print("{:.2f} |\n", convergence_order(runs));
    std::fflush(stdout);
  }

  fmt::print(
      "\n### Taylor-Green vortex, MRT, tau = 0.8: decay rate against nu k^2\n\n"
      "| precision | N | measured | expected | relative error |\n|---|---|---|---|---|\n");
  for (auto p : kPrecisions)
    for (int n : quick ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64}) {
      const auto r = taylor_green(n, mrt(p));
      fmt::print("| {} | {} | {:.6e} | {:.6e} | {:.2e} |\n", name_of(p), n, r.measured_rate,
                 r.expected_rate, r.rel_error);
      std::fflush(stdout);
    }

  const int steps = quick ? 10000 : 100000;
  fmt::print(
      "\n### Mass in a closed lid-driven box, 16^3, MRT, tau = 0.55, {} steps\n\n"
      "| precision | initial | final | max drift | drift / initial sum abs f | final max speed "
      "|\n|---|---|---|---|---|---|\n",
      steps);
  for (auto p : kPrecisions) {
    auto o = mrt(p);
    o.tau = 0.55;
    const auto r = closed_box_mass(16, steps, o);
    fmt::print("| {} | {:.6e} | {:.6e} | {:.2e} | {:.2e} | {:.2e} |\n", name_of(p), r.initial,
               r.final, r.max_abs_drift, r.max_abs_drift / r.sum_abs_f, r.final_max_speed);
    std::fflush(stdout);
  }

  const double c = 0.125;
  fmt::print(
      "\n### Sphere array drag, c = {}, MRT, tau = 0.8, quadratic bounce-back (Zick & Homsy "
      "1982: K = {})\n\nK = F / (6 pi mu a U), one placement (centred); 'vs float' is the "
      "relative difference from the float run of the same N.\n\n"
      "| precision | N | K | error against Zick-Homsy | vs float |\n|---|---|---|---|---|\n",
      c, zick_homsy_simple_cubic(c));
  for (int n : quick ? std::vector<int>{16} : std::vector<int>{16, 32}) {
    double k_float = 0;
    for (auto p : kPrecisions) {
      const auto r = sphere_array_drag(n, c, coupling::Interpolation::quadratic, mrt(p));
      if (p == lattice::Precision::single) k_float = r.k;
      fmt::print("| {} | {} | {:.5f} | {:.2e} | {:+.2e} |\n", name_of(p), n, r.k, r.rel_error,
                 (r.k - k_float) / k_float);
      std::fflush(stdout);
    }
  }
  return 0;
}
