// settler-verify-refine: the two-level lattice against analytic flows (docs/VERIFICATION.md,
// "Refinement"). Prints one table per case; sizes are coarse cells across.
//   settler-verify-refine [quick|full] [TAU] [plain|linear|shifted|shifted_eq] [COLLISION]
//   settler-verify-refine cost N      what a coarse step of an N^3 box costs, levels apart
//   settler-verify-refine wall [quick] [TAU]   the box against a wall: channel and mass
//   settler-verify-refine bodies [sphere|disk|wall] [D] [STEPS] [CSV]   refined against uniform
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "refine_cases.hpp"
#include "refined_bodies.hpp"

using namespace settler;
using namespace settler::validation;

namespace {

void profile_table(const char* title, RefinedProfileError (*run)(int, const RefineOptions&),
                   const std::vector<int>& sizes, const RefineOptions& o) {
  fmt::print("\n{} ({}, {} coupling, tau_c {})\n\n", title, o.label(), name_of(o.coupling), o.tau);
  fmt::print("| N | L2 refined | L2 uniform | Linf | Linf at the interface | steps |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  std::vector<RefinedProfileError> runs;
  for (int n : sizes) {
    const auto r = run(n, o);
    runs.push_back(r);
    fmt::print("| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {} |\n", n, r.l2, r.uniform_l2, r.linf,
               r.interface_linf, r.steps);
    std::fflush(stdout);
  }
  fmt::print("\norder (L2, least squares): {:.2f}\n", convergence_order(runs));
}

}  // namespace

// What a coarse step costs with a fine box of half the width in the middle (float, MRT, one
// thread): the two levels' sweeps and the coupling apart, against the coarse lattice alone.
void cost(int n) {
  lattice::FluidConfig c;
  c.shape = {n, n, n};
  c.collision.tau = 0.52;
  const int lo = n / 4, hi = 3 * n / 4;
  refine::TwoLevelLattice<float> two(c, refine::RefinedBox{{lo, lo, lo}, {hi, hi, hi}});
  lattice::FluidLattice<float> uniform(c);
  const auto swirl = [&](double x, double y, double z) {
    const double k = 2 * M_PI / n;
    return std::array<double, 4>{0, 0.02 * std::sin(k * x) * std::cos(k * y),
                                 -0.02 * std::cos(k * x) * std::sin(k * y), 0.01 * std::sin(k * z)};
  };
  two.initialize(swirl);
  uniform.initialize([&](int x, int y, int z) { return swirl(x + 0.5, y + 0.5, z + 0.5); });
  const auto time = [](auto&& f, int reps) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
               .count() /
           reps;
  };
  const int reps = 20;
  for (int r = 0; r < 2; ++r) two.step(), uniform.step();  // warm
  const double t_two = time([&] { two.step(); }, reps);
  // A move of the box by one coarse cell, there and back.
  int dir = 1;
  const double t_move = time(
      [&] {
        two.move_box(0, dir);
        dir = -dir;
      },
      4);

  const double t_uniform = time([&] { uniform.step(); }, reps);
  const double t_coarse = time([&] { two.coarse().step(); }, reps);
  const double t_fine = time([&] { two.fine().step(); }, reps);
  const auto cells = [](const lattice::GridShape& g) { return double(g.cells()); };
  fmt::print("coarse {}^3, fine box {}^3 (fine lattice {}^3 with its shell), float, MRT\n", n,
             hi - lo, two.fine().shape().nx);
  fmt::print("| what | ms per coarse step |\n|---|---|\n");
  fmt::print("| the two levels, coupled | {:.2f} |\n", t_two);
  fmt::print("| of which the coarse sweep | {:.2f} |\n| of which two fine sweeps | {:.2f} |\n",
             t_coarse, 2 * t_fine);
  fmt::print("| of which the coupling | {:.2f} |\n", t_two - t_coarse - 2 * t_fine);
  fmt::print("| the coarse lattice alone | {:.2f} |\n", t_uniform);
  fmt::print("| a move of the box by one coarse cell | {:.2f} |\n", t_move);
  fmt::print(
      "cells: coarse {:.0f}, fine {:.0f}; a uniform lattice at the fine resolution would "
      "have {:.0f} and take 2 steps per coarse step\n",
      cells(two.coarse().shape()), cells(two.fine().shape()), 8 * cells(c.shape));
}

// A body falling on a uniform lattice at its resolution and refined: the table of
// docs/VERIFICATION.md ("Refinement", bodies) and, with a path, the force series as CSV.
void bodies(const std::string& kind, int d, int steps, const char* csv) {
  CaseOptions o;
  o.tau = 0.6;
  o.precision = lattice::Precision::single;
  const auto s = kind == "disk"   ? falling_disk_scene(d, steps, o)
                 : kind == "wall" ? sphere_beside_wall_scene(d, steps, o)
                                  : falling_sphere_scene(d, steps, o);
  const auto r = refined_fall(s);
  fmt::print("{} d {} ({}x{}x{} cells at the bodies), {} steps, float, MRT, tau 0.6\n", kind, d,
             s.shape.nx, s.shape.ny, s.shape.nz, steps);
  for (const auto* run : {&r.uniform, &r.refined})
    if (!run->health.empty())
      fmt::print("  {}: {}\n", run == &r.uniform ? "uniform" : "refined", run->health);
  fmt::print(
      "| run | fall speed | drag | fallen (cells) | box moves | s |\n|---|---|---|---|---|---|\n");
  fmt::print("| uniform | {:.6f} | {:.6e} | {:.1f} | - | {:.1f} |\n", r.speed_uniform,
             r.drag_uniform, r.uniform.travelled, r.uniform.seconds);
  fmt::print("| refined | {:.6f} | {:.6e} | {:.1f} | {} | {:.1f} |\n", r.speed_refined,
             r.drag_refined, r.refined.travelled, r.refined.moves.size(), r.refined.seconds);
  fmt::print(
      "speed {:.3f} %, drag {:.3f} % off the uniform run; the force's largest step change "
      "at a move {:.3e}, elsewhere {:.3e} (the uniform run's: {:.3e})\n",
      100 * r.rel_speed, 100 * r.rel_drag, r.jump_at_moves, r.ripple, r.uniform_ripple);
  if (!csv) return;
  std::FILE* f = std::fopen(csv, "w");
  if (!f) throw std::runtime_error(fmt::format("cannot write {}", csv));
  std::fprintf(f, "step,force_uniform,force_refined,moved\n");
  for (std::size_t k = 0; k < r.refined.force.size() && k < r.uniform.force.size(); ++k)
    std::fprintf(f, "%zu,%.9e,%.9e,%d\n", k, r.uniform.force[k], r.refined.force[k],
                 std::binary_search(r.refined.moves.begin(), r.refined.moves.end(), k) ? 1 : 0);
  std::fclose(f);
}

// 17 digits of a few results: to hold a rewrite of the coupling to the same arithmetic.
void digits() {
  for (auto kind : {lattice::CollisionKind::mrt, lattice::CollisionKind::trt}) {
    RefineOptions o;
    o.kind = kind;
    o.tau = 0.6;
    const auto still = refined_taylor_green(16, o);
    o.move_every = 7;
    const auto moving = refined_taylor_green(16, o);
    const auto mass = refined_closed_box_mass(8, 200, o);
    fmt::print("{} {:.17e} {:.17e} {:.17e}\n", name_of(kind), still.measured_rate,
               moving.measured_rate, mass.final);
  }
}

void decay_table(const char* title, RefineOptions o, bool quick) {
  fmt::print("{}\n\n| N | measured rate | nu k^2 | relative error |\n|---|---|---|---|\n", title);
  for (int n : quick ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64}) {
    const auto r = refined_taylor_green(n, o);
    fmt::print("| {} | {:.5e} | {:.5e} | {:.2e} |\n", n, r.measured_rate, r.expected_rate,
               r.rel_error);
    std::fflush(stdout);
  }
}

// The box resized (TwoLevelLattice::resize_box): a cell more on both sides and back.
void resize_tables(bool quick, RefineOptions o) {
  o.move_every = 10;
  o.resize = true;
  decay_table(
      "\nTaylor-Green, the box growing by a cell on both sides and shrinking back every 10 coarse "
      "steps (x, y, then back)",
      o, quick);
  RefineOptions m = o;
  m.kind = lattice::CollisionKind::trt;
  m.move_every = 50;
  const std::vector<int> sizes = quick ? std::vector<int>{16} : std::vector<int>{16, 32};
  m.move_axis = 2;
  profile_table(
      "Couette, the box growing by a cell across the shear on both sides and back every "
      "50 steps",
      refined_couette, sizes, m);
  m.move_axis = 0;
  profile_table(
      "Poiseuille, the box growing by a cell across the shear on both sides and back "
      "every 50 steps",
      refined_poiseuille, sizes, m);
}

// docs/VERIFICATION.md, "The box at a wall": the channel with the box against its wall, the
// closed box's mass with the box against one, two and three walls and moving to and from one.
void wall_tables(bool quick, double tau) {
  RefineOptions o;
  o.kind = lattice::CollisionKind::trt;
  o.tau = tau;
  const std::vector<int> sizes = quick ? std::vector<int>{8, 16} : std::vector<int>{8, 16, 32};
  profile_table("Poiseuille, the box in the middle half", refined_poiseuille, sizes, o);
  o.wall_gap = 0;
  profile_table("Poiseuille, the box from the x_lo wall to the middle", refined_poiseuille, sizes,
                o);
  o.wall_gap = 2;
  profile_table("Poiseuille, the box from 2 cells off the wall to the middle", refined_poiseuille,
                sizes, o);
  RefineOptions m;
  m.tau = tau;
  fmt::print("\nMass in the closed box (12^3, a moving lid, MRT, double), 600 coarse steps\n\n");
  fmt::print("| box | largest drift / sum of abs(delta rho) |\n|---|---|\n");
  const struct {
    const char* what;
    refine::RefinedBox box;
    int axis;
    bool resize;
  } cases[] = {
      {"against x_lo", {{0, 3, 2}, {6, 9, 7}}, -1, false},
      {"against x_lo and z_lo (an edge)", {{0, 3, 0}, {6, 9, 7}}, -1, false},
      {"in the corner of x_lo, y_lo and z_lo", {{0, 0, 0}, {5, 5, 5}}, -1, false},
      {"to x_lo and back every 7 steps (lo 0, 2, 0, ...)", {{0, 3, 3}, {5, 8, 8}}, 0, false},
      {"against x_lo, growing and shrinking along y every 7 steps",
       {{0, 3, 3}, {5, 8, 8}},
       1,
       true}};
  for (const auto& c : cases) {
    m.box = c.box;
    m.move_axis = c.axis;
    m.move_every = c.axis >= 0 ? 7 : 0;
    m.resize = c.resize;
    const auto r = refined_closed_box_mass(12, 600, m);
    fmt::print("| {} | {:.2e} |\n", c.what, r.max_abs_drift / std::max(1.0, r.sum_abs_f));
    std::fflush(stdout);
  }
}

// The tables of docs/VERIFICATION.md, "Refinement".
void tables(bool quick, double tau, refine::Coupling coupling,
            const std::vector<lattice::CollisionKind>& kinds) {
  const std::vector<int> sizes = quick ? std::vector<int>{8, 16} : std::vector<int>{8, 16, 32};
  for (auto kind : kinds) {
    RefineOptions o;
    o.kind = kind;
    o.tau = tau;
    o.coupling = coupling;
    profile_table("Poiseuille across the interface", refined_poiseuille, sizes, o);
    profile_table("Couette across the interface", refined_couette, sizes, o);
  }
  RefineOptions o;
  o.tau = tau;
  o.coupling = coupling;
  decay_table(fmt::format("\nTaylor-Green decay, the fine box over the middle ({}, tau_c {})",
                          o.label(), o.tau)
                  .c_str(),
              o, quick);
  o.move_every = 10;
  decay_table("\nThe same, the box moving one cell every 10 coarse steps (+x, +y, -x, -y)", o,
              quick);
  o.move_every = 0;
  RefineOptions m = o;
  m.kind = lattice::CollisionKind::trt;
  m.move_every = 50;
  m.move_axis = 2;
  const std::vector<int> moving_sizes = quick ? std::vector<int>{16} : std::vector<int>{16, 32};
  profile_table("Couette, the box moving one cell across the shear and back every 50 steps",
                refined_couette, moving_sizes, m);
  m.move_axis = 0;
  profile_table("Poiseuille, the box moving one cell across the shear and back every 50 steps",
                refined_poiseuille, moving_sizes, m);
  resize_tables(quick, o);
  const int steps = 10000;
  const auto mass = refined_closed_box_mass(16, steps, o);
  fmt::print(
      "\nMass in a closed box (16^3, fine box 8^3 in the middle, {} steps): drift {:.2e} "
      "of sum |drho| {:.3e}; max speed at the end {:.3e}\n",
      steps, mass.max_abs_drift, mass.sum_abs_f, mass.final_max_speed);
}

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "resize") {
    RefineOptions o;
    o.tau = argc > 2 ? std::stod(argv[2]) : 0.6;
    resize_tables(argc > 3 && std::string(argv[3]) == "quick", o);
    return 0;
  }
  if (mode == "bodies") {
    bodies(argc > 2 ? argv[2] : "sphere", argc > 3 ? std::stoi(argv[3]) : 8,
           argc > 4 ? std::stoi(argv[4]) : 3000, argc > 5 ? argv[5] : nullptr);
    return 0;
  }
  if (mode == "wall")
    return wall_tables(argc > 2 && std::string(argv[2]) == "quick",
                       argc > 3 ? std::stod(argv[3]) : 0.6),
           0;
  if (mode == "digits") return digits(), 0;
  if (mode == "cost" && argc > 2) return cost(std::stoi(argv[2])), 0;
  const auto coupling =
      argc > 3 ? enum_from_name<refine::Coupling>(argv[3], "coupling") : refine::Coupling::shifted;
  std::vector<lattice::CollisionKind> kinds{
      lattice::CollisionKind::mrt, lattice::CollisionKind::trt, lattice::CollisionKind::bgk,
      lattice::CollisionKind::rr};
  if (argc > 4) kinds = {enum_from_name<lattice::CollisionKind>(argv[4], "collision")};
  tables(mode == "quick", argc > 2 ? std::stod(argv[2]) : 0.6, coupling, kinds);
}
