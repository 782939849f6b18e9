// The two-disk builder and the validity limits (see two_disk.hpp).
#include "scene/two_disk.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "body/drag_correlation.hpp"
#include "contact/contact_geometry.hpp"
#include "scene/refinement.hpp"

namespace settler::scene {

lattice::GridShape paper_shape(double deq) {
  return {int(std::lround(9.4 * deq)), int(std::lround(37.6 * deq)), int(std::lround(9.4 * deq))};
}

std::array<lattice::FaceKind, 6> paper_faces() {
  std::array<lattice::FaceKind, 6> faces{};
  for (int f : {lattice::x_lo, lattice::x_hi, lattice::z_lo, lattice::z_hi})
    faces[f] = lattice::FaceKind::wall;
  return faces;
}

body::Quat pitch_orientation(double theta0) {
  return body::Quat(Eigen::AngleAxisd(theta0 * std::numbers::pi / 180 - 0.5 * std::numbers::pi,
                                      body::Vec3::UnitX()));
}

double gravity_for_reynolds(double re_dc, double u, double dc, double deq, double rho) {
  const double volume = std::numbers::pi / 6 * deq * deq * deq;
  return body::terminal_drag_force(body::clift_disk_drag(re_dc), 1.0, u, dc) / ((rho - 1) * volume);
}

Scene two_disk_scene(const TwoDiskParameters& p) {
  auto bad = [](const char* knob, double v, const char* allowed) {
    throw std::invalid_argument(fmt::format("--{}: {} (allowed: {})", knob, v, allowed));
  };
  if (!(p.istar > 0)) bad("istar", p.istar, "> 0");
  // (A Re of 1e-310 gave a viscosity of inf, written as null, and 1e-300 one of 3e299: both
  // were built without a word. The paper's range is 10 to 1000.)
  if (!(p.re >= 1e-2 && p.re <= 1e5)) bad("re", p.re, "0.01 to 100000");
  if (!(p.theta0 >= 0 && p.theta0 <= 90)) bad("theta0", p.theta0, "0 to 90 degrees");
  if (!(p.d2 > 0)) bad("d2", p.d2, "> 0, in d_eq");
  if (!(p.deq >= 4)) bad("deq", p.deq, ">= 4 cells");
  if (!(p.u_ref > 0 && p.u_ref < 0.3)) bad("u-ref", p.u_ref, "0 to 0.3 lattice units");
  if (p.steps < 0) bad("steps", double(p.steps), ">= 1, or 0 for three domain heights at u_ref");
  // deq is the coarsest level's; a refined scene is written at the resolution at the disks,
  // with twice the coarse box's cells on every axis (an even number: the coarse level has half).
  const int scale = p.fidelity.refinement.levels >= 2 ? 2 : 1;
  const double deq = scale * p.deq;
  const double ar = body::aspect_ratio_from_inertia(p.istar, p.density_ratio);
  const double dc = deq * std::cbrt(2.0 / (3.0 * ar)), lc = ar * dc;
  const double re_dc = p.re * dc / deq;
  const double g = gravity_for_reynolds(re_dc, p.u_ref, dc, deq, p.density_ratio);

  Scene s;
  s.name = fmt::format("two-disk I*={:g} Re={:g} theta0={:g} d2={:g} d_eq={:g}", p.istar, p.re,
                       p.theta0, p.d2, deq);
  if (scale > 1) s.name += fmt::format(" (refined, {:g} outside)", p.deq);
  const lattice::GridShape coarse = paper_shape(p.deq);
  s.shape = {scale * coarse.nx, scale * coarse.ny, scale * coarse.nz};
  s.viscosity = p.u_ref * deq / p.re;
  s.faces = paper_faces();
  s.gravity = body::Vec3(0, -g, 0);
  s.tank_bottom = p.tank_bottom;
  s.contacts.friction = p.friction;
  s.perturbation = p.perturbation;
  const body::Quat pitch = pitch_orientation(p.theta0);
  const double y_top = s.shape.ny - 6.27 * deq;
  for (const auto& [name, y] :
       {std::pair<const char*, double>{"trailing", y_top}, {"leading", y_top - p.d2 * deq}}) {
    BodySpec b;
    b.name = name;
    b.shape = "cylinder";
    b.diameter = dc;
    b.length = lc;
    b.density = p.density_ratio;
    b.initial.position = body::Vec3(0.5 * s.shape.nx, y, 0.5 * s.shape.nz);
    b.initial.orientation = pitch;
    s.bodies.push_back(b);
  }
  s.fidelity = p.fidelity;
  if (p.re_control) {
    s.reynolds_control.target = p.re;
    s.reynolds_control.length = deq;
  }
  s.steps = p.steps > 0 ? p.steps : std::int64_t(std::lround(3 * s.shape.ny / p.u_ref));
  s.until_settled = p.until_settled;
  s.checkpoint_every = p.checkpoint_every;
  s.output.trajectory_every = p.trajectory_every;
  s.output.fields_every = p.fields_every;
  s.output.slices = {{0, s.shape.nx / 2}};  // the y-z mid-plane of Figures 10, 13, 17
  s.parameters = {{"builder", "two-disk"},
                  {"istar", p.istar},
                  {"re", p.re},
                  {"theta0", p.theta0},
                  {"d2", p.d2},
                  {"deq", deq},
                  {"u_ref", p.u_ref},
                  {"re_control", p.re_control},
                  {"tank_bottom", p.tank_bottom},
                  {"perturbation", perturbation_table().write(p.perturbation)},
                  {"until_settled", until_settled_table().write(p.until_settled)},
                  {"aspect_ratio", ar},
                  {"re_dc", re_dc},
                  {"drag_correlation", "Clift et al. 1978, broadside disk"}};
  if (scale > 1) s.parameters["coarse_deq"] = p.deq;  // deq is the resolution at the disks
  if (p.friction > 0) s.parameters["friction"] = p.friction;
  return s;
}

double memory_bytes(const Scene& s, const ValidityLimits& lim) {
  const auto p = s.fidelity.precision;
  double cells = 0;
  for (const double c : level_cells(s)) cells += c;
  return cells * (p == lattice::Precision::single    ? lim.bytes_per_cell_float
                  : p == lattice::Precision::double_ ? lim.bytes_per_cell_double
                                                     : lim.bytes_per_cell_half);
}

namespace {

// What the checks below share: whether a builder made the scene (a finding then names the
// builder's knob), its fastest and thinnest bodies, its largest size, the speed it must carry.
struct Survey {
  bool built = false;
  std::size_t fastest = 0, thinnest_body = 0;
  double u = 0, thinnest = 1e300, largest = 0;
};

std::string body_field(std::size_t i, const char* key) {
  return fmt::format("bodies[{}].{}", i, key);
}

Survey survey_of(const Scene& s) {
  Survey v;
  v.built = s.parameters.value("builder", "") == "two-disk";
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const auto& b = s.bodies[i];
    if (b.initial.velocity.norm() > s.bodies[v.fastest].initial.velocity.norm()) v.fastest = i;
    if (b.shape == "cylinder" && (s.bodies[v.thinnest_body].shape != "cylinder" ||
                                  b.length < s.bodies[v.thinnest_body].length))
      v.thinnest_body = i;
    if (b.shape == "cylinder") v.thinnest = std::min(v.thinnest, b.length);
    v.largest = std::max(v.largest, b.diameter);
    v.u = std::max(v.u, b.initial.velocity.norm());
  }
  if (s.parameters.contains("u_ref")) v.u = std::max(v.u, s.parameters["u_ref"].get<double>());
  return v;
}

void check_si_rounding(const Scene& s, const ValidityLimits& lim, std::vector<Finding>& out) {
  // An SI box is simulated in whole cells: say where rounding moved its far faces (and so the
  // bodies relative to them) by more than a stated fraction of a cell.
  if (!s.si.on) return;
  const int n[3] = {s.shape.nx, s.shape.ny, s.shape.nz};
  for (int k = 0; k < 3; ++k) {
    const double asked = s.si.size_requested[k] / s.si.dx, moved = n[k] - asked;
    if (std::abs(moved) > lim.si_rounding_warn)
      out.push_back(
          {false,
           fmt::format("{:g} m is {:.2f} cells at dx = {:g} m, simulated as {} ({:g} m): the far "
                       "face moves by {:+.2f} cells and a body at the SI centre sits {:.2f} cells "
                       "off the box's centre (limit {:g} cells); choose dx dividing the box",
                       s.si.size_requested[k], asked, s.si.dx, n[k], n[k] * s.si.dx, moved,
                       std::abs(moved) / 2, lim.si_rounding_warn),
           fmt::format("domain.size[{}]", k)});
  }
}

// tau, Mach, the 16-bit floor and the grid Reynolds number.
void check_fluid(const Scene& s, const Survey& v, const ValidityLimits& lim,
                 std::vector<Finding>& out) {
  const double tau = lattice::tau_from_viscosity(s.viscosity);
  const double u = v.u, largest = v.largest;
  const std::size_t fastest = v.fastest;
  const bool built = v.built;
  if (tau < lim.tau_min)
    out.push_back({true,
                   fmt::format("tau = {:.5f} is at the stability edge 1/2: raise d_eq or "
                               "u_ref (nu = u_ref d_eq / Re), or lower Re",
                               tau),
                   built ? "fidelity.deq" : "fluid.viscosity"});
  else if (tau < lim.tau_warn)
    out.push_back({false,
                   fmt::format("tau = {:.4f} is close to 1/2; light thin disks diverged "
                               "at 0.502 to 0.5036 with the quadratic rule, and ran at 0.5024 "
                               "with rr and the linear rule (docs/VALIDATION.md): use those, "
                               "or a larger d_eq or u_ref",
                               tau),
                   built ? "fidelity.deq" : "fluid.viscosity"});
  const double mach = u * std::sqrt(3.0);
  if (mach > lim.mach_max)
    out.push_back({true,
                   fmt::format("Mach number {:.2f} (u = {:.3f}) is compressible: lower u_ref "
                               "below {:.2f}",
                               mach, u, lim.mach_max / std::sqrt(3.0)),
                   built ? "fidelity.u_ref" : body_field(fastest, "velocity")});
  else if (mach > lim.mach_warn)
    out.push_back({false,
                   fmt::format("Mach number {:.2f}: compressibility errors grow as Ma^2; "
                               "u_ref below 0.1 keeps them under 1 %",
                               mach),
                   built ? "fidelity.u_ref" : body_field(fastest, "velocity")});
  // 16-bit populations lose increments smaller than their last place: the settling disk was
  // measured within 0.2 % of float down to Re_dc 50 (26.6 on d_eq), while Stokes flow (the
  // sphere array) never moves in half (docs/ACCURACY.md "Populations in 16 bits").
  const double re =
      built ? s.parameters.value("re", 0.0) : (s.viscosity > 0 ? u * largest / s.viscosity : 0.0);
  if (s.fidelity.precision == lattice::Precision::half && re > 0 && re < lim.half_re_warn)
    out.push_back({false,
                   fmt::format("Re {:.3g} with half storage: 16-bit populations were measured "
                               "within 0.2 % of float only down to Re {:g}, and slow flows "
                               "round their increments away (docs/ACCURACY.md): use float",
                               re, lim.half_re_warn),
                   "fidelity.precision"});
  if (u > 0 && u / s.viscosity > lim.grid_re_warn)
    out.push_back({false,
                   fmt::format("grid Reynolds number u/nu = {:.0f} (Re / d_eq) is above "
                               "the paper's own 31 (Re 1000 at d_eq 31.88): raise d_eq",
                               u / s.viscosity),
                   built ? "fidelity.deq" : "fluid.viscosity"});
}

// Thickness, memory, the coaxial release, overlaps at release and the domain's size.
void check_bodies(const Scene& s, const Survey& v, double memory, const ValidityLimits& lim,
                  std::vector<Finding>& out) {
  const bool built = v.built;
  const double thinnest = v.thinnest, largest = v.largest;
  const std::size_t thinnest_body = v.thinnest_body;
  if (thinnest < lim.min_thickness)
    out.push_back({true,
                   fmt::format("a disk is {:.2f} cells thick: diagonal links pass through it "
                               "below sqrt 2 = 1.41; raise d_eq to at least {:.1f}",
                               thinnest,
                               s.parameters.contains("deq") ? s.parameters["deq"].get<double>() *
                                                                  lim.min_thickness / thinnest
                                                            : 0.0),
                   built ? "fidelity.deq" : body_field(thinnest_body, "shape.length")});
  const double bytes = memory_bytes(s, lim);
  if (memory > 0 && bytes > lim.memory_fraction * memory)
    out.push_back({true,
                   fmt::format("the lattice needs about {:.1f} GB of {:.1f} GB: lower d_eq or "
                               "use float",
                               bytes / 1e9, memory / 1e9),
                   built ? "fidelity.deq" : "domain.cells"});
  // An exactly coaxial release (theta0 = 0: faces on lattice planes, one disk in the other's
  // wake) diverged at d_eq 8, 10 and 12 once the trailing disk drafted onto the leading one
  // (docs/ACCURACY.md): resolution only delays it; a small tilt does not.
  if (s.parameters.value("builder", "") == "two-disk" && s.parameters.contains("theta0") &&
      std::abs(s.parameters["theta0"].get<double>()) < 0.5 && s.bodies.size() == 2)
    out.push_back({false,
                   "theta0 = 0: an exactly coaxial release diverged at d_eq 8 to 12 when "
                   "the trailing disk drafted onto the leading one (a higher d_eq only "
                   "delays it, docs/ACCURACY.md); release at theta0 = 1 deg or more to "
                   "break the symmetry",
                   "theta0"});
  // Bodies that overlap at release would start inside the contact model's stiffest layer.
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    for (std::size_t j = i + 1; j < s.bodies.size(); ++j) {
      const auto g = contact::between(*make_shape(s.bodies[i]), release_pose(s, i),
                                      *make_shape(s.bodies[j]), release_pose(s, j));
      if (g.gap < 0)
        out.push_back({true,
                       fmt::format("bodies {} and {} overlap at release by {:.2f} cells: "
                                   "raise d2 (or change theta0)",
                                   s.bodies[i].name, s.bodies[j].name, -g.gap),
                       built ? "d2" : body_field(j, "position")});
      else if (g.gap < lim.near_gap)
        out.push_back({false,
                       fmt::format("bodies {} and {} start {:.2f} cells apart: in contact "
                                   "from the first step",
                                   s.bodies[i].name, s.bodies[j].name, g.gap),
                       built ? "d2" : body_field(j, "position")});
    }
  for (int axis = 0; axis < 3; ++axis) {
    const int n = axis == 0 ? s.shape.nx : (axis == 1 ? s.shape.ny : s.shape.nz);
    if (largest > 0 && n < largest + lim.domain_margin)
      out.push_back({true,
                     fmt::format("the domain is {} cells along {}, the largest body {:.1f}: "
                                 "enlarge the domain",
                                 n, "xyz"[axis], largest),
                     built ? "fidelity.deq" : "domain.cells"});
  }
}

}  // namespace

std::vector<Finding> check_validity(const Scene& s, double memory, const ValidityLimits& lim) {
  std::vector<Finding> out;
  const Survey v = survey_of(s);
  check_si_rounding(s, lim, out);
  check_fluid(s, v, lim, out);
  check_bodies(s, v, memory, lim, out);
  return out;
}

}  // namespace settler::scene
