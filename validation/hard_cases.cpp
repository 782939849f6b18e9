// The hard-case suite (see hard_cases.hpp).
#include "hard_cases.hpp"
#include "io/run_directory.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "io/trajectory.hpp"
#include "run/run.hpp"
#include "scene/two_disk.hpp"
#include "scene/two_disk_knobs.hpp"

namespace settler::validation {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

scene::TwoDiskParameters base(double deq, std::int64_t steps) {
  scene::TwoDiskParameters p;
  p.istar = 2.86e-2;  // AR 0.2: thick enough in cells at the tests' d_eq
  p.re = 100;
  p.deq = deq;
  p.steps = steps;
  p.trajectory_every = 10;
  p.checkpoint_every = 0;
  // Stress tests of the numerics, measured as docs/ACCURACY.md gives them: gravity as the
  // builder sets it (some cases zero it), no tank bottom, the release unperturbed.
  p.re_control = false;
  p.tank_bottom = false;
  p.perturbation = {};
  return p;
}

scene::Scene two_disk(double deq, std::int64_t steps,
                      const std::function<void(scene::TwoDiskParameters&)>& change) {
  auto p = base(deq, steps);
  change(p);
  return scene::two_disk_scene(p);
}

// The stability map's case (docs/ACCURACY.md, issue 37) at cell Re 62, where MRT diverged at
// d_eq 12 in the bulk of the wake: the Fig 16 pair beside the x_lo wall, rims ~0.5 d_eq from it,
// in a periodic section 8 d_eq tall; the operator and rule a point that names none gets.
scene::Scene wall_pair(double d, std::int64_t n) {
  auto p = base(d, n);
  p.istar = 0.137, p.re = 62 * d;
  scene::resolve_low_viscosity(p);
  auto s = scene::two_disk_scene(p);
  s.shape.ny = static_cast<int>(std::lround(8 * d));
  const double half_diagonal = 0.5 * std::hypot(s.bodies[0].diameter, s.bodies[0].length);
  const double y0 = s.bodies[1].initial.position.y();  // the leading disk's
  for (auto& b : s.bodies) {
    b.initial.position.x() = 0.5 * d + half_diagonal;
    b.initial.position.y() += 0.3 * s.shape.ny - y0;
  }
  s.name += " (beside a wall)";
  return s;
}

}  // namespace

std::vector<HardCase> hard_cases() {
  using P = scene::TwoDiskParameters;
  std::vector<HardCase> c;
  c.push_back({"re1000", "Re 1000, I* 0.137, u_ref 0.08 (tau = 0.5 + 2.4e-4 d_eq)",
               [](double d, std::int64_t n) {
                 return two_disk(d, n, [](P& p) { p.istar = 0.137, p.re = 1000, p.u_ref = 0.08; });
               }});
  c.push_back({"tau0.502", "tau = 0.502 (Re = u_ref d_eq / nu, nu = 0.002 / 3)",
               [](double d, std::int64_t n) {
                 return two_disk(d, n, [d](P& p) { p.re = p.u_ref * d / (0.002 / 3); });
               }});
  for (double rho : {1.2, 1.1, 1.05})
    c.push_back({fmt::format("rho{:g}", rho), fmt::format("rho_s / rho_f = {:g}", rho),
                 [rho](double d, std::int64_t n) {
                   return two_disk(d, n, [rho](P& p) { p.density_ratio = rho; });
                 }});
  // Heavy (rho_s/rho_f 3, the shape of I* 2.86e-2 at 1.2) so that the added mass does not
  // take most of the throw at once.
  c.push_back({"fast-approach",
               "rho 3 disks thrown face to face at 0.1 each, no gravity (Ma 0.35 closing)",
               [](double d, std::int64_t n) {
                 auto s = two_disk(d, n, [](P& p) { p.theta0 = 0, p.d2 = 1.3; });
                 for (auto& b : s.bodies) b.density = 3;
                 s.gravity.setZero();  // a pure collision: the bodies' energy can only fall
                 // The spring and dashpot at a fast approach: the squeeze film (on by default)
                 // would stop the faces short of the paper's contact range (tests FaceFilm.*).
                 s.contacts.handoff_face = 0;
                 s.bodies[0].initial.velocity = body::Vec3(0, -0.1, 0);
                 s.bodies[1].initial.velocity = body::Vec3(0, 0.1, 0);
                 s.name += " (thrown together)";
                 return s;
               }});
  c.push_back({"onto-wall", "one rho 3 disk thrown flat onto a floor wall at 0.08",
               [](double d, std::int64_t n) {
                 auto s = two_disk(d, n, [](P& p) { p.theta0 = 0; });
                 s.bodies.erase(s.bodies.begin());  // keep the leading disk
                 s.bodies[0].density = 3;
                 // The gravity of the 1.2 disk: ten times its buoyant weight presses it on.
                 s.faces[lattice::y_lo] = s.faces[lattice::y_hi] = lattice::FaceKind::wall;
                 s.bodies[0].initial.position.y() =
                     0.5 * s.bodies[0].length + 0.25 * d;  // gap d_eq / 4
                 s.bodies[0].initial.velocity = body::Vec3(0, -0.08, 0);
                 s.contacts.mode = scene::ContactsMode::on;
                 s.name += " (onto a wall)";
                 return s;
               }});
  c.push_back(
      {"wall-pair", "Fig 16 pair beside a side wall, Re / d_eq 62, 8 d_eq section", wall_pair});
  // The paper's own thin disks (Figures 7 and 8: I* 5.97e-3, AR 0.1, Re 255).
  auto paper = [](P& p) { p.istar = 5.97e-3, p.re = 255; };
  c.push_back({"thinnest", "AR 0.1 (I* 5.97e-3, Re 255): 0.19 d_eq thick",
               [paper](double d, std::int64_t n) { return two_disk(d, n, paper); }});
  for (double th : {0.0, 80.0})
    c.push_back({fmt::format("theta{:g}", th), fmt::format("AR 0.1, Re 255, theta0 = {:g} deg", th),
                 [paper, th](double d, std::int64_t n) {
                   return two_disk(d, n, [&](P& p) { paper(p), p.theta0 = th; });
                 }});
  c.push_back({"d2-0.94", "AR 0.1, Re 255, theta0 60, d2 = 0.94 d_eq (almost touching)",
               [paper](double d, std::int64_t n) {
                 return two_disk(d, n, [&](P& p) { paper(p), p.d2 = 0.94; });
               }});
  return c;
}

namespace {

bool has_non_finite(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  static const std::regex non_finite(R"((^|[^a-z])(nan|inf|infinity)([^a-z]|$))",
                                     std::regex::icase);
  return std::regex_search(ss.str(), non_finite);
}

}  // namespace

HardCaseOutcome run_hard_case(const HardCase& c, double deq, std::int64_t steps,
                              const fs::path& out) {
  HardCaseOutcome o;
  o.name = c.name;
  o.deq = deq;
  scene::Scene s;
  try {
    s = c.build(deq, steps);
  } catch (const std::invalid_argument& e) {
    o.outcome = "refused";
    o.message = e.what();
    return o;
  }
  for (const auto& f : scene::check_validity(s)) {
    if (f.error) {
      o.outcome = "refused";
      o.message = f.message;
      return o;
    }
    o.warnings.push_back(f.message);
  }
  run::RunOptions ro;
  ro.out = out;
  ro.progress = false;
  fs::remove_all(out);
  fs::create_directories(out);
  const auto r = run::run_scene(s, ro);
  o.result = r.record;
  o.seconds = r.record.seconds.value_or(0.0);
  o.outcome = r.status == run::RunStatus::done ? "bounded" : name_of(r.status);
  o.message = r.message;
  const io::RunDirectory run{out};
  o.stored_non_finite = has_non_finite(run.result());
  // observables.csv: a column may legitimately read "nan" only where nothing is defined;
  // after a divergence no row may carry a non-finite pose or force.
  if (has_non_finite(run.observables())) o.stored_non_finite = true;
  if (fs::exists(run.trajectory())) {
    const auto t = io::Trajectory::read(run.trajectory());
    for (const auto& e : t.episodes()) o.min_gap = std::min(o.min_gap, e.min_gap);
    o.contacts = int(t.episodes().size());
  }
  return o;
}

std::string hard_case_header() {
  return "| case | d_eq | steps | outcome | mass drift / cell | max fluid speed | max body speed "
         "| fluid KE (max) | bodies' KE (max) | episodes, min gap | s |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
}

std::string hard_case_row(const HardCaseOutcome& o) {
  if (o.outcome == "refused")
    return fmt::format("| {} | {:g} | - | refused: {} | | | | | | | |\n", o.name, o.deq, o.message);
  const json st = o.result && o.result->stability ? *o.result->stability : json::object();
  auto g = [&](const char* k) {
    return st.contains(k) && st[k].is_number() ? fmt::format("{:.3g}", st[k].get<double>())
                                               : std::string("-");
  };
  std::string what = o.outcome;
  if (o.outcome == name_of(run::RunStatus::diverged)) what = "diverged: " + o.message;
  if (!o.warnings.empty()) what += " (warned: " + o.warnings.front() + ")";
  const std::string gap =
      o.contacts > 0 ? fmt::format("{}, {:.3f}", o.contacts, o.min_gap) : std::string("0");
  return fmt::format("| {} | {:g} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0f} |\n", o.name,
                     o.deq, o.result ? o.result->steps.value_or(0) : 0, what,
                     g("mass_drift_per_cell"), g("max_fluid_speed"), g("max_body_speed"),
                     g("max_fluid_kinetic_energy"), g("max_body_kinetic_energy"), gap, o.seconds);
}

}  // namespace settler::validation
