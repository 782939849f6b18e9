// settler-verify-fluid: convergence studies of the fluid engine against analytic solutions.
// Prints Markdown tables (the source of docs/VERIFICATION.md). Usage:
//   settler-verify-fluid [--quick]     (--quick: the sizes the tests use)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "fluid_cases.hpp"

using namespace settler;
using namespace settler::validation;

namespace {

std::vector<CaseOptions> all_options() {
  std::vector<CaseOptions> v;
  for (auto p : {lattice::Precision::double_, lattice::Precision::single})
    for (auto k : {lattice::CollisionKind::bgk, lattice::CollisionKind::trt,
                   lattice::CollisionKind::mrt, lattice::CollisionKind::rr}) {
      CaseOptions o;
      o.kind = k;
      o.precision = p;
      if (k == lattice::CollisionKind::trt) o.trt_magic = 0.25;  // 3/16 is exact, see below
      v.push_back(o);
    }
  return v;
}

// With SETTLER_JSONL set, every run is also appended there as one JSON line (for
// bench/accuracy-cost.sh: error against wall time per resolution).
void jsonl(const std::string& line) {
  if (const char* path = std::getenv("SETTLER_JSONL")) {
    if (std::FILE* f = std::fopen(path, "a")) {
      std::fprintf(f, "%s\n", line.c_str());
      std::fclose(f);
    }
  }
}

template <class F>
void study(const char* title, const std::vector<int>& sizes, F&& run) {
  fmt::print("\n### {}\n\n| operator | ", title);
  for (int n : sizes) fmt::print("N = {} | ", n);
  fmt::print("order | seconds |\n|---|");
  for (std::size_t i = 0; i < sizes.size(); ++i) fmt::print("---|");
  fmt::print("---|---|\n");
  for (const auto& o : all_options()) {
    std::vector<ProfileError> runs;
    double secs = 0;
    for (int n : sizes) {
      runs.push_back(run(n, o));
      secs += runs.back().seconds;
      jsonl(
          fmt::format("{{\"case\": \"{}\", \"option\": \"{}\", \"n\": {}, \"error\": {:.6e}, "
                      "\"seconds\": {:.4f}}}",
                      title, o.label(), n, runs.back().l2, runs.back().seconds));
    }
    fmt::print("| {} | ", o.label());
    for (const auto& r : runs) fmt::print("{:.3e} | ", r.l2);
    fmt::print("{:.2f} | {:.1f} |\n", convergence_order(runs), secs);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<int> sizes =
      quick ? std::vector<int>{8, 16, 32} : std::vector<int>{8, 16, 32, 64};
  fmt::print(
      "Relative L2 error of the velocity, tau = 0.8, diffusive scaling "
      "(u_max = 0.4/N); TRT with Lambda = 1/4.\n");
  study("Body-force Poiseuille (walls in x)", sizes, poiseuille_body_force);
  study("Inlet-driven channel (parabolic inlet, pressure outlet, length 2N)", sizes, channel_inlet);
  study("Couette (moving wall)", sizes, couette);

  fmt::print(
      "\n### TRT with Lambda = 3/16: Poiseuille is exact\n\n| precision | N | L2 "
      "|\n|---|---|---|\n");
  for (auto p : {lattice::Precision::double_, lattice::Precision::single})
    for (int n : {8, 32}) {
      CaseOptions o;
      o.kind = lattice::CollisionKind::trt;
      o.precision = p;
      fmt::print("| {} | {} | {:.2e} |\n", name_of(p), n, poiseuille_body_force(n, o).l2);
    }

  fmt::print(
      "\n### Taylor-Green vortex decay rate (expected nu k^2)\n\n"
      "| operator | N | measured | expected | relative error |\n|---|---|---|---|---|\n");
  for (auto o : all_options())
    for (int n : {16, 32, 64}) {
      const auto r = taylor_green(n, o);
      fmt::print("| {} | {} | {:.6e} | {:.6e} | {:.2e} |\n", o.label(), n, r.measured_rate,
                 r.expected_rate, r.rel_error);
    }

  // The dissipation of an operator at wave numbers the lattice barely resolves, near tau 1/2,
  // where a regularized operator is expected to add its own (hyper)viscosity: the measured decay
  // rate over nu k^2 (1 = only the physical viscosity) with k = 2 pi / N.
  fmt::print(
      "\n### Taylor-Green at tau 0.505 (nu 1/600), u0 0.02: decay rate over nu k^2 against "
      "the wavelength N\n\n| operator | N = 4 | N = 6 | N = 8 | N = 12 | N = 16 | N = 32 |\n"
      "|---|---|---|---|---|---|---|\n");
  for (auto o : all_options()) {
    o.tau = 0.505;
    fmt::print("| {} |", o.label());
    for (int n : {4, 6, 8, 12, 16, 32}) {
      const auto r = taylor_green(n, o, 0.02);
      fmt::print(" {:.3f} |", r.measured_rate / r.expected_rate);
    }
    fmt::print("\n");
    std::fflush(stdout);
  }

  fmt::print(
      "\n### Mass in a closed lid-driven box, 16^3, tau = 0.55, 10^4 steps\n\n"
      "| operator | initial | final | max drift | drift / initial sum abs f | final max speed |\n"
      "|---|---|---|---|---|---|\n");
  for (auto o : all_options()) {
    o.tau = 0.55;
    const auto r = closed_box_mass(16, 10000, o);
    fmt::print("| {} | {:.6e} | {:.6e} | {:.2e} | {:.2e} | {:.2e} |\n", o.label(), r.initial,
               r.final, r.max_abs_drift, r.max_abs_drift / r.sum_abs_f, r.final_max_speed);
  }
  return 0;
}
