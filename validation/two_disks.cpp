// settler-two-disks: two identical disks released in tandem in the paper's set-up (section 3),
// with lubrication and solid contact, printing their fall and, after the first contact, how
// the contact behaved over a window of steps: the share of steps in contact, the deepest
// overlap against eps2 R_c, how often contact was lost and regained, and how much the gap and
// the interaction force scatter (the jitter a resting contact must not show). The paper's
// Figure 10 case (I* = 5.97e-3, Re = 100 on d_eq, theta0 = 60, d2 = 2.82 d_eq) forms a steady
// Y-configuration. Example:
//   settler-two-disks --deq 8 --re 100 --u 0.04 --steps 30000 --window 10000
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "paper_setup.hpp"
#include "scene/simulation.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
using body::Vec3;

int main(int argc, char** argv) {
  CLI::App app{"Two disks settling in tandem in the paper's domain, with contacts"};
  double deq = 8, re = 100, u = 0.04, istar = 5.97e-3, theta0 = 60, d2 = 2.82, rho = 1.2;
  int steps = 30000, every = 1000, window = 10000;
  double restitution = 0.97, contact_steps = 8;
  bool average = true;
  int trace_from = 0, trace_to = 0, relaxation = 16;
  std::string cover = "auto";
  app.add_option("--deq", deq, "Equivalent diameter in cells")->capture_default_str();
  app.add_option("--re", re, "Target Re on d_eq (paper eq 5.2)")->capture_default_str();
  app.add_option("--u", u, "Lattice speed budget")->capture_default_str();
  app.add_option("--istar", istar, "Dimensionless moment of inertia I*")->capture_default_str();
  app.add_option("--theta0", theta0, "Initial pitch, degrees")->capture_default_str();
  app.add_option("--d2", d2, "Initial distance of the centres, in d_eq")->capture_default_str();
  app.add_option("--rho", rho, "Density ratio")->capture_default_str();
  app.add_option("--steps", steps, "Time steps")->capture_default_str();
  app.add_option("--every", every, "Print every so many steps")->capture_default_str();
  app.add_option("--window", window, "Steps after the first contact that are assessed")
      ->capture_default_str();
  app.add_option("--restitution", restitution, "e_d")->capture_default_str();
  app.add_option("--contact-steps", contact_steps, "N_c")->capture_default_str();
  app.add_flag("!--no-average", average, "Do not average the hydrodynamic force over two steps");
  app.add_option("--impulse-relaxation", relaxation,
                 "Steps over which cover/uncover momentum is spread")
      ->capture_default_str();
  app.add_option("--cover-impulses", cover, "Momentum of covered/uncovered cells: auto, on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--trace-from", trace_from, "Print every step from this step...");
  app.add_option("--trace-to", trace_to, "...to this one");
  CLI11_PARSE(app, argc, argv);
  try {
    const double ar = body::aspect_ratio_from_inertia(istar, rho);
    const double dc = deq * std::cbrt(2.0 / (3.0 * ar)), lc = ar * dc;
    // Re on d_eq; the Clift drag is on d_c, at Re_dc = Re d_c / d_eq.
    const auto fluid_choice = validation::fluid_for_reynolds(re * dc / deq, u, dc, deq, rho);
    // The pair as a scene, run by scene::Simulation: the step a campaign runs (its contact model
    // with the scene's hand-offs and squeeze film), with this program's knobs.
    scene::Scene sc = validation::paper_scene(deq, fluid_choice.nu, steps);
    sc.gravity = Vec3(0, -fluid_choice.g, 0);
    sc.bodies.push_back(validation::paper_disk(sc, "leading", dc, lc, rho, 6.27 * deq, theta0));
    sc.bodies.push_back(
        validation::paper_disk(sc, "trailing", dc, lc, rho, (6.27 + d2) * deq, theta0));
    sc.contacts.mode = scene::ContactsMode::on;
    sc.contacts.restitution = restitution;
    sc.contacts.contact_steps = contact_steps;
    sc.fidelity.force_averaging = average;
    sc.fidelity.impulse_relaxation = relaxation;
    sc.fidelity.cover_impulses = enum_from_name<scene::CoverImpulses>(cover, "cover_impulses");
    scene::Simulation<float> sim(sc);
    auto& fluid = sim.fluid();
    const auto& cfg = fluid.config();
    auto& bodies = sim.bodies();
    const contact::ContactModel* contacts = sim.contacts();
    const contact::ContactSettings& cs = contacts->settings();
    const auto shape = scene::make_shape(sc.bodies[0]);
    std::printf(
        "grid %d x %d x %d, AR %.3f, d_c %.2f, l_c %.2f, nu %.5f, tau %.4f, g %.3e, float, MRT\n\n",
        cfg.shape.nx, cfg.shape.ny, cfg.shape.nz, ar, dc, lc, fluid_choice.nu, cfg.collision.tau,
        fluid_choice.g);
    std::printf(
        "| step | y lead | y trail | gap | theta lead | theta trail | F_L+F_ss (y) | F_H trail (y) "
        "| "
        "contact | sub-steps |\n|---|---|---|---|---|---|---|---|---|---|\n");
    const double rc = shape->characteristic_size();
    int first_contact = -1, in_contact = 0, lost = 0, assessed = 0;
    double deepest = 0, gap_sum = 0, gap_sq = 0, f_sum = 0, f_sq = 0;
    bool was_touching = false;
    int episode = 0, longest = 0;  // contact episodes: consecutive steps in contact
    // The paper's contact (section 5.2): the gap below eps0 R_c, where the lubrication acts.
    int in_range = 0, range_lost = 0, range_episode = 0, range_longest = 0;
    bool was_in_range = false;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 1; s <= steps; ++s) {
      sim.step();
      double gap = NAN, force = 0;
      bool touching = false, near = false;
      for (const auto& r : contacts->records())
        if (r.a == 0 && r.b == 1) {
          gap = r.gap;
          force = (r.lubrication + r.contact).y();
          touching = r.touching;
          near = r.gap < cs.pair.layers.eps0 * shape->characteristic_size();
        }
      if (first_contact < 0 && touching) first_contact = s;
      if (first_contact > 0 && s - first_contact < window) {
        ++assessed;
        in_contact += touching;
        lost += was_touching && !touching;
        episode = touching ? episode + 1 : 0;
        longest = std::max(longest, episode);
        in_range += near;
        range_lost += was_in_range && !near;
        range_episode = near ? range_episode + 1 : 0;
        range_longest = std::max(range_longest, range_episode);
        if (!std::isnan(gap)) {
          deepest = std::min(deepest, gap);
          gap_sum += gap, gap_sq += gap * gap, f_sum += force, f_sq += force * force;
        }
      }
      was_touching = touching;
      was_in_range = near;
      if (s % every && !(s >= trace_from && s < trace_to)) continue;
      const auto h = fluid.check_health(0.3);
      if (!h.ok)
        throw std::runtime_error("diverged at step " + std::to_string(s) + ": " + h.message());
      const int lead = bodies[0].pose().position.y() < bodies[1].pose().position.y() ? 0 : 1;
      std::printf("| %d | %.1f | %.1f | %.4f | %+.1f | %+.1f | %+.3e | %+.3e | %s | %d |\n", s,
                  bodies[lead].pose().position.y(), bodies[1 - lead].pose().position.y(), gap,
                  validation::pitch_degrees(bodies[lead]),
                  validation::pitch_degrees(bodies[1 - lead]), force,
                  sim.loop().world().hydro[1 - lead].force.y(), touching ? "yes" : "no",
                  contacts->last_substeps());
      std::fflush(stdout);
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("\n%d steps in %.0f s (%.0f MLUPS including coupling and contacts)\n", steps, secs,
                double(steps) * double(cfg.shape.cells()) / secs * 1e-6);
    if (first_contact < 0) {
      std::printf("no contact in %d steps\n", steps);
      return 0;
    }
    const double n = std::max(1, assessed);
    const double gap_mean = gap_sum / n, f_mean = f_sum / n;
    std::printf(
        "first contact at step %d; over the next %d steps: in contact %.1f%%, contact lost %d "
        "times, longest contact %d steps, deepest overlap %.2e (%.2f of eps2 R_c), gap %.2e +- "
        "%.2e, interaction force %.3e +- %.3e\n",
        first_contact, assessed, 100.0 * in_contact / n, lost, longest, -deepest,
        deepest / (-0.005 * rc), gap_mean,
        std::sqrt(std::max(0.0, gap_sq / n - gap_mean * gap_mean)), f_mean,
        std::sqrt(std::max(0.0, f_sq / n - f_mean * f_mean)));
    std::printf(
        "within eps0 R_c (the paper's contact, F_L acting): %.1f%% of the steps, left %d times, "
        "longest %d steps\n",
        100.0 * in_range / n, range_lost, range_longest);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settler-two-disks: %s\n", e.what());
    return 2;
  }
  return 0;
}
