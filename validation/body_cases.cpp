// Verification cases of the body coupling (see body_cases.hpp).
#include "body_cases.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "scene/effects.hpp"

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

// The periodic cube of the array cases, driven by a uniform force on the fluid.
lattice::FluidConfig array_config(int n, const CaseOptions& o, const lattice::Vec3& force) {
  lattice::FluidConfig cfg;
  cfg.shape = {n, n, n};
  cfg.collision.kind = o.kind;
  cfg.collision.tau = o.tau;
  cfg.collision.trt_magic = o.trt_magic;
  cfg.body_force = force;
  return cfg;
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
  const lattice::FluidConfig cfg = array_config(n, o, {g, 0, 0});
  lattice::FluidLattice<T> fluid(cfg);
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });

  std::vector<body::RigidBody> bodies;
  body::Pose pose;
  pose.position = body::Vec3(0.5 * n, 0.5 * n, 0.5 * n) + offset;
  bodies.emplace_back(std::make_shared<body::Sphere>(2 * a), 1.0, pose, body::Motion::fixed);
  coupling::BodyCoupler<T> coupler(fluid, interp);
  coupler.update_geometry(bodies);  // a fixed body: geometry once, no refilling
  std::vector<coupling::Wrench> w;

  DragResult r;
  r.n = n;
  r.radius = a;
  r.k_ref = zick_homsy_simple_cubic(c);
  const auto t0 = std::chrono::steady_clock::now();
  const long max_steps = static_cast<long>(40.0 * n * n / nu) + 2000;
  double last = 0;
  long s = 0;
  for (; s < max_steps; ++s) {
    coupler.apply(bodies, w);
    fluid.step();
    if (s % 200 == 199) {
      const double f = w[0].force.x();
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
  const double F = w[0].force.x();
  // Zick & Homsy drive the array by a mean pressure gradient G, which also acts on the sphere's
  // own volume: the force per sphere is G L^3. A body force g on the fluid alone gives the same
  // flow (G = g) but puts only g V_fluid on the sphere, so the comparable drag is F L^3/V_fluid.
  const double drag = F * (double(n) * n * n) / double(fluid_cells);
  r.k = drag / (6 * std::numbers::pi * nu * a * U);
  r.rel_error = std::abs(r.k - r.k_ref) / r.k_ref;
  r.balance = F / (g * double(fluid_cells));
  for (int i = 0; i < 3; ++i) r.links[i] = coupler.stats().links_by_order[i];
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
  const lattice::FluidConfig cfg = array_config(n, o, {g, 0, 0});
  lattice::FluidLattice<T> fluid(cfg);
  fluid.initialize([v](int, int, int) { return std::array<double, 4>{0, v, 0, 0}; });
  const body::Vec3 x0(0.5 * n + 0.3, 0.5 * n + 0.1, 0.5 * n - 0.2);
  body::Pose pose;
  pose.position = x0;
  pose.velocity = body::Vec3(v, 0, 0);
  std::vector<body::RigidBody> bodies;
  bodies.emplace_back(std::make_shared<body::Sphere>(2 * a), 1.0, pose, body::Motion::prescribed);
  bodies[0].set_trajectory([x0, v](double t) {
    body::Pose p;
    p.position = x0 + body::Vec3(v * t, 0, 0);
    p.velocity = body::Vec3(v, 0, 0);
    return p;
  });
  coupling::BodyCoupler<T> coupler(fluid, coupling::Interpolation::quadratic);
  std::vector<coupling::Wrench> w;
  const long settle = static_cast<long>(3.0 * n * n / nu), average = static_cast<long>(20.0 / v);
  double force_sum = 0, urel_sum = 0, fluid_sum = 0;
  coupler.update_geometry(bodies);
  const double m0 = fluid.total_mass();
  for (long s = 0; s < settle + average; ++s) {
    coupler.update_geometry(bodies);
    coupler.apply(bodies, w);
    fluid.step();
    for (auto& b : bodies) b.advance(body::Vec3::Zero(), body::Vec3::Zero(), 1.0, double(s));
    if (s >= settle) {
      force_sum += w[0].force.x();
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
  r.refilled = coupler.stats().refilled_cells;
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
  // The fluid is pushed up by gf; gravity pulls the sphere down along -y.
  const lattice::FluidConfig cfg = array_config(n, o, {0, gf, 0});
  lattice::FluidLattice<T> fluid(cfg);
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  std::vector<body::RigidBody> bodies;
  body::Pose pose;
  pose.position = body::Vec3(0.5 * n + 0.21, 0.5 * n, 0.5 * n - 0.13);
  bodies.emplace_back(std::make_shared<body::Sphere>(2 * a), rr, pose, body::Motion::free);

  scene::StepLoop<T> loop(fluid, bodies);
  loop.add(scene::make_bounce_back<T>(fluid, coupling::Interpolation::quadratic,
                                      o.conventional_exchange
                                          ? coupling::MomentumExchange::conventional
                                          : coupling::MomentumExchange::galilean,
                                      o.impulse_relaxation));
  loop.add(scene::make_walls<T>());
  loop.add(scene::make_collide_stream<T>());
  loop.add(scene::make_gravity_buoyancy<T>(body::Vec3(0, -g, 0), 1.0));
  loop.add(scene::make_integrate_bodies<T>(average));
  r.effects = loop.active_effects();

  const long settle = static_cast<long>(4.0 * n * n / nu), average_steps = 6000;
  double urel = 0, vsum = 0, y0 = 0;
  for (long s = 0; s < settle + average_steps; ++s) {
    loop.step();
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
