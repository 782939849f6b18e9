// settler-verify-bodies: the body coupling against published results. Prints Markdown tables
// (the source of docs/VALIDATION.md). Usage: settler-verify-bodies [--quick]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "body_cases.hpp"

using namespace settler;
using namespace settler::validation;

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<int> sizes =
      quick ? std::vector<int>{12, 16, 24} : std::vector<int>{8, 12, 16, 24, 32};
  const int placements = quick ? 2 : 6;
  const double c = 0.125;
  for (auto kind :
       {lattice::CollisionKind::trt, lattice::CollisionKind::mrt, lattice::CollisionKind::rr}) {
    CaseOptions o;
    o.kind = kind;
    const char* operator_name = kind == lattice::CollisionKind::trt   ? "TRT Lambda = 3/16"
                                : kind == lattice::CollisionKind::mrt ? "MRT d'Humieres rates"
                                                                      : "RR (bulk rate s_e 1.19)";
    fmt::print(
        "\n### Sphere array drag, c = {}, {}, tau = 0.8 (Zick & Homsy 1982: K = {})\n\n"
        "Error of K = F / (6 pi mu a U) over {} sub-cell placements of the sphere.\n\n",
        c, operator_name, zick_homsy_simple_cubic(c), placements);
    fmt::print("| bounce-back | ");
    for (int n : sizes) fmt::print("N = {} | ", n);
    fmt::print("order of the mean | seconds |\n|---|");
    for (std::size_t i = 0; i < sizes.size(); ++i) fmt::print("---|");
    fmt::print("---|---|\n");
    for (auto interp : {coupling::Interpolation::simple, coupling::Interpolation::linear,
                        coupling::Interpolation::quadratic}) {
      std::vector<AveragedDrag> runs;
      double seconds = 0, balance = 0;
      for (int n : sizes) {
        runs.push_back(averaged_sphere_array_drag(n, c, interp, o, placements));
        seconds += runs.back().seconds;
        if (const char* path = std::getenv("SETTLER_JSONL"))  // one line per run, see verify_fluid
          if (std::FILE* f = std::fopen(path, "a")) {
            std::fprintf(f,
                         "{\"case\": \"sphere array\", \"option\": \"%s/%s\", \"n\": %d, "
                         "\"error\": %.6e, \"seconds\": %.4f}\n",
                         name_of(kind).c_str(), name_of(interp).c_str(), n, runs.back().mean_error,
                         runs.back().seconds);
            std::fclose(f);
          }
        for (const auto& r : runs.back().runs) balance = std::max(balance, std::abs(r.balance - 1));
      }
      fmt::print("| {} | ", name_of(interp));
      for (const auto& r : runs) fmt::print("{:.2e} (max {:.1e}) | ", r.mean_error, r.max_error);
      fmt::print("{:.2f} | {:.1f} |\n", averaged_drag_order(runs), seconds);
      std::fflush(stdout);
      if (balance > 1e-6)
        fmt::print("(momentum exchange off the applied force by {:.1e})\n", balance);
    }
  }
  return 0;
}
