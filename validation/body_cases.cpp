// Verification cases of the body coupling (see body_cases.hpp).
#include "body_cases.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "scene/simulation.hpp"

namespace settler::validation {

double zick_homsy_simple_cubic(double c) {
  // Table 2 of Zick & Homsy (1982), simple cubic packing.
  struct Row {
    double c, k;
  };
  static const Row rows[] = {{0.027, 2.008}, {0.064, 2.810}, {0.125, 4.292}, {0.216, 7.442},
                             {0.343, 15.4},  {0.45, 28.1},   {0.5236, 42.1}};
  for (const auto& r : rows)
    if (std::abs(r.c - c) < 1e-9) return r.k;
  throw std::invalid_argument(fmt::format("no Zick & Homsy value tabulated at c = {}", c));
}

namespace {

// The periodic cube of the array cases as a scene, driven by a uniform force on the fluid (the
// mean pressure gradient), with the case's operator and coupling knobs and every other at the
// scene's default: run by scene::Simulation, the step a campaign runs.
scene::Scene array_scene(int n, const CaseOptions& o, const body::Vec3& force) {
  scene::Scene sc;
  sc.name = "periodic sphere array";
  sc.shape = {n, n, n};
  sc.viscosity = lattice::viscosity_from_tau(o.tau);
  sc.fluid_acceleration = force;  // rho_f = 1: the force density
  sc.steps = 1;
  auto& f = sc.fidelity;
  f.collision = o.kind;
  f.trt_magic = o.trt_magic;
  f.precision = o.precision;
  f.exchange = o.conventional_exchange ? coupling::MomentumExchange::conventional
                                       : coupling::MomentumExchange::galilean;
  f.impulse_relaxation = o.impulse_relaxation;
  return sc;
}

scene::BodySpec array_sphere(double a, double density, const body::Vec3& at, body::Motion m) {
  scene::BodySpec b;
  b.name = "sphere";
  b.shape = "sphere";
  b.diameter = 2 * a;
  b.density = density;
  b.initial.position = at;
  b.motion = m;
  return b;
}

// The bounce-back effect's report (links by order, refilled cells) from a simulation.
template <class T>
nlohmann::json bounce_back_report(scene::Simulation<T>& sim) {
  for (const auto& e : sim.loop().timings())
    if (e.name.rfind("bounce_back", 0) == 0) return e.report;
  throw std::logic_error("the scene has no bounce-back effect");
}

// Radius of the sphere of solid fraction c in a cube of edge n.
double array_radius(int n, double c) {
  return std::cbrt(3.0 * c / (4.0 * std::numbers::pi)) * n;
}

template <class T>
DragResult run_drag(int n, double c, coupling::Interpolation interp, const CaseOptions& o,
                    const body::Vec3& offset) {
  const double nu = lattice::viscosity_from_tau(o.tau);
  const double a = array_radius(n, c);
  const double g = 1e-7;  // force density on the fluid: U ~ 1e-4, Re ~ 1e-3
  scene::Scene sc = array_scene(n, o, {g, 0, 0});
  sc.fidelity.interpolation = interp;
  sc.bodies.push_back(
      array_sphere(a, 1.0, body::Vec3(0.5 * n, 0.5 * n, 0.5 * n) + offset, body::Motion::fixed));
  scene::Simulation<T> sim(sc);
  auto& fluid = sim.fluid();
  const auto& hydro = sim.loop().world().hydro;

  DragResult r;
  r.n = n;
  r.radius = a;
  r.k_ref = zick_homsy_simple_cubic(c);
  const auto t0 = std::chrono::steady_clock::now();
  const long max_steps = static_cast<long>(40.0 * n * n / nu) + 2000;
  double last = 0;
  long s = 0;
  for (; s < max_steps; ++s) {
    sim.step();
    if (s % 200 == 199) {
      const double f = hydro[0].force.x();
      if (std::abs(f - last) < 1e-8 * std::abs(f)) break;
      last = f;
    }
  }
  r.steps = s;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double usum = 0;
  std::size_t fluid_cells = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (fluid.is_fluid(x, y, z)) usum += fluid.macroscopic_at(x, y, z)[1], ++fluid_cells;
  const double U = usum / (double(n) * n * n);  // superficial velocity
  const double F = hydro[0].force.x();
  // Zick & Homsy drive the array by a mean pressure gradient G, which also acts on the sphere's
  // own volume: the force per sphere is G L^3. A body force g on the fluid alone gives the same
  // flow (G = g) but puts only g V_fluid on the sphere, so the comparable drag is F L^3/V_fluid.
  const double drag = F * (double(n) * n * n) / double(fluid_cells);
  r.k = drag / (6 * std::numbers::pi * nu * a * U);
  r.rel_error = std::abs(r.k - r.k_ref) / r.k_ref;
  r.balance = F / (g * double(fluid_cells));
  const auto links = bounce_back_report(sim).at("links_by_order");
  for (int i = 0; i < 3; ++i) r.links[i] = std::size_t(links[i]);
  return r;
}

}  // namespace

DragResult sphere_array_drag(int n, double c, coupling::Interpolation interp, const CaseOptions& o,
                             const body::Vec3& offset) {
  return lattice::with_storage_type(o.precision, [&](auto storage) {
    return run_drag<decltype(storage)>(n, c, interp, o, offset);
  });
}

const std::vector<body::Vec3>& drag_offsets() {
  static const std::vector<body::Vec3> v = {{0.0, 0.0, 0.0},    {0.5, 0.5, 0.5},
                                            {0.25, 0.1, 0.4},   {0.37, 0.21, 0.08},
                                            {0.13, 0.47, 0.31}, {0.42, 0.33, 0.19}};
  return v;
}

AveragedDrag averaged_sphere_array_drag(int n, double c, coupling::Interpolation interp,
                                        const CaseOptions& o, int placements) {
  AveragedDrag a;
  a.n = n;
  const auto& offs = drag_offsets();
  placements = std::min<int>(placements, static_cast<int>(offs.size()));
  for (int i = 0; i < placements; ++i) {
    a.runs.push_back(sphere_array_drag(n, c, interp, o, offs[i]));
    a.mean_error += a.runs.back().rel_error / placements;
    a.max_error = std::max(a.max_error, a.runs.back().rel_error);
    a.seconds += a.runs.back().seconds;
  }
  return a;
}

double averaged_drag_order(const std::vector<AveragedDrag>& runs) {
  std::vector<ProfileError> p;
  for (const auto& r : runs) p.push_back({r.n, r.mean_error, 0, 0, 0});
  return convergence_order(p);
}

namespace {

template <class T>
MovingDragResult run_moving(int n, double c, double v, const CaseOptions& o) {
  MovingDragResult r;
  r.k_fixed = sphere_array_drag(n, c, coupling::Interpolation::quadratic, o).k;
  const double nu = lattice::viscosity_from_tau(o.tau);
  const double a = array_radius(n, c);
  const double g = 1e-7;
  // The sphere moves at v along x through fluid that starts at v: in its frame, the fixed array.
  // As a scene it follows the case's exchange and impulse relaxation, and the force read is the
  // body's hydrodynamic force as the integrator gets it, with any released cover impulses: none
  // with the Galilean exchange the callers use (the hand loop before read the coupler's wrench).
  scene::Scene sc = array_scene(n, o, {g, 0, 0});
  sc.fluid_velocity = body::Vec3(v, 0, 0);
  scene::BodySpec sphere = array_sphere(
      a, 1.0, body::Vec3(0.5 * n + 0.3, 0.5 * n + 0.1, 0.5 * n - 0.2), body::Motion::prescribed);
  sphere.initial.velocity = body::Vec3(v, 0, 0);
  sc.bodies.push_back(sphere);
  scene::Simulation<T> sim(sc);
  auto& fluid = sim.fluid();
  const auto& hydro = sim.loop().world().hydro;
  const long settle = static_cast<long>(3.0 * n * n / nu), average = static_cast<long>(20.0 / v);
  double force_sum = 0, urel_sum = 0, fluid_sum = 0;
  const double m0 = fluid.total_mass();
  for (long s = 0; s < settle + average; ++s) {
    sim.step();
    if (s >= settle) {
      force_sum += hydro[0].force.x();
      if (s % 50 == 0) {
        double u = 0;
        std::size_t cells = 0;
        for (int z = 0; z < n; ++z)
          for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
              if (fluid.is_fluid(x, y, z)) u += fluid.macroscopic_at(x, y, z)[1] - v, ++cells;
        urel_sum += u / (double(n) * n * n) * 50.0;
        fluid_sum += double(cells) * 50.0;
      }
    }
  }
  const double F = force_sum / double(average);
  const double U = urel_sum / double(average);
  // As for the fixed array: the comparable drag is F L^3 / V_fluid, with the fluid cells the
  // lattice actually has (time-averaged while the staircase changes).
  const double drag = F * (double(n) * n * n) / (fluid_sum / double(average));
  r.k_moving = drag / (6 * std::numbers::pi * nu * a * U);
  r.rel_difference = std::abs(r.k_moving - r.k_fixed) / r.k_fixed;
  r.travelled = v * double(average);
  r.mass_drift = (fluid.total_mass() - m0) / (double(n) * n * n);
  r.refilled = std::size_t(bounce_back_report(sim).at("refilled_cells"));
  r.healthy = fluid.check_health().ok;
  return r;
}

}  // namespace

namespace {

template <class T>
SettlingResult run_settling(int n, double c, double rr, bool average, const CaseOptions& o) {
  SettlingResult r;
  const double a = array_radius(n, c);
  const double vs = 4.0 / 3.0 * std::numbers::pi * a * a * a;
  const double nu = lattice::viscosity_from_tau(o.tau);
  const double gf = 1e-5;  // force density the fluid receives: Re ~ 0.1, as the fixed case
  const double g = gf * (double(n) * n * n - vs) / ((rr - 1.0) * vs);
  // As a scene run by scene::Simulation, the step a campaign runs: gravity pulls the sphere down
  // along -y and the tank bottom pushes the fluid up by gf, the balance of the buoyant weight.
  scene::Scene sc = array_scene(n, o, body::Vec3::Zero());
  sc.name = "settling sphere in a periodic array";
  sc.gravity = body::Vec3(0, -g, 0);
  sc.tank_bottom = true;
  sc.bodies.push_back(
      array_sphere(a, rr, body::Vec3(0.5 * n + 0.21, 0.5 * n, 0.5 * n - 0.13), body::Motion::free));
  sc.fidelity.force_averaging = average;
  scene::Simulation<T> sim(sc);
  auto& fluid = sim.fluid();
  auto& bodies = sim.bodies();
  r.effects = sim.active_effects();

  const long settle = static_cast<long>(4.0 * n * n / nu), average_steps = 6000;
  double urel = 0, vsum = 0, y0 = 0;
  for (long s = 0; s < settle + average_steps; ++s) {
    sim.step();
    if (s % 100 == 0) {
      const auto h = fluid.check_health(0.3);
      if (!h.ok || !bodies[0].pose().velocity.allFinite()) {
        r.healthy = false;
        r.health = fmt::format("step {}: {}", s, h.message());
        return r;
      }
    }
    if (s == settle) y0 = bodies[0].pose().position.y();
    if (s >= settle && s % 50 == 0) {
      const double v = bodies[0].pose().velocity.y();
      double u = 0;
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x)
            if (fluid.is_fluid(x, y, z)) u += fluid.macroscopic_at(x, y, z)[2] - v;
      urel += u / (double(n) * n * n) / (average_steps / 50.0);
      vsum += v / (average_steps / 50.0);
    }
  }
  r.travelled = std::abs(bodies[0].pose().position.y() - y0);
  r.terminal_velocity = vsum;
  // In the sphere's frame the fluid is driven up by gf: the fixed array's K definition.
  r.k_settling = gf * (double(n) * n * n) / (6 * std::numbers::pi * nu * a * urel);
  CaseOptions fixed = o;
  double kf = 0;
  const auto& offs = drag_offsets();
  for (const auto& off : offs)
    kf += sphere_array_drag(n, c, coupling::Interpolation::quadratic, fixed, off).k;
  r.k_fixed = kf / offs.size();
  r.rel_difference = std::abs(r.k_settling - r.k_fixed) / r.k_fixed;
  return r;
}

}  // namespace

SettlingResult settling_sphere(int n, double c, double rr, bool average, const CaseOptions& o) {
  return lattice::with_storage_type(o.precision, [&](auto storage) {
    return run_settling<decltype(storage)>(n, c, rr, average, o);
  });
}

MovingDragResult moving_sphere_drag(int n, double c, double v, const CaseOptions& o) {
  return lattice::with_storage_type(
      o.precision, [&](auto storage) { return run_moving<decltype(storage)>(n, c, v, o); });
}

double drag_order(const std::vector<DragResult>& runs) {
  std::vector<ProfileError> p;
  for (const auto& r : runs) p.push_back({r.n, r.rel_error, 0, 0, 0});
  return convergence_order(p);
}

}  // namespace settler::validation
