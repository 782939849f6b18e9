// Approach runs and their references (see near_contact.hpp).
#include "near_contact.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "scene/simulation.hpp"
#include "stokes_resistance.hpp"

namespace settler::validation {

using body::Pose;
using body::Vec3;

Approach approach_from_name(const std::string& name) {
  for (Approach a :
       {Approach::sphere_wall, Approach::sphere_pair, Approach::disk_wall, Approach::disk_pair})
    if (approach_name(a) == name) return a;
  throw std::invalid_argument("approach: " + name +
                              " (allowed: sphere-wall, sphere-pair, disk-wall, disk-pair)");
}

std::string approach_name(Approach a) {
  switch (a) {
    case Approach::sphere_wall:
      return "sphere-wall";
    case Approach::sphere_pair:
      return "sphere-pair";
    case Approach::disk_wall:
      return "disk-wall";
    case Approach::disk_pair:
      return "disk-pair";
  }
  return "?";
}

namespace {

bool is_pair(Approach a) {
  return a == Approach::sphere_pair || a == Approach::disk_pair;
}
bool is_sphere(Approach a) {
  return a == Approach::sphere_wall || a == Approach::sphere_pair;
}

}  // namespace

ApproachRun run_approach(const ApproachSetup& s) {
  ApproachRun run;
  run.setup = s;
  const bool pair = is_pair(s.kind), sphere = is_sphere(s.kind);
  const double a = sphere ? s.size : 0.5 * s.size;  // the size the box and gaps are measured in
  const double half_height = sphere ? a : 0.5 * s.aspect * s.size;  // centre to the facing surface
  run.radius = a;
  std::shared_ptr<body::Shape> shape;
  if (sphere)
    shape = std::make_shared<body::Sphere>(2 * a);
  else
    shape = std::make_shared<body::Cylinder>(s.size, s.aspect * s.size);
  run.rc = shape->characteristic_size();
  run.r_star = pair ? 0.5 * run.rc : run.rc;

  // Periodic sides; against a wall, walls at z = 0 (approached) and at the top; a pair sits in
  // a box periodic in z too, with the images 8 sizes away.
  const int side = int(std::lround(s.box * a));
  const double gap0 = s.start_gap * a;
  const int nz = pair ? int(std::lround(4 * half_height + gap0 + 8 * a))
                      : int(std::lround(half_height + gap0 + 8 * a));
  // The approach as a scene, run by scene::Simulation as a campaign's step is: prescribed bodies
  // at constant velocity, the contact model with the setup's hand-offs and no solid contact.
  scene::Scene sc;
  sc.name = "approach " + approach_name(s.kind);
  sc.shape = {side, side, nz};
  if (!pair) sc.faces[lattice::z_lo] = sc.faces[lattice::z_hi] = lattice::FaceKind::wall;
  run.shape = {side, side, nz};
  run.viscosity = lattice::viscosity_from_tau(s.tau);
  sc.viscosity = run.viscosity;
  sc.fidelity.mrt_magic_q = s.magic_q;
  sc.fidelity.collision = settler::enum_from_name<lattice::CollisionKind>(s.collision, "collision");
  sc.fidelity.interpolation =
      settler::enum_from_name<coupling::Interpolation>(s.interpolation, "interpolation");
  sc.fidelity.force_averaging = false;
  sc.contacts.mode = scene::ContactsMode::on;
  sc.contacts.handoff_body = sc.contacts.handoff_wall = s.handoff_cells;
  sc.contacts.handoff_face = s.face_handoff_cells;
  sc.contacts.lubrication = s.lubrication;
  sc.contacts.solid_contact = false;

  // A generic lateral place (not on a lattice symmetry), the approach along z.
  const double cx = 0.5 * side + 0.13, cy = 0.5 * side + 0.29;
  const double mid = 0.5 * nz + 0.37;
  auto add = [&](double z0, double v) {
    scene::BodySpec b;
    b.name = "body " + std::to_string(sc.bodies.size());
    b.shape = sphere ? "sphere" : "cylinder";
    b.diameter = sphere ? 2 * a : s.size;
    b.length = sphere ? 0 : s.aspect * s.size;
    b.motion = body::Motion::prescribed;
    b.initial.position = Vec3(cx, cy, z0);
    b.initial.velocity = Vec3(0, 0, v);
    sc.bodies.push_back(b);
  };
  if (pair) {
    // Closing at 2U while both drift up at 2U: the gap's centre crosses a cell of the lattice
    // while the gap closes by one, so the mean over a cell of travel samples every lattice
    // phase (with the centre fixed, a sub-cell gap holds a fluid node or not by where it
    // happens to sit). In creeping flow the drift's force is the same on both bodies and drops
    // out of the half-difference taken below.
    add(mid - half_height - 0.5 * gap0, 3 * s.speed);  // lower, catching up
    add(mid + half_height + 0.5 * gap0, s.speed);      // upper
  } else {
    add(half_height + gap0, -s.speed);
  }
  sc.steps = 1;
  scene::Simulation<float> sim(sc);
  auto& fluid = sim.fluid();
  const contact::ContactModel* model = sim.contacts();

  const int mover = int(sc.bodies.size()) - 1;  // above the wall, or the pair's upper one
  const double closing = pair ? 2 * s.speed : s.speed;
  const auto steps = std::int64_t((gap0 - s.end_gap * a) / closing);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    ApproachStep st;
    st.gap = gap0 - closing * double(k);
    sim.step();
    const auto& hydro = sim.loop().world().hydro;
    st.resolved = pair ? 0.5 * (hydro[1].force.z() - hydro[0].force.z()) : hydro[mover].force.z();
    for (const auto& r : model->records())
      if (r.b == mover) st.lubrication += r.lubrication.z();
    run.steps.push_back(st);
    if (k % 200 == 0 && !fluid.check_health().ok)
      throw std::runtime_error("approach: the fluid diverged");
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

double exact_force(const ApproachRun& run, double gap) {
  const ApproachSetup& s = run.setup;
  if (!is_sphere(s.kind)) return std::numeric_limits<double>::quiet_NaN();
  const double a = run.radius, stokes = 6 * std::numbers::pi * run.viscosity * a * s.speed;
  return s.kind == Approach::sphere_wall ? stokes * brenner_lambda_wall(1 + gap / a)
                                         : stokes * brenner_lambda_free(1 + 0.5 * gap / a);
}

double model_force(const ApproachRun& run, double gap, double handoff_cells) {
  const bool pair = is_pair(run.setup.kind);
  contact::LawSettings law{
      contact::paper_layers(pair ? contact::Partner::body : contact::Partner::wall)};
  law.viscosity = run.viscosity;
  law.handoff_cells = handoff_cells;
  law.solid_contact = false;
  const double vn = -(pair ? 2 : 1) * run.setup.speed;
  return contact::normal_force(pair ? contact::Partner::body : contact::Partner::wall, law, gap, vn,
                               run.rc, run.r_star, 1.0)
      .lubrication;
}

}  // namespace settler::validation
