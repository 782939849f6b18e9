// The scene document: everything a run needs, as data. Read from JSON (schema/scene.schema.json)
// with every error naming the field and what is allowed, written back to JSON, and converted
// from SI in one place (paper Appendix B) so an experiment's numbers can be typed in as they are.
//
// Inside settler a Scene is always in lattice units: cells, steps, rho_f = 1. A document in SI
// ("units": {"system": "si", "dx": metres per cell, "tau": ...}, fluid viscosity in m^2/s and
// density in kg/m^3, lengths in m, velocities in m/s, gravity in m/s^2) is converted on reading:
// C_H = dx metres per cell; the viscosity fixes the time step, C_t = C_H^2 nu_lattice / nu_SI with
// nu_lattice = (tau - 1/2)/3; velocities scale by C_t/C_H, gravity by C_t^2/C_H, and densities
// become ratios to the fluid's. Positions map x = 0 .. L onto the box faces -1/2 .. n - 1/2.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "body/rigid_body.hpp"
#include "contact/interaction_law.hpp"
#include "coupling/body_coupling.hpp"
#include "io/field_output.hpp"
#include "lattice/fluid_lattice.hpp"
#include "refine/two_level.hpp"
#include "scene/lattice_keys.hpp"
#include "scene/perturbation.hpp"
#include "scene/until_settled.hpp"

namespace settler::scene {

struct BodySpec {
  std::string name;
  std::string shape = "cylinder";   // cylinder | sphere
  double diameter = 0, length = 0;  // length: cylinders only
  double density = 1.2;             // rho_s / rho_f
  body::Pose initial;
  body::Motion motion = body::Motion::free;
  // Prescribed bodies move at constant velocities from their initial pose.
};

// A refined run (issue 36; engine/refine/, scene/refinement.hpp). The scene is written at the
// resolution at the bodies; with 2 levels a coarse lattice of half that resolution covers the
// box, and a fine one a box of whole coarse cells around the bodies that follows them. One
// level is a uniform lattice: today's run, bit for bit.
struct Refinement {
  int levels = 1;
  double margin = 1;  // fine fluid around each body, in its volume-equivalent diameters
  double wake = 2;    // more behind it (against gravity), in the same unit
  // How populations cross the interface (refine::Coupling): shifted and shifted_eq are second
  // order, shifted_eq also ran where shifted diverged near tau 1/2; plain and linear compare.
  refine::Coupling coupling = refine::Coupling::shifted;
};

struct Fidelity {
  lattice::CollisionKind collision = lattice::CollisionKind::mrt;
  // MRT's heat-flux rate s_q tied to tau (Lambda = 3/16), so bounce-back walls sit mid-link at
  // any tau; off: d'Humieres' fixed s_q = 1.2. Near contact at tau 0.52 it cuts the lattice's own
  // over-resistance from 7.7x to 2.1x the exact force (docs/CONTACTS.md).
  bool mrt_magic_q = false;
  // TRT's magic parameter Lambda (and MRT's, with mrt_magic_q): 3/16 puts bounce-back walls
  // mid-link; 1/4 is the most stable one for advection (Ginzburg et al. 2008).
  double trt_magic = 3.0 / 16.0;
  // The bulk rate: MRT's energy rate s_e and rr's rate for the trace of the stress, so the bulk
  // viscosity (2/9)(1/rate - 1/2) of both. Lower is more bulk viscosity: 0.5 (4.4x the default's)
  // keeps rr stable at the rear of a falling pair at d_eq 16 where 1.19 and 0.8 diverge
  // (docs/ACCURACY.md "Stability map").
  double bulk_rate = 1.19;
  // How a cell a moving body uncovers is filled: the paper's eq 2.14 (neighbour) or the
  // equilibrium alone (coupling/body_coupling.hpp).
  coupling::Refill refill = coupling::Refill::neighbour;
  lattice::Precision precision = lattice::Precision::single;
  coupling::Interpolation interpolation = coupling::Interpolation::quadratic;
  coupling::MomentumExchange exchange = coupling::MomentumExchange::galilean;
  bool force_averaging = true;
  int impulse_relaxation = 16;
  coupling::CoverImpulses cover_impulses = coupling::CoverImpulses::automatic;
  double max_surface_speed = 0.25;
  // Put back the fluid mass moving bodies take by covering and refilling (body_coupling.hpp).
  bool conserve_mass = true;
  // How it is put back, without momentum: as rest population or in equilibrium shares
  // (coupling::MassReturn).
  coupling::MassReturn mass_return = coupling::MassReturn::rest;
  Refinement refinement;
};

// automatic: on when a body can come within the model's reach of a wall or another body.
enum class ContactsMode { automatic, on, off };
inline const EnumNames<ContactsMode>& enum_names(ContactsMode) {
  static const EnumNames<ContactsMode> t{
      {ContactsMode::automatic, "auto"}, {ContactsMode::on, "on"}, {ContactsMode::off, "off"}};
  return t;
}

// Where the lattice hands a closing gap to the lubrication model, in cells (docs/CONTACTS.md:
// at tau 1 the resolved force follows the exact one down to about these gaps whatever the
// body's size; two interpolated surfaces stop resolving sooner than a body and a flat wall).
inline constexpr double kDefaultHandoffBodyCells = 1.0, kDefaultHandoffWallCells = 0.5;
// Below this mean gap (cells) faces closing parallel get the squeeze film (contact/face_film):
// the lattice's force follows the film's order down to about one cell (docs/CONTACTS.md).
inline constexpr double kDefaultHandoffFaceCells = 1.0;

struct Contacts {
  ContactsMode mode = ContactsMode::automatic;
  bool lubrication = true, solid_contact = true;
  double restitution = 0.97, contact_steps = 8;
  double friction = 0;  // Coulomb mu of a solid contact (contact/friction.hpp); 0: the paper's law
  // A diagnostic: the model's lubrication and squeeze film with this multiple of the fluid's
  // viscosity (1: the physical value), to emulate a lattice that resists a gap more.
  double lubrication_scale = 1;
  double handoff_body = kDefaultHandoffBodyCells;  // cells; 0: the paper's eps0 (body sizes)
  double handoff_wall = kDefaultHandoffWallCells;
  double handoff_face = kDefaultHandoffFaceCells;  // cells; 0: no squeeze film (the paper's law)
  contact::Layers body_layers = contact::paper_layers(contact::Partner::body);
  contact::Layers wall_layers = contact::paper_layers(contact::Partner::wall);
};

// Points at a target Reynolds number (scene/reynolds_control.hpp): gravity is scaled until the
// lowest free body falls at target nu / length, quickly in the early fall, slowly after.
struct ReynoldsControl {
  double target = 0;         // Re on `length`; 0: off, gravity as given
  double length = 0;         // cells; 0: the volume-equivalent diameter of the lowest free body
  double fast_until = 0.4;   // share of the run's steps with corrections every `block`
  double block = 2;          // lengths of fall (at the target speed) between two corrections
  double window_block = 8;   // the same after fast_until; 0: gravity held from then on
  double window_band = 0.1;  // after fast_until gravity stays within this share of its value then
  double gain = 1.5;  // each correction: (drag / weight) (u_target / u)^gain, gain ~ dlog D/dlog u
  double tolerance = 0.03;  // |Re / target - 1| a run must end within to be on target
};

struct Output {
  int trajectory_every = 100;
  int fields_every = 0;  // 0: no field snapshots
  bool volume = false;
  std::vector<io::SliceSpec> slices;
};

// Where a scene was written in SI (units.system = si): the conversion it was read with and the
// box it asked for, kept so a run can be read back in SI (scene.json's and result.json's
// "si_frame") and so rounding the box to whole cells is seen (check_validity warns).
struct SiFrame {
  bool on = false;
  double dx = 1, dt = 1, density = 1;              // m per cell, s per step, kg/m^3 of the fluid
  body::Vec3 size_requested = body::Vec3::Zero();  // m, as the document gave it
  double mass_unit() const { return density * dx * dx * dx; }  // kg per lattice mass unit
};

// What a non-periodic face carries besides its kind: a wall's (tangential) velocity, an
// inlet's inflow velocity, a pressure outlet's density offset (p = cs^2 delta_rho).
struct FaceFlow {
  lattice::Vec3 velocity{};  // lattice units
  double delta_rho = 0;
  bool empty() const { return velocity == lattice::Vec3{} && delta_rho == 0; }
};

struct Scene {
  std::string name;
  SiFrame si;  // on only for scenes read from SI documents
  lattice::GridShape shape;
  double viscosity = 0;  // lattice units
  // A uniform acceleration of the fluid cells (a force density, rho_f = 1), driving a channel or
  // an array; unlike a pressure gradient it puts no force on a body. And the fluid's uniform
  // velocity at the start.
  body::Vec3 fluid_acceleration = body::Vec3::Zero();
  body::Vec3 fluid_velocity = body::Vec3::Zero();
  std::array<lattice::FaceKind, 6> faces{};  // per face: periodic (default), wall, ...
  std::array<FaceFlow, 6> face_flow{};       // per face: moving wall, inflow, outlet pressure
  body::Vec3 gravity = body::Vec3::Zero();
  bool tank_bottom = false;  // balance the buoyant weight by a uniform force on the fluid
  std::vector<BodySpec> bodies;
  Fidelity fidelity;
  Contacts contacts;
  ReynoldsControl reynolds_control;
  ReleasePerturbation perturbation;   // of the free bodies' release (scene/perturbation.hpp)
  std::int64_t steps = 0;             // the run's length (the least, with until_settled on)
  UntilSettled until_settled;         // run on until the labels settle (scene/until_settled.hpp)
  std::int64_t checkpoint_every = 0;  // 0: no checkpoints
  Output output;
  nlohmann::json parameters = nlohmann::json::object();  // the builder's inputs, kept as given
};

// Reads a scene document (lattice or SI units). Throws std::invalid_argument whose message
// starts with the field's path, e.g. "scene.bodies[1].shape.diameter: -2 (allowed: > 0)".
Scene scene_from_json(const nlohmann::json& doc);
nlohmann::json to_json(const Scene& s);  // always in lattice units, every key written
// The JSON Schema of scene documents, from the same tables (schema/scene.schema.json is this).
nlohmann::json scene_schema();
// The schema of one key, by its dotted path ("contacts", "fidelity.refill"); throws
// std::out_of_range naming the path for a key the scene document does not have.
nlohmann::json scene_key_schema(const std::string& dotted);
// Whether two scene documents mean the same run: compared as read, not as text, so a document
// written before a key was added (and so without it) matches one that has its default.
bool same_scene(const nlohmann::json& a, const nlohmann::json& b);

lattice::FluidConfig fluid_config(const Scene& s);
// The free stream of a scene with a velocity inlet (the first inlet's velocity), if any.
std::optional<body::Vec3> stream_velocity(const Scene& s);
// The body's shape as the engine models it (the one place a spec becomes a Shape).
std::shared_ptr<const body::Shape> make_shape(const BodySpec& b);
// Where body i starts: its initial pose, with the scene's release perturbation if it is free.
body::Pose release_pose(const Scene& s, std::size_t i);

}  // namespace settler::scene
