// Scene documents: the tables of their keys (common/param_table.hpp), reading with named
// errors, SI conversion, writing, and the JSON Schema (see scene.hpp).
#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "scene/presets.hpp"
#include "scene/two_disk.hpp"  // ValidityLimits

namespace settler::scene {

using body::Vec3;
using nlohmann::json;
using params::Param;
using params::Quantity;
using params::Range;
using params::refuse;
using params::Section;
using params::Units;

namespace {

const char* kFaceNames[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
// Body names become column and dataset names in the outputs.
const char* kBodyNamePattern = "^[A-Za-z0-9_-]+$";

json vec3_schema(const std::string& description = "") {
  json s = {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}};
  if (!description.empty()) s["description"] = description;
  return s;
}

// --- bodies ---------------------------------------------------------------------------------

body::Quat orientation_from(const json& o, const std::string& path) {
  if (o.is_array()) {
    if (o.size() != 4 ||
        !std::all_of(o.begin(), o.end(), [](const json& x) { return x.is_number(); }))
      refuse(path, "a quaternion is an array of four numbers [w, x, y, z]");
    body::Quat q(o[0].get<double>(), o[1].get<double>(), o[2].get<double>(), o[3].get<double>());
    if (!(q.norm() > 1e-12) || !q.coeffs().allFinite()) refuse(path, "quaternion must be non-zero");
    return q.normalized();
  }
  if (!o.is_object()) refuse(path, "a quaternion [w, x, y, z] or {\"axis\", \"angle_deg\"}");
  params::only_keys(o, path, {"axis", "angle_deg"});
  const Vec3 axis =
      o.contains("axis") ? params::read_vec3(o["axis"], path + ".axis") : Vec3::UnitX();
  if (!(axis.norm() > 0)) refuse(path + ".axis", "must not be zero");
  const double angle =
      o.contains("angle_deg")
          ? params::read_number(o["angle_deg"], path + ".angle_deg", Range::between(-360, 360))
          : 0.0;
  return body::Quat(Eigen::AngleAxisd(angle * std::numbers::pi / 180, axis.normalized()));
}

const Section<BodySpec>& shape_table() {
  static const Section<BodySpec> t = [] {
    Section<BodySpec> s;
    s.text("kind", &BodySpec::shape, "", {"cylinder", "sphere"})
        .number("diameter", &BodySpec::diameter, Range::above(0), "", Quantity::length)
        .number("length", &BodySpec::length, Range::above(0),
                "cylinders: thickness l_c along the axis (body z)", Quantity::length)
        .require("diameter")
        .describe("length", {{"default", nullptr}});
    return s;
  }();
  return t;
}

const Section<BodySpec>& body_table() {
  static const Section<BodySpec> t = [] {
    Section<BodySpec> s;
    s.text("name", &BodySpec::name, "Unique; default body<i>")
        .object(
            "shape", [](auto& b) -> auto& { return b; }, shape_table())
        .number("density", &BodySpec::density, Range::above(0), "lattice: rho_s/rho_f; si: kg/m^3",
                Quantity::density)
        .vec3(
            "position", [](auto& b) -> auto& { return b.initial.position; }, "", Quantity::position)
        .custom(Param<BodySpec>{
            "orientation", false,
            [](const json& v, const std::string& path, BodySpec& b, const Units&) {
              b.initial.orientation = orientation_from(v, path);
            },
            [](const BodySpec& b) {
              const auto& q = b.initial.orientation;
              return json::array({q.w(), q.x(), q.y(), q.z()});
            },
            [](const BodySpec&) {
              return json{{"description",
                           "Body to world: a quaternion [w, x, y, z] or an axis and an angle."},
                          {"oneOf",
                           {{{"type", "array"},
                             {"items", {{"type", "number"}}},
                             {"minItems", 4},
                             {"maxItems", 4}},
                            {{"type", "object"},
                             {"additionalProperties", false},
                             {"properties",
                              {{"axis", vec3_schema()}, {"angle_deg", {{"type", "number"}}}}}}}}};
            }})
        .vec3(
            "velocity", [](auto& b) -> auto& { return b.initial.velocity; }, "", Quantity::velocity)
        .vec3(
            "angular_velocity", [](auto& b) -> auto& { return b.initial.angular_velocity; }, "",
            Quantity::rate)
        .choice("motion", &BodySpec::motion,
                "prescribed: constant velocities from the initial pose")
        .require("shape")
        .require("density")
        .require("position")
        .describe("name", {{"pattern", kBodyNamePattern}});
    return s;
  }();
  return t;
}

// --- fidelity, contacts, output -------------------------------------------------------------

const Section<Refinement>& refinement_table() {
  static const Section<Refinement> t = [] {
    Section<Refinement> s(
        "Refinement (issue 36): the scene is written at the resolution at the bodies; with 2 "
        "levels a coarse lattice of half that resolution covers the box and a fine one a box "
        "around the bodies that follows them.");
    s.integer("levels", &Refinement::levels, 1, 2,
              "1: a uniform lattice; 2: a fine box at the bodies")
        .number("margin", &Refinement::margin, Range::between(0.5, 10),
                "fine fluid around each body, in its volume-equivalent diameters")
        .number("wake", &Refinement::wake, Range::between(0, 20),
                "more fine fluid behind each body (against gravity), in the same unit")
        .choice("coupling", &Refinement::coupling,
                "how populations cross the levels' interface: shifted (second order), "
                "shifted_eq (second order; ran 2 600 steps at a coarse tau of 0.5012 where "
                "shifted diverged at 1 940), linear or plain (refine/two_level.hpp)");
    return s;
  }();
  return t;
}

const Section<Fidelity>& fidelity_table() {
  static const Section<Fidelity> t = [] {
    Section<Fidelity> s;
    s.custom(Param<Fidelity>{"preset", false, nullptr, nullptr, [](const Fidelity&) {
                               return json{{"enum", fidelity_preset_names()},
                                           {"description",
                                            "A fidelity preset (docs/ACCURACY.md): the defaults "
                                            "of collision, precision and interpolation; keys "
                                            "given beside it win."}};
                             }});
    declare_lattice_keys(s, &Fidelity::collision, &Fidelity::precision, &Fidelity::interpolation);
    s.boolean("mrt_magic_q", &Fidelity::mrt_magic_q,
              "MRT: tie s_q to tau (by trt_magic's Lambda) so that walls sit mid-link at any "
              "tau")
        .number("trt_magic", &Fidelity::trt_magic, Range::between(0.01, 10),
                "TRT's magic parameter Lambda (MRT's too, with mrt_magic_q): 3/16 puts "
                "bounce-back walls mid-link, 1/4 is the most stable for advection")
        .number("bulk_rate", &Fidelity::bulk_rate, Range::between(0.05, 1.95),
                "MRT's energy rate s_e and rr's trace rate: the bulk viscosity (2/9)(1/rate - "
                "1/2); lower damps compression more")
        .choice("refill", &Fidelity::refill,
                "a cell a moving body uncovers: neighbour (eq 2.14: the equilibrium at the wall "
                "velocity plus the non-equilibrium of the fluid neighbour along the outward "
                "normal) or equilibrium (that equilibrium alone)")
        .choice("momentum_exchange", &Fidelity::exchange,
                "the force on a body from its links: galilean (Wen et al. 2014, the paper's) or "
                "conventional (Ladd's)")
        .boolean("force_averaging", &Fidelity::force_averaging,
                 "move a body by the mean of this step's and the last step's fluid force (damps "
                 "the added-mass instability of light bodies)")
        .integer("impulse_relaxation", &Fidelity::impulse_relaxation, 1, 1000,
                 "steps over which the momentum of covered and uncovered cells reaches the body")
        .choice("cover_impulses", &Fidelity::cover_impulses,
                "momentum of covered and uncovered cells to the body: auto is on for the "
                "conventional exchange, off for the Galilean-invariant one")
        .number("max_surface_speed", &Fidelity::max_surface_speed,
                Range::between(1e-3, 1).in("cells per step"),
                "the fastest a body's surface may move: a run past it stops (diverged)")
        .boolean("conserve_mass", &Fidelity::conserve_mass,
                 "put back, around a moving body, the fluid mass its covering and refilling "
                 "take (off: the fluid loses mass with every cell a body travels)")
        .choice("mass_return", &Fidelity::mass_return,
                "how conserve_mass puts the mass back, without momentum: rest (all in the rest "
                "population, off equilibrium in pressure) or equilibrium (w_q of it in each "
                "direction that stays in the fluid)")
        .object("refinement", &Fidelity::refinement, refinement_table());
    return s;
  }();
  return t;
}

Param<Contacts> layers_param(const char* key, contact::Layers Contacts::*m) {
  return {key, false,
          [m](const json& v, const std::string& path, Contacts& c, const Units&) {
            const Vec3 x = params::read_vec3(v, path);
            const contact::Layers l{x[0], x[1], x[2]};
            if (!(l.eps0 > l.eps1 && l.eps1 > 0 && l.eps2 < 0))
              refuse(path, "needs eps0 > eps1 > 0 > eps2");
            c.*m = l;
          },
          [m](const Contacts& c) {
            return json::array({(c.*m).eps0, (c.*m).eps1, (c.*m).eps2});
          },
          [m](const Contacts& d) {
            json s =
                vec3_schema("[eps0, eps1, eps2] in units of the body size: eps0 > eps1 > 0 > eps2");
            s["default"] = json::array({(d.*m).eps0, (d.*m).eps1, (d.*m).eps2});
            return s;
          }};
}

const Section<Contacts>& contacts_table() {
  static const Section<Contacts> t = [] {
    Section<Contacts> s(
        "Lubrication and solid contact between bodies and with walls (docs/CONTACTS.md): the "
        "effect 'contacts', which sub-steps the bodies within each fluid step.");
    s.choice("mode", &Contacts::mode,
             "auto: on when a body can come within the model's reach of a wall or another body "
             "during the run (a free body in a box with walls always can)")
        .boolean("lubrication", &Contacts::lubrication, "")
        .boolean("solid_contact", &Contacts::solid_contact, "")
        .number("restitution", &Contacts::restitution, Range::above(0).up_to(1), "e_d")
        .number("contact_steps", &Contacts::contact_steps,
                Range::between(1e-3, 1e4).in("fluid steps"), "")
        .number("friction", &Contacts::friction, Range::between(0, 10),
                "Coulomb coefficient mu of a solid contact, with a tangential spring of 2/7 the "
                "normal stiffness (docs/CONTACTS.md); 0: none, the paper's normal law alone")
        .number("lubrication_scale", &Contacts::lubrication_scale, Range::between(0, 1000),
                "a diagnostic: the lubrication and squeeze film computed with this multiple of "
                "the fluid's viscosity (1: the physical one), to ask what more resistance in a "
                "gap does (docs/VALIDATION.md)")
        .number("handoff_body", &Contacts::handoff_body, Range::between(0, 100).in("cells"),
                "the gap between two bodies below which lubrication adds what the lattice no "
                "longer resolves; 0: the paper's eps0 of layers_body (in body sizes)")
        .number("handoff_wall", &Contacts::handoff_wall, Range::between(0, 100).in("cells"),
                "the same for a body and a wall; 0: the paper's eps0 of layers_wall")
        .number("handoff_face", &Contacts::handoff_face, Range::between(0, 100).in("cells"),
                "the mean gap below which a disk's face closing parallel on another face or a "
                "wall gets the squeeze film on their overlap; 0: none (the paper's sphere law "
                "alone)")
        .custom(layers_param("layers_body", &Contacts::body_layers))
        .custom(layers_param("layers_wall", &Contacts::wall_layers));
    return s;
  }();
  return t;
}

const Section<ReynoldsControl>& reynolds_control_table() {
  static const Section<ReynoldsControl> t = [] {
    Section<ReynoldsControl> s(
        "Reach a target Reynolds number by scaling gravity (docs/SCENES.md): quickly during the "
        "early fall, slowly (or not at all) after; the viscosity, and so tau, stay as given.");
    s.number("target", &ReynoldsControl::target, Range::between(0, 1e5),
             "Re = u length / nu of the lowest free body; 0: off, gravity as given")
        .number("length", &ReynoldsControl::length, Range::between(0, 1e5).in("cells (m in SI)"),
                "0: the volume-equivalent diameter of the lowest free body at release",
                Quantity::length)
        .number("fast_until", &ReynoldsControl::fast_until, Range::between(0, 1),
                "share of the run's steps with a correction every block (the classifier's "
                "window opens at half)")
        .number("block", &ReynoldsControl::block, Range::between(0.1, 100),
                "lengths of fall at the target speed between two corrections")
        .number("window_block", &ReynoldsControl::window_block, Range::between(0, 1000),
                "the same after fast_until, long enough not to follow a swing; 0: gravity held")
        .number("window_band", &ReynoldsControl::window_band, Range::between(0, 1),
                "after fast_until gravity stays within this share of its value then; 0: no "
                "bound")
        .number("gain", &ReynoldsControl::gain, Range::between(0.05, 3),
                "each correction scales gravity by (drag / weight) (u_target / u)^gain: the "
                "weight a steady drag D ~ u^gain needs at the target speed")
        .number("tolerance", &ReynoldsControl::tolerance, Range::between(1e-4, 1),
                "|Re / target - 1| within which a finished run is on target");
    return s;
  }();
  return t;
}

const Section<Output>& output_table() {
  static const Section<Output> t = [] {
    Section<Output> s;
    s.integer("trajectory_every", &Output::trajectory_every, 1, 1 << 30, "")
        .integer("fields_every", &Output::fields_every, 0, 1 << 30, "0: no field snapshots")
        .boolean("volume", &Output::volume, "")
        .custom(Param<Output>{
            "slices", false,
            [](const json& list, const std::string& path, Output& o, const Units&) {
              if (!list.is_array()) refuse(path, "must be an array");
              o.slices.clear();
              for (std::size_t i = 0; i < list.size(); ++i) {
                const std::string at = fmt::format("{}[{}]", path, i);
                if (!list[i].is_object()) refuse(at, "must be an object");
                params::only_keys(list[i], at, {"axis", "index"});
                io::SliceSpec spec;
                spec.axis =
                    list[i].contains("axis")
                        ? params::read_text(list[i]["axis"], at + ".axis", {"x", "y", "z"})[0] - 'x'
                        : 0;
                // -1: the middle, once the domain is known (checked against it there too).
                spec.index =
                    list[i].contains("index")
                        ? int(params::read_integer(list[i]["index"], at + ".index", 0, 4095))
                        : -1;
                o.slices.push_back(spec);
              }
            },
            [](const Output& o) {
              json out = json::array();
              for (const auto& sl : o.slices)
                out.push_back({{"axis", std::string(1, char('x' + sl.axis))}, {"index", sl.index}});
              return out;
            },
            [](const Output&) {
              return json{{"type", "array"},
                          {"items",
                           {{"type", "object"},
                            {"additionalProperties", false},
                            {"properties",
                             {{"axis", {{"enum", {"x", "y", "z"}}, {"default", "x"}}},
                              {"index",
                               {{"type", "integer"},
                                {"minimum", 0},
                                {"description", "default: the middle"}}}}}}}};
            }});
    return s;
  }();
  return t;
}

// --- the whole document ---------------------------------------------------------------------

// The units block and the fluid give the conversion; read before anything converted.
Units units_of(const json& doc) {
  Units u;
  if (!doc.contains("units")) return u;
  const json& un = doc["units"];
  if (!un.is_object()) refuse("scene.units", "must be an object");
  params::only_keys(un, "scene.units", {"system", "dx", "tau"});
  u.si = un.contains("system") &&
         params::read_text(un["system"], "scene.units.system", {"lattice", "si"}) == "si";
  if (!u.si) {
    if (un.contains("dx") || un.contains("tau"))
      refuse("scene.units", "dx and tau belong to \"system\": \"si\"");
    return u;
  }
  auto required = [&](const json& obj, const std::string& path, const char* key, Range r) {
    if (!obj.contains(key))
      refuse(path + "." + key, fmt::format("missing (a number: {})", r.allowed()));
    return params::read_number(obj[key], path + "." + key, r);
  };
  u.dx = required(un, "scene.units", "dx", Range::above(0).up_to(1e6).in("metres per cell"));
  const double tau = required(un, "scene.units", "tau", Range::above(0.5).up_to(10));
  if (!doc.contains("fluid")) refuse("scene.fluid", "missing");
  const json& fl = doc["fluid"];
  if (!fl.is_object()) refuse("scene.fluid", "must be an object");
  const double nu_si =
      required(fl, "scene.fluid", "viscosity", Range::above(0).up_to(1e6).in("m^2/s"));
  u.rho = required(fl, "scene.fluid", "density", Range::above(0).up_to(1e9).in("kg/m^3"));
  u.dt = u.dx * u.dx * lattice::viscosity_from_tau(tau) / nu_si;
  return u;
}

// "si_frame": written for scenes read from SI (what scene.json keeps of the conversion), read
// back as a record; a lattice document without it has none.
Param<Scene> si_frame_param() {
  return {
      "si_frame", false,
      [](const json& v, const std::string& path, Scene& s, const Units&) {
        if (!v.is_object()) refuse(path, "must be an object");
        params::only_keys(v, path,
                          {"dx_m", "dt_s", "density_kg_m3", "mass_unit_kg", "size_requested_m",
                           "size_simulated_m"});
        s.si.on = true;
        s.si.dx = params::read_number(v.value("dx_m", json(1.0)), path + ".dx_m", Range::above(0));
        s.si.dt = params::read_number(v.value("dt_s", json(1.0)), path + ".dt_s", Range::above(0));
        s.si.density = params::read_number(v.value("density_kg_m3", json(1.0)),
                                           path + ".density_kg_m3", Range::above(0));
        if (v.contains("size_requested_m"))
          s.si.size_requested =
              params::read_vec3(v["size_requested_m"], path + ".size_requested_m");
      },
      [](const Scene& s) -> json {
        if (!s.si.on) return nullptr;
        const auto& f = s.si;
        return {{"dx_m", f.dx},
                {"dt_s", f.dt},
                {"density_kg_m3", f.density},
                {"mass_unit_kg", f.mass_unit()},
                {"size_requested_m",
                 {f.size_requested.x(), f.size_requested.y(), f.size_requested.z()}},
                {"size_simulated_m", {f.dx * s.shape.nx, f.dx * s.shape.ny, f.dx * s.shape.nz}}};
      },
      [](const Scene&) {
        return json{{"type", "object"},
                    {"description",
                     "Written, not to be given: for a scene read from SI, the conversion "
                     "(metres per cell, seconds per step, the fluid's density, kg per lattice "
                     "mass unit) and the box asked for and simulated, in metres."}};
      }};
}

Param<Scene> domain_param() {
  return {"domain", true,
          [](const json& dom, const std::string& path, Scene& s, const Units& u) {
            if (!dom.is_object()) refuse(path, "must be an object");
            params::only_keys(dom, path, {"cells", "size"});
            std::array<int, 3> n{};
            if (dom.contains("cells") == dom.contains("size"))
              refuse(path, "give either cells (lattice) or size (SI metres)");
            if (dom.contains("cells")) {
              const json& c = dom["cells"];
              if (!c.is_array() || c.size() != 3)
                refuse(path + ".cells", "must be three integers [nx, ny, nz]");
              for (int k = 0; k < 3; ++k) {
                if (!c[k].is_number_integer() || c[k].get<long>() < 4 || c[k].get<long>() > 4096)
                  refuse(fmt::format("{}.cells[{}]", path, k),
                         "allowed: an integer from 4 to 4096");
                n[k] = c[k].get<int>();
              }
            } else {
              if (!u.si) refuse(path + ".size", "needs \"units\": {\"system\": \"si\", ...}");
              const Vec3 size = params::read_vec3(dom["size"], path + ".size");
              s.si.size_requested = size;
              for (int k = 0; k < 3; ++k) {
                n[k] = int(std::lround(u.to_lattice(Quantity::length, size[k])));
                if (n[k] < 4 || n[k] > 4096)
                  refuse(fmt::format("{}.size[{}]", path, k),
                         fmt::format("{} m is {} cells at dx = {} m (allowed: 4 to 4096 cells)",
                                     size[k], n[k], u.dx));
              }
            }
            s.shape = {n[0], n[1], n[2]};
          },
          [](const Scene& s) {
            return json{{"cells", {s.shape.nx, s.shape.ny, s.shape.nz}}};
          },
          [](const Scene&) {
            return json{{"type", "object"},
                        {"additionalProperties", false},
                        {"properties",
                         {{"cells",
                           {{"type", "array"},
                            {"items", {{"type", "integer"}, {"minimum", 4}, {"maximum", 4096}}},
                            {"minItems", 3},
                            {"maxItems", 3}}},
                          {"size",
                           {{"type", "array"},
                            {"items", {{"type", "number"}, {"exclusiveMinimum", 0}}},
                            {"minItems", 3},
                            {"maxItems", 3},
                            {"description", "si only, metres"}}}}}};
          }};
}

// fluid.acceleration and fluid.velocity, converted from SI like gravity and a body's velocity,
// and held to the lattice's limits: its uniform force (FluidLattice::set_uniform_force) and
// its Mach number (check_validity's mach_max), on the start already.
void read_fluid_motion(const json& fl, const std::string& path, Scene& s, const Units& u) {
  const auto vec = [&](const char* key, Quantity q) {
    body::Vec3 v = body::Vec3::Zero();
    if (!fl.contains(key)) return v;
    v = params::read_vec3(fl[key], path + "." + key);
    for (int k = 0; k < 3; ++k) v[k] = u.to_lattice(q, v[k]);
    return v;
  };
  s.fluid_acceleration = vec("acceleration", Quantity::acceleration);
  s.fluid_velocity = vec("velocity", Quantity::velocity);
  if (!(s.fluid_acceleration.cwiseAbs().maxCoeff() < 1e-2))
    refuse(path + ".acceleration", fmt::format("{:.3g} in lattice units: each component below 1e-2",
                                               s.fluid_acceleration.cwiseAbs().maxCoeff()));
  const double mach = s.fluid_velocity.norm() * std::sqrt(3.0);  // c_s = 1/sqrt(3) cells a step
  if (!(mach <= ValidityLimits{}.mach_max))
    refuse(path + ".velocity",
           fmt::format("Ma {:.3g} ({:.3g} cells per step): at most Ma {} (check_validity's limit: "
                       "the lattice is compressible beyond)",
                       mach, s.fluid_velocity.norm(), ValidityLimits{}.mach_max));
}

Param<Scene> fluid_param() {
  return {"fluid", true,
          [](const json& fl, const std::string& path, Scene& s, const Units& u) {
            if (!fl.is_object()) refuse(path, "must be an object");
            params::only_keys(fl, path, {"viscosity", "density", "acceleration", "velocity"});
            if (!fl.contains("viscosity")) refuse(path + ".viscosity", "missing (a number: > 0)");
            if (u.si) {
              // nu_SI dt / dx^2: the lattice viscosity that tau gave, by the choice of dt.
              s.viscosity = params::read_number(fl["viscosity"], path + ".viscosity",
                                                Range::above(0).up_to(1e6)) *
                            u.dt / (u.dx * u.dx);
            } else {
              s.viscosity = params::read_number(fl["viscosity"], path + ".viscosity",
                                                Range::above(0).up_to(10).in("lattice units"));
              if (fl.contains("density") &&
                  params::read_number(fl["density"], path + ".density", Range::any()) != 1)
                refuse(path + ".density", "must be 1 (lattice units)");
            }
            read_fluid_motion(fl, path, s, u);
          },
          [](const Scene& s) {
            // Zero by default: a job's scene identity leaves out what equals the default scene's,
            // so scenes written before these keys existed keep their hashes.
            const auto& a = s.fluid_acceleration;
            const auto& v = s.fluid_velocity;
            return json{{"viscosity", s.viscosity},
                        {"density", 1.0},
                        {"acceleration", {a.x(), a.y(), a.z()}},
                        {"velocity", {v.x(), v.y(), v.z()}}};
          },
          [](const Scene&) {
            return json{
                {"type", "object"},
                {"description",
                 "The fluid: its kinematic viscosity (so tau), and a uniform force and velocity"},
                {"additionalProperties", false},
                {"required", {"viscosity"}},
                {"properties",
                 {{"viscosity", {{"type", "number"}, {"exclusiveMinimum", 0}}},
                  {"density",
                   {{"type", "number"}, {"description", "lattice: 1; si: kg/m^3 (required)"}}},
                  {"acceleration",
                   vec3_schema("a uniform force per unit mass on the fluid cells only (lattice or "
                               "m/s^2; each component below 1e-2 in lattice units): drives a "
                               "channel or an array; bodies do not feel it")},
                  {"velocity", vec3_schema("the fluid's uniform velocity at the start (lattice or "
                                           "m/s; at most Ma 0.3)")}}}};
          }};
}

// A face: a kind's name, or {"kind", "velocity" (walls and inlets), "delta_rho" (outlets)}.
void read_face(const json& v, const std::string& path, int f, Scene& s, const Units& u) {
  const std::vector<std::string> kinds = {"periodic", "wall", "velocity_inlet", "pressure_outlet",
                                          "outflow"};
  FaceFlow flow;
  std::string kind;
  if (v.is_object()) {
    params::only_keys(v, path, {"kind", "velocity", "delta_rho"});
    if (!v.contains("kind")) refuse(path + ".kind", "missing");
    kind = params::read_text(v["kind"], path + ".kind", kinds);
    if (v.contains("velocity")) {
      if (kind != "wall" && kind != "velocity_inlet")
        refuse(path + ".velocity", "only a wall or a velocity_inlet has a velocity");
      const Vec3 x = params::read_vec3(v["velocity"], path + ".velocity");
      for (int k = 0; k < 3; ++k) flow.velocity[k] = u.to_lattice(Quantity::velocity, x[k]);
    }
    if (v.contains("delta_rho")) {
      if (kind != "pressure_outlet")
        refuse(path + ".delta_rho", "only a pressure_outlet has a delta_rho");
      flow.delta_rho =
          params::read_number(v["delta_rho"], path + ".delta_rho", Range::between(-0.1, 0.1));
    }
  } else {
    kind = params::read_text(v, path, kinds);
  }
  const auto k = enum_from_name<lattice::FaceKind>(kind, kFaceNames[f]);
  const int axis = f / 2;
  const double inward = f % 2 == 0 ? 1 : -1;  // the face's normal into the box
  const double normal = flow.velocity[axis] * inward;
  if (k == lattice::FaceKind::wall && flow.velocity[axis] != 0)
    refuse(path + ".velocity",
           fmt::format("a wall moves along itself only: the {} component must be 0", "xyz"[axis]));
  if (k == lattice::FaceKind::velocity_inlet) {
    if (!(normal > 0))
      refuse(path + ".velocity", fmt::format("an inlet's velocity must point into the box ({}{})",
                                             inward > 0 ? "+" : "-", "xyz"[axis]));
    const double speed = std::hypot(flow.velocity[0], flow.velocity[1], flow.velocity[2]);
    if (speed > 0.2)
      refuse(path + ".velocity",
             fmt::format("{:.3g} cells per step (allowed: up to 0.2; the lattice is weakly "
                         "compressible, keep it below 0.1)",
                         speed));
  }
  s.faces[f] = k;
  s.face_flow[f] = flow;
}

Param<Scene> boundaries_param() {
  return {
      "boundaries", false,
      [](const json& bd, const std::string& path, Scene& s, const Units& u) {
        if (!bd.is_object()) refuse(path, "must be an object");
        params::only_keys(bd, path, {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"});
        for (int f = 0; f < 6; ++f)
          if (bd.contains(kFaceNames[f]))
            read_face(bd[kFaceNames[f]], path + "." + kFaceNames[f], f, s, u);
        for (int axis = 0; axis < 3; ++axis)
          if ((s.faces[2 * axis] == lattice::FaceKind::periodic) !=
              (s.faces[2 * axis + 1] == lattice::FaceKind::periodic))
            refuse(fmt::format("{}.{}", path, kFaceNames[2 * axis]),
                   fmt::format("periodic on one side only; make {} and {} both periodic or neither",
                               kFaceNames[2 * axis], kFaceNames[2 * axis + 1]));
      },
      [](const Scene& s) {
        json faces;
        for (int f = 0; f < 6; ++f) {
          const FaceFlow& flow = s.face_flow[f];
          if (flow.empty()) {
            faces[kFaceNames[f]] = name_of(s.faces[f]);
            continue;
          }
          json face = {{"kind", name_of(s.faces[f])}};
          if (flow.velocity != lattice::Vec3{}) face["velocity"] = flow.velocity;
          if (flow.delta_rho != 0) face["delta_rho"] = flow.delta_rho;
          faces[kFaceNames[f]] = face;
        }
        return faces;
      },
      [](const Scene&) {
        const json kinds = {"periodic", "wall", "velocity_inlet", "pressure_outlet", "outflow"};
        const json face = {
            {"oneOf",
             {{{"enum", kinds}},
              {{"type", "object"},
               {"additionalProperties", false},
               {"required", {"kind"}},
               {"properties",
                {{"kind", {{"enum", kinds}}},
                 {"velocity",
                  vec3_schema("wall: its velocity along itself (a moving wall); velocity_inlet: "
                              "the inflow, pointing into the box (cells per step, or m/s)")},
                 {"delta_rho",
                  {{"type", "number"},
                   {"minimum", -0.1},
                   {"maximum", 0.1},
                   {"description",
                    "pressure_outlet: the density offset at the face, p = cs^2 delta_rho"}}}}}}}},
            {"default", "periodic"}};
        json props;
        for (const char* f : kFaceNames) props[f] = face;
        return json{{"type", "object"},
                    {"additionalProperties", false},
                    {"description",
                     "Per face: a kind, or {kind, velocity | delta_rho}; opposite faces are both "
                     "periodic or neither."},
                    {"properties", props}};
      }};
}

Param<Scene> bodies_param() {
  return {"bodies", false,
          [](const json& list, const std::string& path, Scene& s, const Units& u) {
            if (!list.is_array()) refuse(path, "must be an array");
            std::set<std::string> names;
            const int n[3] = {s.shape.nx, s.shape.ny, s.shape.nz};
            for (std::size_t i = 0; i < list.size(); ++i) {
              const std::string at = fmt::format("{}[{}]", path, i);
              BodySpec spec;
              body_table().read(list[i], at, spec, u);
              if (spec.name.empty()) spec.name = fmt::format("body{}", i);
              if (!std::regex_match(spec.name, std::regex(kBodyNamePattern)))
                refuse(at + ".name",
                       fmt::format("'{}' (allowed: letters, digits, _ and -)", spec.name));
              if (!names.insert(spec.name).second)
                refuse(at + ".name", "'" + spec.name + "' is used twice");
              const json& shape = list[i]["shape"];
              if (spec.shape == "cylinder" && !shape.contains("length"))
                refuse(at + ".shape.length", "missing (a number: > 0)");
              if (spec.shape == "sphere" && shape.contains("length"))
                refuse(at + ".shape.length", "a sphere has no length");
              if (spec.shape == "sphere") spec.length = 0;
              for (int k = 0; k < 3; ++k)
                if (spec.initial.position[k] < 0 || spec.initial.position[k] > n[k])
                  refuse(at + ".position", fmt::format("outside the domain along {}", "xyz"[k]));
              s.bodies.push_back(spec);
            }
          },
          [](const Scene& s) {
            json out = json::array();
            for (const auto& b : s.bodies) {
              json j = body_table().write(b);
              if (b.shape != "cylinder") j["shape"].erase("length");
              out.push_back(j);
            }
            return out;
          },
          [](const Scene&) {
            return json{{"type", "array"}, {"items", body_table().schema(BodySpec{})}};
          }};
}

// The version key, the units (written as lattice: a document read in SI is converted),
// the fidelity (a preset, then its keys) and the builder's free-form parameters.
Param<Scene> scene_version_param() {
  return Param<Scene>{"settler_scene", true,
                      [](const json& v, const std::string& path, Scene&, const Units&) {
                        if (!v.is_number_integer() || v.get<long>() != 1)
                          refuse(path, "must be 1 (the version of the scene document)");
                      },
                      [](const Scene&) { return json(1); },
                      [](const Scene&) {
                        return json{{"const", 1}};
                      }};
}

Param<Scene> units_param() {
  return Param<Scene>{
      "units", false, nullptr,
      [](const Scene&) {
        return json{{"system", "lattice"}};
      },
      [](const Scene&) {
        return json{{"type", "object"},
                    {"additionalProperties", false},
                    {"properties",
                     {{"system", {{"enum", {"lattice", "si"}}, {"default", "lattice"}}},
                      {"dx",
                       {{"type", "number"},
                        {"exclusiveMinimum", 0},
                        {"description", "si: metres per cell"}}},
                      {"tau",
                       {{"type", "number"},
                        {"exclusiveMinimum", 0.5},
                        {"maximum", 10},
                        {"description",
                         "si: relaxation time; fixes the time step through the viscosity"}}}}}};
      }};
}

Param<Scene> scene_fidelity_param() {
  return Param<Scene>{
      "fidelity", false,
      [](const json& v, const std::string& path, Scene& s, const Units& u) {
        if (!v.is_object()) refuse(path, "must be an object");
        // A preset gives the defaults of its keys (its d_eq is the builders'
        // business).
        if (v.contains("preset")) {
          const auto names = fidelity_preset_names();
          apply_preset(fidelity_preset(params::read_text(v["preset"], path + ".preset", names)),
                       s.fidelity);
        }
        fidelity_table().read(v, path, s.fidelity, u);
      },
      [](const Scene& s) { return fidelity_table().write(s.fidelity); },
      [](const Scene& d) { return fidelity_table().schema(d.fidelity); }};
}

Param<Scene> parameters_param() {
  return Param<Scene>{"parameters", false,
                      [](const json& v, const std::string& path, Scene& s, const Units&) {
                        if (!v.is_object()) refuse(path, "must be an object");
                        s.parameters = v;
                      },
                      [](const Scene& s) { return s.parameters; },
                      [](const Scene&) {
                        return json{
                            {"type", "object"},
                            {"description",
                             "Free-form: the inputs of the builder that made the scene (I*, Re, "
                             "theta0, d2, ...)."}};
                      }};
}

const Section<Scene>& scene_table() {
  static const Section<Scene> run = [] {
    Section<Scene> s;
    s.integer("steps", &Scene::steps, 1, std::int64_t(1) << 40,
              "the run's length; with until_settled on, the least")
        .object("until_settled", &Scene::until_settled, until_settled_table())
        .require("steps");
    return s;
  }();
  static const Section<Scene> checkpoint = [] {
    Section<Scene> s;
    s.integer("every", &Scene::checkpoint_every, 0, std::int64_t(1) << 40, "0: no checkpoints");
    return s;
  }();
  static const Section<Scene> t = [] {
    Section<Scene> s(
        "Everything one run needs. Lattice units by default (cells, steps, rho_f = 1); with "
        "units.system = si, lengths are metres, velocities m/s, gravity m/s^2, the fluid's "
        "viscosity m^2/s and densities kg/m^3, converted on reading as paper Appendix B does "
        "(docs/SCENES.md). Unknown fields are errors.");
    s.custom(scene_version_param())
        .text("name", &Scene::name, "")
        .custom(si_frame_param())
        .custom(units_param())
        .custom(domain_param())
        .custom(fluid_param())
        .custom(boundaries_param())
        .vec3("gravity", &Scene::gravity, "the acceleration of gravity on the bodies",
              Quantity::acceleration)
        .boolean("tank_bottom", &Scene::tank_bottom,
                 "Balance the bodies' buoyant weight by a uniform upward force on the fluid, as "
                 "a deep tank's bottom would.")
        .custom(bodies_param())
        .custom(scene_fidelity_param())
        .object("contacts", &Scene::contacts, contacts_table())
        .object("reynolds_control", &Scene::reynolds_control, reynolds_control_table())
        .object("perturbation", &Scene::perturbation, perturbation_table())
        .group("run", run)
        .group("checkpoint", checkpoint)
        .object("output", &Scene::output, output_table())
        .custom(parameters_param())
        .require("run");
    return s;
  }();
  return t;
}

}  // namespace

Scene scene_from_json(const json& doc) {
  if (!doc.is_object()) refuse("scene", "must be an object");
  if (!doc.contains("settler_scene")) refuse("scene.settler_scene", "missing (use 1)");
  const Units u = units_of(doc);
  Scene s;
  scene_table().read(doc, "scene", s, u);
  if (u.si) {
    s.si.on = true;
    s.si.dx = u.dx, s.si.dt = u.dt, s.si.density = u.rho;
    if (s.si.size_requested == Vec3::Zero())  // the box given in cells
      s.si.size_requested = u.dx * Vec3(s.shape.nx, s.shape.ny, s.shape.nz);
  }
  const int n[3] = {s.shape.nx, s.shape.ny, s.shape.nz};
  for (std::size_t i = 0; i < s.output.slices.size(); ++i) {
    auto& sl = s.output.slices[i];
    if (sl.index < 0) sl.index = n[sl.axis] / 2;
    if (sl.index >= n[sl.axis])
      refuse(fmt::format("scene.output.slices[{}].index", i),
             fmt::format("{} (allowed: 0 to {})", sl.index, n[sl.axis] - 1));
  }
  return s;
}

json scene_key_schema(const std::string& dotted) {
  static const json schema = scene_schema();
  const json* at = &schema;
  std::size_t from = 0;
  while (from <= dotted.size()) {
    const std::size_t dot = std::min(dotted.find('.', from), dotted.size());
    const std::string key = dotted.substr(from, dot - from);
    if (!at->contains("properties") || !(*at)["properties"].contains(key))
      throw std::out_of_range(fmt::format("scene.{}: no such key", dotted));
    at = &(*at)["properties"][key];
    from = dot + 1;
  }
  return *at;
}

json to_json(const Scene& s) {
  return scene_table().write(s);
}

json scene_schema() {
  json s = scene_table().schema(Scene{});
  json out = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"$id", "https://settler.invalid/schema/scene.schema.json"},
              {"title", "settler scene document, version 1"}};
  for (const auto& [k, v] : s.items()) out[k] = v;
  return out;
}

bool same_scene(const json& a, const json& b) {
  return to_json(scene_from_json(a)) == to_json(scene_from_json(b));
}

body::Pose release_pose(const Scene& s, std::size_t i) {
  const BodySpec& b = s.bodies.at(i);
  if (b.motion != body::Motion::free) return b.initial;
  return perturbed_release(b.initial, s.perturbation, i, make_shape(b)->equivalent_diameter());
}

std::shared_ptr<const body::Shape> make_shape(const BodySpec& b) {
  if (b.shape == "sphere") return std::make_shared<body::Sphere>(b.diameter);
  return std::make_shared<body::Cylinder>(b.diameter, b.length);
}

lattice::FluidConfig fluid_config(const Scene& s) {
  lattice::FluidConfig cfg;
  cfg.shape = s.shape;
  cfg.collision.kind = s.fidelity.collision;
  cfg.collision.tau = lattice::tau_from_viscosity(s.viscosity);
  cfg.collision.mrt_magic_q = s.fidelity.mrt_magic_q;
  cfg.collision.trt_magic = s.fidelity.trt_magic;
  cfg.collision.mrt.s_e = s.fidelity.bulk_rate;
  cfg.body_force = {s.fluid_acceleration.x(), s.fluid_acceleration.y(), s.fluid_acceleration.z()};
  for (int f = 0; f < 6; ++f) {
    cfg.boundaries.faces[f].kind = s.faces[f];
    cfg.boundaries.faces[f].velocity = s.face_flow[f].velocity;
    cfg.boundaries.faces[f].density = s.face_flow[f].delta_rho;
  }
  return cfg;
}

std::optional<body::Vec3> stream_velocity(const Scene& s) {
  for (int f = 0; f < 6; ++f)
    if (s.faces[f] == lattice::FaceKind::velocity_inlet) {
      const auto& v = s.face_flow[f].velocity;
      return body::Vec3(v[0], v[1], v[2]);
    }
  return std::nullopt;
}

}  // namespace settler::scene
