// The refined run against the uniform one (see refined_bodies.hpp).
#include "refined_bodies.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "scene/simulation.hpp"

namespace settler::validation {

namespace {

scene::Scene box_scene(int d, int steps, const CaseOptions& o) {
  scene::Scene sc;
  sc.name = "falling body";
  sc.shape = {6 * d, 12 * d, 6 * d};
  sc.viscosity = lattice::viscosity_from_tau(o.tau);
  sc.steps = steps;
  sc.tank_bottom = true;
  auto& f = sc.fidelity;
  f.collision = o.kind;
  f.trt_magic = o.trt_magic;
  f.precision = o.precision;
  return sc;
}

// Gravity whose steady fall is at about u: Stokes' drag with Schiller-Naumann's correction.
double gravity_for(double u, double d, double nu, double volume, double density) {
  const double re = u * d / nu;
  const double drag = 3 * std::numbers::pi * nu * d * u * (1 + 0.15 * std::pow(re, 0.687));
  return drag / ((density - 1) * volume);
}

template <class T>
FallRun run_fall(const scene::Scene& s) {
  FallRun r;
  const auto t0 = std::chrono::steady_clock::now();
  scene::Simulation<T> sim(s);
  const body::Vec3 down = s.gravity.normalized();
  const double y0 = sim.bodies()[0].pose().position.dot(down);
  refine::RefinedBox last{};
  if (sim.levels()) last = sim.levels()->box();
  for (long k = 0; k < s.steps; ++k) {
    sim.step();
    const auto& b = sim.bodies()[0];
    r.speed.push_back(b.pose().velocity.dot(down));
    r.force.push_back(-sim.loop().world().hydro[0].force.dot(down));
    if (sim.levels())
      r.least_box_x = r.least_box_x < 0 ? sim.levels()->box().lo[0]
                                        : std::min(r.least_box_x, sim.levels()->box().lo[0]);
    if (sim.levels() && (sim.levels()->box().lo != last.lo)) {
      r.moves.push_back(static_cast<std::uint64_t>(k));
      last = sim.levels()->box();
    }
    if (k % 200 == 0 && !sim.fluid().check_health(0.3).ok) {
      r.health = fmt::format("step {}: {}", k, sim.fluid().check_health(0.3).message());
      break;
    }
  }
  r.travelled = sim.bodies()[0].pose().position.dot(down) - y0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

FallRun run_fall_any(const scene::Scene& s) {
  return lattice::with_storage_type(s.fidelity.precision,
                                    [&](auto storage) { return run_fall<decltype(storage)>(s); });
}

double mean_of_last_third(const std::vector<double>& v) {
  if (v.empty()) return 0;
  const std::size_t from = 2 * v.size() / 3;
  double sum = 0;
  for (std::size_t i = from; i < v.size(); ++i) sum += v[i];
  return sum / double(v.size() - from);
}

}  // namespace

namespace {

// The body released at y = 3 d, off the box's axes by a fraction of a cell, with the gravity
// whose steady fall of a sphere of its volume is at about u.
scene::Scene with_falling_body(scene::Scene sc, scene::BodySpec b, int d, double u) {
  b.density = 1.5;
  b.initial.position = body::Vec3(3 * d + 0.21, 3 * d + 0.37, 3 * d - 0.13);
  sc.bodies.push_back(b);
  const double v = std::numbers::pi / 6 * d * d * d;
  sc.gravity = body::Vec3(0, -gravity_for(u, d, sc.viscosity, v, b.density), 0);
  return sc;
}

}  // namespace

scene::Scene falling_sphere_scene(int d, int steps, const CaseOptions& o) {
  scene::Scene sc = box_scene(d, steps, o);
  sc.name = "falling sphere";
  scene::BodySpec b;
  b.name = "sphere";
  b.shape = "sphere";
  b.diameter = d;
  return with_falling_body(sc, b, d, 0.02);
}

scene::Scene falling_disk_scene(int d, int steps, const CaseOptions& o) {
  scene::Scene sc = box_scene(d, steps, o);
  sc.name = "falling disk";
  scene::BodySpec b;
  b.name = "disk";
  b.shape = "cylinder";
  // d is the volume-equivalent diameter; aspect ratio 1/6: D^3 / 6 * pi / 4 = pi d^3 / 6.
  b.diameter = std::cbrt(4.0) * d;
  b.length = b.diameter / 6;
  // The axis along y: broadside to the fall.
  b.initial.orientation = body::Quat(Eigen::AngleAxisd(std::numbers::pi / 2, body::Vec3::UnitX()));
  return with_falling_body(sc, b, d, 0.015);
}

scene::Scene sphere_beside_wall_scene(int d, int steps, const CaseOptions& o) {
  scene::Scene sc = falling_sphere_scene(d, steps, o);
  sc.name = "sphere beside a wall";
  sc.faces[lattice::x_lo] = sc.faces[lattice::x_hi] = lattice::FaceKind::wall;
  sc.bodies[0].initial.position.x() = 1.25 * d + 0.21;
  return sc;
}

scene::Scene parting_spheres_scene(int steps) {
  CaseOptions o;
  auto s = falling_sphere_scene(6, steps, o);
  s.name = "parting spheres";
  s.shape = {96, 48, 36};
  s.gravity = body::Vec3::Zero();
  s.tank_bottom = false;
  s.bodies[0].density = 10;
  s.bodies.push_back(s.bodies[0]);
  s.bodies[1].name = "sphere_2";
  s.bodies[0].initial.position = body::Vec3(42.2, 24.3, 18.1);
  s.bodies[1].initial.position = body::Vec3(53.8, 24.3, 18.1);
  s.bodies[0].initial.velocity = body::Vec3(-0.05, 0, 0);
  s.bodies[1].initial.velocity = body::Vec3(0.05, 0, 0);
  return s;
}

scene::Scene closing_spheres_scene(int steps) {
  auto s = parting_spheres_scene(steps);
  s.name = "closing spheres";
  s.bodies[0].initial.position.x() = 36.2;
  s.bodies[1].initial.position.x() = 59.8;
  s.bodies[0].initial.velocity.x() = 0.05;
  s.bodies[1].initial.velocity.x() = -0.05;
  return s;
}

RefinedFall refined_fall(const scene::Scene& s) {
  RefinedFall r;
  scene::Scene uniform = s, refined = s;
  uniform.fidelity.refinement.levels = 1;
  refined.fidelity.refinement.levels = 2;
  r.uniform = run_fall_any(uniform);
  r.refined = run_fall_any(refined);
  r.speed_uniform = mean_of_last_third(r.uniform.speed);
  r.speed_refined = mean_of_last_third(r.refined.speed);
  r.drag_uniform = mean_of_last_third(r.uniform.force);
  r.drag_refined = mean_of_last_third(r.refined.force);
  r.rel_speed = std::abs(r.speed_refined / r.speed_uniform - 1);
  r.rel_drag = std::abs(r.drag_refined / r.drag_uniform - 1);
  const auto& u = r.uniform.force;
  for (std::size_t k = std::max<std::size_t>(2 * u.size() / 3, 1); k < u.size(); ++k)
    r.uniform_ripple = std::max(r.uniform_ripple, std::abs(u[k] - u[k - 1]));
  const auto& f = r.refined.force;
  const std::size_t from = 2 * f.size() / 3;
  for (std::size_t k = std::max<std::size_t>(from, 1); k < f.size(); ++k) {
    const double change = std::abs(f[k] - f[k - 1]);
    // The box moves at the start of a step: that step's force is the first in the moved box.
    const bool after_move = std::binary_search(r.refined.moves.begin(), r.refined.moves.end(),
                                               static_cast<std::uint64_t>(k));
    (after_move ? r.jump_at_moves : r.ripple) =
        std::max(after_move ? r.jump_at_moves : r.ripple, change);
  }
  return r;
}

}  // namespace settler::validation
