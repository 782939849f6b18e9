// settler-settle-disk: a single disk released in the paper's domain (section 3, Appendix A1),
// printing its fall as a table (height, lateral drift, vertical velocity, Re on d_c, pitch) and,
// at the end, its terminal drag against Clift et al. (Appendix A2).
//
// Either give the fluid directly (--nu, --g) or ask for a Reynolds number (--re): the viscosity
// then follows from a speed budget (--u) and gravity from the Clift drag at that Re, so the disk
// should fall at about --u if the correlation holds. Examples:
//   settler-settle-disk --deq 8 --nu 0.01 --g 2e-3 --steps 8000        (steady, broadside)
//   settler-settle-disk --deq 8 --re 250 --u 0.06 --tank-bottom        (periodic, C_D at the end)
//
// --tank-bottom balances the disk's buoyant weight by a uniform upward force on the fluid, as
// the bottom of a deep tank would through its pressure gradient; without it the periodic column
// of fluid is dragged down and slowly accelerates (the paper's set-up, section 3).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include "analysis/signal.hpp"
#include "body/drag_correlation.hpp"
#include "paper_setup.hpp"

#include "scene/refinement.hpp"
#include "scene/simulation.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
using body::Vec3;

namespace {

struct Options {
  double deq = 8, nu = 0.01, g = 2e-3, ar = 0.1, theta0 = 60, rho = 1.2, re = 0, u = 0.04;
  double average = 0.4;
  int steps = 8000, every = 1000;
  int relaxation = scene::Fidelity{}.impulse_relaxation;  // the campaigns' 16
  bool tank_bottom = false, double_precision = false, no_average = false, conventional = false;
  std::string cover = "auto";
  std::string collision = "mrt", interpolation = "quadratic";
  std::string precision = "float";
  std::string refill = "neighbour";
  double bulk_rate = scene::Fidelity{}.bulk_rate;
  // A fine box that follows the disk (fidelity.refinement): --deq is then the d_eq at the disk.
  int refine_levels = 1;
  double refine_margin = scene::Refinement{}.margin;
};

template <class T>
int run(Options o) {
  auto& [deq, nu, g, ar, theta0, rho, re, u, average, steps, every, relaxation, tank_bottom,
         double_precision, no_average, conventional, cover, collision, interpolation, precision,
         refill, bulk_rate, refine_levels, refine_margin] = o;
  (void)double_precision;
  try {
    const double dc = deq * std::cbrt(2.0 / (3.0 * ar)), lc = ar * dc;
    const double volume = std::numbers::pi / 6 * deq * deq * deq;
    if (re > 0) {
      const auto choice = validation::fluid_for_reynolds(re, u, dc, deq, rho);
      nu = choice.nu;
      g = choice.g;
    }
    const auto shape = scene::paper_shape(deq);
    if (steps <= 0) steps = int(std::lround(2 * shape.ny / (re > 0 ? u : 0.04)));
    const double weight = (rho - 1) * volume * g;
    // The disk's fall as a scene, run by scene::Simulation: the step a campaign runs, with the
    // fidelity knobs this program offers and every other one at the scene's default. With the
    // box's walls the scene gets the contact model, which acts only once the disk comes within
    // its reach of a wall (the program's own loop had none; at Re_dc 100 the fall is the same
    // row by row).
    scene::Scene sc = validation::paper_scene(deq, nu, steps);
    sc.gravity = Vec3(0, -g, 0);
    sc.tank_bottom = tank_bottom;
    sc.bodies.push_back(validation::paper_disk(sc, "disk", dc, lc, rho, 6.27 * deq, theta0));
    auto& f = sc.fidelity;
    f.collision = enum_from_name<lattice::CollisionKind>(collision, "collision");
    f.precision = enum_from_name<lattice::Precision>(precision, "precision");
    f.interpolation = enum_from_name<coupling::Interpolation>(interpolation, "interpolation");
    f.exchange = conventional ? coupling::MomentumExchange::conventional
                              : coupling::MomentumExchange::galilean;
    f.impulse_relaxation = relaxation;
    f.cover_impulses = enum_from_name<scene::CoverImpulses>(cover, "cover_impulses");
    f.refill = enum_from_name<coupling::Refill>(refill, "refill");
    f.bulk_rate = bulk_rate;
    f.force_averaging = !no_average;
    f.refinement.levels = refine_levels;
    f.refinement.margin = refine_margin;
    f.refinement.wake = 2 * refine_margin;  // as the two-disk builder's --refine-margin
    scene::Simulation<T> sim(sc);
    auto& fluid = sim.fluid();
    const auto& cfg = fluid.config();
    auto& bodies = sim.bodies();
    const body::Pose p = sc.bodies[0].initial;
    std::printf(
        "grid %d x %d x %d, nu %.5f, tau %.4f, g %.3e, d_c %.2f, l_c %.2f, %s, %s%s, relaxation "
        "%d, cover impulses %s%s%s\n  effects: %s\n\n",
        cfg.shape.nx, cfg.shape.ny, cfg.shape.nz, nu, cfg.collision.tau, g, dc, lc,
        precision.c_str(), collision.c_str(), tank_bottom ? ", tank bottom" : "", relaxation,
        cover.c_str(), no_average ? ", no force averaging" : "",
        conventional ? ", conventional exchange" : "",
        fmt::format("{}", fmt::join(sim.active_effects(), ", ")).c_str());
    std::printf(
        "| step | y | z - z0 | x - x0 | u_y | Re (d_c) | theta (deg) |\n"
        "|---|---|---|---|---|---|---|\n");
    const int first_averaged = steps - int(std::lround(average * steps));
    double sum_uy = 0, sum_uy2 = 0, min_uy = 1e300, max_uy = -1e300;
    int n_avg = 0;
    std::vector<double> fall_speed;  // over the averaged window, for its whole-cycle mean
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 1; s <= steps; ++s) {
      sim.step();
      const auto& q = bodies[0].pose();
      if (s > first_averaged) {
        const double uy = -q.velocity.y();
        sum_uy += uy;
        sum_uy2 += uy * uy;
        min_uy = std::min(min_uy, uy);
        max_uy = std::max(max_uy, uy);
        fall_speed.push_back(uy);
        ++n_avg;
      }
      if (s % every) continue;
      const auto h = fluid.check_health(0.3);
      if (!h.ok)
        throw std::runtime_error("diverged at step " + std::to_string(s) + ": " + h.message());
      std::printf("| %d | %.1f | %+.2f | %+.2f | %.4f | %.1f | %+.1f |\n", s, q.position.y(),
                  q.position.z() - p.position.z(), q.position.x() - p.position.x(), q.velocity.y(),
                  -q.velocity.y() * dc / nu, validation::pitch_degrees(bodies[0]));
      std::fflush(stdout);
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Every level's cell updates (a refined run's coarse level steps once per two fine steps).
    const double updates = scene::cell_updates_per_step(sc);
    std::printf("\n%d steps in %.0f s (%.0f MLUPS including the coupling)\n", steps, secs,
                double(steps) * updates / secs * 1e-6);
    // Terminal state: the weight is the mean drag once the fall is steady or periodic.
    const double ut = sum_uy / n_avg;
    const double spread = std::sqrt(std::max(0.0, sum_uy2 / n_avg - ut * ut)) / ut;
    const double re_measured = ut * dc / nu;
    const double cd = weight / (0.5 * ut * ut * 0.25 * std::numbers::pi * dc * dc);
    const double cd_clift = body::clift_disk_drag(re_measured);
    // A fluttering disk's speed swings by 10-20 % at Re_dc 250: the window's plain mean depends
    // on where in a cycle it ends, so C_D is also taken over its whole cycles, with the standard
    // error of the cycles' C_D (or of four blocks' when it does not oscillate).
    const auto cyc = analysis::whole_cycle_mean(fall_speed);
    const double cd_cycles =
        weight / (0.5 * cyc.mean * cyc.mean * 0.25 * std::numbers::pi * dc * dc);
    const double cd_sem = 2 * cd_cycles * cyc.sem / cyc.mean;
    std::printf(
        "terminal (last %.0f%% of the run): u_t %.5f (rms spread %.2f%%, range %.5f..%.5f), "
        "Re_dc %.1f\n"
        "C_D on d_c: %.3f, Clift %.3f, ratio %.3f; on d_eq (eq A2): %.3f, Clift %.3f\n",
        100 * average, ut, 100 * spread, min_uy, max_uy, re_measured, cd, cd_clift, cd / cd_clift,
        body::drag_on_equivalent_area(cd, dc, deq),
        body::drag_on_equivalent_area(cd_clift, dc, deq));
    std::printf("over %d whole cycles of %.0f steps: C_D %.4f +- %.4f (Re_dc %.1f)\n", cyc.cycles,
                cyc.period, cd_cycles, cd_sem, cyc.mean * dc / nu);
    std::printf(
        "RESULT {\"re_target\": %g, \"re\": %.3f, \"cd\": %.5f, \"cd_clift\": %.5f, "
        "\"cd_cycles\": %.5f, \"cd_sem\": %.5f, \"cycles\": %d, \"period\": %.1f, "
        "\"re_cycles\": %.3f, "
        "\"u_t\": %.6f, \"spread\": %.5f, \"nu\": %.6f, \"g\": %.6e, \"deq\": %g, "
        "\"tank_bottom\": %s, \"steps\": %d, \"cells\": %lld, \"seconds\": %.2f, "
        "\"collision\": \"%s\", \"interpolation\": \"%s\", \"precision\": \"%s\", "
        "\"refill\": \"%s\", \"bulk_rate\": %g, \"refine_levels\": %d}\n",
        re, re_measured, cd, cd_clift, cd_cycles, cd_sem, cyc.cycles, cyc.period,
        cyc.mean * dc / nu, ut, spread, nu, g, deq, tank_bottom ? "true" : "false", steps,
        (long long)updates, secs, collision.c_str(), interpolation.c_str(), precision.c_str(),
        refill.c_str(), bulk_rate, refine_levels);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settler-settle-disk: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A single disk settling in the paper's domain (walls in x and z, periodic y)"};
  Options o;
  auto& [deq, nu, g, ar, theta0, rho, re, u, average, steps, every, relaxation, tank_bottom,
         double_precision, no_average, conventional, cover, collision, interpolation, precision,
         refill, bulk_rate, refine_levels, refine_margin] = o;
  app.add_option("--deq", deq, "Equivalent diameter in cells")->capture_default_str();
  app.add_option("--nu", nu, "Kinematic viscosity, lattice units")->capture_default_str();
  app.add_option("--g", g, "Gravity, lattice units")->capture_default_str();
  app.add_option("--re", re, "Target Re on d_c (sets nu from --u and g from Clift)");
  app.add_option("--u", u, "Speed budget for --re, lattice units")->capture_default_str();
  app.add_option("--ar", ar, "Aspect ratio l/d")->capture_default_str();
  app.add_option("--theta0", theta0, "Initial pitch, degrees")->capture_default_str();
  app.add_option("--rho", rho, "Density ratio rho_s/rho_f")->capture_default_str();
  app.add_option("--steps", steps, "Time steps (0: fall two domain heights)")
      ->capture_default_str();
  app.add_option("--every", every, "Print every so many steps")->capture_default_str();
  app.add_option("--average", average, "Fraction of the run, at its end, that is averaged")
      ->check(CLI::Range(0.05, 1.0))
      ->capture_default_str();
  app.add_flag("--tank-bottom", tank_bottom, "Balance the buoyant weight on the fluid");
  app.add_option("--impulse-relaxation", relaxation,
                 "Steps over which cover/uncover momentum is spread")
      ->capture_default_str();
  app.add_flag("--double", double_precision, "Double precision (the same as --precision double)");
  app.add_option("--precision", precision, "Storage of the populations")
      ->check(CLI::IsMember(enum_names(lattice::Precision{}).names()))
      ->capture_default_str();
  app.add_option("--collision", o.collision, "Collision operator")
      ->check(CLI::IsMember(enum_names(lattice::CollisionKind{}).names()))
      ->capture_default_str();
  app.add_option("--interpolation", o.interpolation, "Bounce-back interpolation")
      ->check(CLI::IsMember({"simple", "linear", "quadratic"}))
      ->capture_default_str();
  app.add_flag("--no-average", no_average, "Do not average the hydrodynamic force over two steps");
  app.add_flag("--conventional", conventional, "Conventional momentum exchange (default Galilean)");
  app.add_option("--cover-impulses", cover, "Momentum of covered/uncovered cells: auto, on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--refill", refill, "A cell the disk uncovers: neighbour (eq 2.14) or equilibrium")
      ->check(CLI::IsMember(enum_names(coupling::Refill{}).names()))
      ->capture_default_str();
  app.add_option("--bulk-rate", bulk_rate, "MRT's s_e and rr's trace rate (the bulk viscosity)")
      ->check(CLI::Range(0.05, 1.95))
      ->capture_default_str();
  app.add_option("--refine-levels", refine_levels,
                 "Lattice levels: 2 puts a box at --deq around the disk, following it, in a "
                 "lattice of half that resolution")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  app.add_option("--refine-margin", refine_margin,
                 "The box's fluid around the disk, in d_eq (twice that behind it)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (double_precision) o.precision = "double";
  return lattice::with_storage_type(enum_from_name<lattice::Precision>(o.precision, "--precision"),
                                    [&](auto storage) { return run<decltype(storage)>(o); });
}
