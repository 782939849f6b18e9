// The knobs of a two-disk point and a job's identity (see two_disk_knobs.hpp).
#include "scene/two_disk_knobs.hpp"

#include <cstdlib>

#include <fmt/format.h>

#include "scene/lattice_keys.hpp"

namespace settler::scene {

using nlohmann::json;
using params::Range;
using params::Section;
using P = TwoDiskParameters;

double normalised(double v) {
  if (v == 0) return 0.0;
  const std::string text = fmt::format("{:.10g}", v);
  return std::strtod(text.c_str(), nullptr);
}

namespace {

json normalised_all(json v) {
  if (v.is_number_float()) return normalised(v.get<double>());
  if (v.is_structured())
    for (auto& x : v) x = normalised_all(x);
  return v;
}

// The tables whose keys make up an identity, in the order they are read.
const std::vector<const Section<P>*>& identity_tables() {
  static const std::vector<const Section<P>*> t = {
      &two_disk_point_table(), &two_disk_fidelity_table(), &two_disk_run_table(),
      &two_disk_release_table()};
  return t;
}

const Section<P>& identity_table() {
  static const Section<P> t = [] {
    Section<P> s;
    for (const auto* part : identity_tables())
      s.lift(
          *part, [](auto& p) -> auto& { return p; });
    return s;
  }();
  return t;
}

}  // namespace

const Section<P>& two_disk_point_table() {
  static const Section<P> t = [] {
    Section<P> s;
    s.number("istar", &P::istar, Range::between(1e-4, 1),
             "Dimensionless moment of inertia I* (eq 1.1)")
        .number("re", &P::re, Range::between(1, 5000), "Target Reynolds number on d_eq (eq 5.2)")
        .number("theta0", &P::theta0, Range::between(0, 90).in("degrees"), "Initial pitch")
        .number("d2", &P::d2, Range::between(0.5, 20).in("d_eq"),
                "Initial distance of the centres");
    return s;
  }();
  return t;
}

// The refined region's knobs (fidelity.refinement), part of the fidelity table.
static void add_refinement_knobs(Section<P>& s) {
  s.integer(
       "refine_levels", [](auto& p) -> auto& { return p.fidelity.refinement.levels; }, 1, 2,
       "lattice levels: 1 a uniform lattice at d_eq; 2 a box around the disks at 2 d_eq, "
       "following them, and d_eq outside (fidelity.refinement)")
      .fidelity_knob()
      .baseline(1);
  s.number(
       "refine_margin", [](auto& p) -> auto& { return p.fidelity.refinement.margin; },
       Range::between(0.5, 10),
       "fine fluid around each disk, in d_eq (and twice that behind it, its wake)")
      .fidelity_knob()
      .baseline(1.0)
      .after_read([](P& p) { p.fidelity.refinement.wake = 2 * p.fidelity.refinement.margin; });
  s.choice(
       "refine_coupling", [](auto& p) -> auto& { return p.fidelity.refinement.coupling; },
       "how populations cross the levels' interface: shifted (second order; diverged at a "
       "coarse tau of 0.5012), shifted_eq (second order, its leaving shift from the fine "
       "equilibria; ran 2 600 steps there) or linear (first order at the interface)")
      .fidelity_knob()
      .baseline("shifted");
}

const Section<P>& two_disk_fidelity_table() {
  static const Section<P> t = [] {
    Section<P> s;
    s
        .custom(params::Param<P>{
            "preset", false,
            [](const json& v, const std::string& path, P& p, const params::Units&) {
              apply_preset(fidelity_preset(params::read_text(v, path, fidelity_preset_names())), p);
            },
            nullptr,
            [](const P&) {
              return json{
                  {"enum", fidelity_preset_names()},
                  {"description",
                   "A fidelity preset (settler scene presets, docs/ACCURACY.md): survey "
                   "d_eq 6, standard 8, fine 12, finer 16, paper 31.88, refined 32 at the disks "
                   "and 16 outside; all MRT and quadratic "
                   "(rr and linear above Re / d_eq 40, each unless given), u_ref 0.04; fine "
                   "and finer store in half, the others in float; keys given beside it win."}};
            }})
        .not_identity()
        .number("deq", &P::deq, Range::between(4, 64), "Cells per equivalent diameter.")
        .fidelity_knob()
        .number("u_ref", &P::u_ref, Range::between(1e-3, 0.15),
                "Lattice velocity budget (expected fall speed).")
        .fidelity_knob();
    declare_lattice_keys(
        s, [](auto& p) -> auto& { return p.fidelity.collision; },
        [](auto& p) -> auto& { return p.fidelity.precision; },
        [](auto& p) -> auto& { return p.fidelity.interpolation; });
    s.select("collision").fidelity_knob().after_read([](P& p) { p.rr_above_cell_re = 0; });
    s.select("precision").fidelity_knob();
    s.select("interpolation").fidelity_knob().baseline("quadratic").after_read([](P& p) {
      p.linear_above_cell_re = 0;
    });
    s.boolean(
         "mrt_magic_q", [](auto& p) -> auto& { return p.fidelity.mrt_magic_q; },
         "MRT: tie s_q to tau (by trt_magic's Lambda) so that walls sit mid-link at any tau")
        .fidelity_knob()
        .baseline(false);
    s.number(
         "trt_magic", [](auto& p) -> auto& { return p.fidelity.trt_magic; },
         Range::between(0.01, 10),
         "TRT's magic parameter Lambda (MRT's too, with mrt_magic_q): 3/16 puts bounce-back walls "
         "mid-link, 1/4 is the most stable for advection")
        .fidelity_knob()
        .baseline(0.1875);
    s.number(
         "bulk_rate", [](auto& p) -> auto& { return p.fidelity.bulk_rate; },
         Range::between(0.05, 1.95),
         "MRT's energy rate s_e and rr's trace rate: the bulk viscosity (2/9)(1/rate - 1/2); "
         "0.5 keeps rr stable at a falling pair's rear surface at d_eq 16, cell Re 83")
        .fidelity_knob()
        .baseline(1.19);
    s.choice(
         "refill", [](auto& p) -> auto& { return p.fidelity.refill; },
         "a cell a moving body uncovers: neighbour (eq 2.14, the paper's) or equilibrium (no "
         "copied non-equilibrium: stable at a falling pair's rear surface near tau 1/2)")
        .fidelity_knob()
        .baseline("neighbour");
    s.choice(
         "mass_return", [](auto& p) -> auto& { return p.fidelity.mass_return; },
         "how the mass balance at a disk goes back into the fluid: rest (all in the rest "
         "population) or equilibrium (w_q of it in each direction that stays in the fluid)")
        .fidelity_knob()
        .baseline("rest");
    add_refinement_knobs(s);
    return s;
  }();
  return t;
}

const Section<P>& two_disk_run_table() {
  static const Section<P> t = [] {
    Section<P> s;
    s.integer("steps", &P::steps, 0, kMaxSteps,
              "0 (the default): three domain heights of fall at u_ref.")
        .fidelity_knob()
        .integer("checkpoint_every", &P::checkpoint_every, 1, 100000000, "")
        .not_identity()
        .integer("trajectory_every", &P::trajectory_every, 1, 1000000, "")
        .fidelity_knob();
    return s;
  }();
  return t;
}

const Section<P>& two_disk_release_table() {
  static const Section<P> t = [] {
    Section<P> s;
    s.boolean("re_control", &P::re_control,
              "Scale gravity during the fall until the leading disk is at its target Re (within "
              "3 %, or the result says off target); false: the Clift-based gravity alone, and "
              "the point lands where it falls.")
        .baseline(false)
        .boolean("tank_bottom", &P::tank_bottom,
                 "Balance the disks' buoyant weight by a uniform force on the fluid, so the "
                 "periodic column does not fall as a whole (settler's reading of the paper's "
                 "'very deep tank')")
        .baseline(false)
        .number("friction", &P::friction, Range::between(0, 10),
                "Coulomb coefficient of the disks' solid contacts (contacts.friction); 0: the "
                "paper's normal law alone")
        .baseline(0.0)
        // An identity names a perturbation only when there is one, and an until-settled rule
        // only when it is on (with its early end only when it has one): the forms jobs were
        // stored in before these keys were tables.
        .custom(params::Param<P>{
            "perturbation", false,
            [](const json& v, const std::string& path, P& p, const params::Units& u) {
              perturbation_table().read(v, path, p.perturbation, u);
            },
            [](const P& p) {
              return p.perturbation.any() ? perturbation_table().write(p.perturbation) : json();
            },
            [](const P& d) { return perturbation_table().schema(d.perturbation); }})
        .baseline({{"tilt", 0}, {"offset", 0}, {"seed", 1}})
        .custom(params::Param<P>{
            "until_settled", false,
            [](const json& v, const std::string& path, P& p, const params::Units& u) {
              until_settled_table().read(v, path, p.until_settled, u);
            },
            [](const P& p) {
              const auto& u = p.until_settled;
              if (!u.on()) return json();
              json j = {{"cap", u.cap}, {"check_every", u.check_every}};
              if (u.least < 1) j["least"] = u.least, j["confidence"] = u.confidence;
              return j;
            },
            [](const P& d) { return until_settled_table().schema(d.until_settled); }})
        .baseline({{"cap", 0}});
    return s;
  }();
  return t;
}

json identity_of(const P& p) {
  json out = json::object();
  for (const auto& q : identity_table().params()) {
    if (!q.identity || !q.write) continue;
    json w = q.write(p);
    if (w.is_null()) continue;
    w = normalised_all(w);
    if (q.baseline && w == normalised_all(*q.baseline)) continue;
    out[q.key] = std::move(w);
  }
  return out;  // object keys sorted: canonical
}

P from_identity(const json& identity) {
  P p;
  p.rr_above_cell_re = p.linear_above_cell_re = 0;  // an identity names what the job ran
  for (const auto& q : identity_table().params())
    if (q.baseline && q.read) q.read(*q.baseline, "params." + q.key, p, {});
  identity_table().read(identity, "params", p);
  return p;
}

std::vector<std::string> two_disk_fidelity_keys() {
  std::vector<std::string> out;
  for (const auto& q : identity_table().params())
    if (q.identity && q.fidelity) out.push_back(q.key);
  return out;
}

void resolve_low_viscosity(P& p) {
  const double cell_re = p.re / p.deq;
  if (p.rr_above_cell_re > 0 && cell_re > p.rr_above_cell_re)
    p.fidelity.collision = lattice::CollisionKind::rr;
  if (p.linear_above_cell_re > 0 && cell_re > p.linear_above_cell_re)
    p.fidelity.interpolation = coupling::Interpolation::linear;
  p.rr_above_cell_re = p.linear_above_cell_re = 0;
}

void apply_preset(const FidelityPreset& preset, P& p) {
  p.deq = preset.deq;
  p.u_ref = preset.u_ref;
  apply_preset(preset, p.fidelity);
}

}  // namespace settler::scene
