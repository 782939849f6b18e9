// Verification cases of the two-level lattice (see refine_cases.hpp).
#include "refine_cases.hpp"

#include <cmath>
#include <numbers>

#include "refine/two_level.hpp"

namespace settler::validation {

using lattice::FaceKind;
using lattice::FluidConfig;
using refine::RefinedBox;
using refine::TwoLevelLattice;

namespace {

template <class F>
auto with_two_levels(const RefineOptions& o, const FluidConfig& c, const RefinedBox& box, F&& f) {
  return lattice::with_storage_type(o.precision, [&](auto storage) {
    TwoLevelLattice<decltype(storage)> two(c, box, o.coupling);
    return f(two);
  });
}

// A leaf cell: its centre in coarse units, its moments, its volume in coarse cells, and
// whether it lies next to the interface (a coarse interface cell, or a fine cell in the
// box's outer coarse layer).
struct Leaf {
  std::array<double, 3> centre;
  std::array<double, 4> m;
  double volume;
  bool at_interface;
};

template <class L, class F>
void for_each_leaf(const L& two, F&& f) {
  const auto& s = two.coarse().shape();
  const auto& b = two.box();
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        if (two.refined(x, y, z) || !two.coarse().is_fluid(x, y, z)) continue;
        bool near = true;
        const std::array<int, 3> c{x, y, z};
        for (int a = 0; a < 3; ++a) near = near && c[a] >= b.lo[a] - 1 && c[a] <= b.hi[a];
        f(Leaf{{x + 0.5, y + 0.5, z + 0.5}, two.coarse().macroscopic_at(x, y, z), 1.0, near});
      }
  const std::array<int, 3> n{2 * (b.hi[0] - b.lo[0]), 2 * (b.hi[1] - b.lo[1]),
                             2 * (b.hi[2] - b.lo[2])};
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        const std::array<int, 3> c{x, y, z};
        bool near = false;
        for (int a = 0; a < 3; ++a) near = near || c[a] < 2 || c[a] >= n[a] - 2;
        f(Leaf{{b.lo[0] + (x + 0.5) / 2, b.lo[1] + (y + 0.5) / 2, b.lo[2] + (z + 0.5) / 2},
               two.fine_moments(x, y, z),
               0.125,
               near});
      }
}

std::uint64_t steady_steps(int n, double nu) {
  return static_cast<std::uint64_t>(std::ceil(2.5 * n * n / nu)) + 200;
}

// A regrid of the cases: the box moved a cell along axis towards dir, or with o.resize grown by
// a cell on both sides (dir 1) or shrunk back (dir -1).
template <class L>
void regrid(L& two, const RefineOptions& o, int axis, int dir) {
  if (!o.resize) return two.move_box(axis, dir);
  auto b = two.box();
  b.lo[axis] -= dir;
  b.hi[axis] += dir;
  two.resize_box(b);
}

// Runs a steady case and measures component `comp` of the velocity against exact(centre).
// With move_axis >= 0 the box moves one cell along it and back, every move_every steps, and the
// error is measured on the step after a move.
template <class L, class Exact>
RefinedProfileError profile_error(L& two, int n, double peak, int comp, double nu, Exact exact,
                                  const RefineOptions& o) {
  RefinedProfileError r;
  r.n = n;
  r.steps = steady_steps(n, nu);
  const bool moving = o.move_every > 0 && o.move_axis >= 0;
  if (moving) r.steps = (r.steps / (2 * o.move_every) + 1) * 2 * o.move_every + 1;
  for (std::uint64_t s = 0; s < r.steps; ++s) {
    two.step();
    if (moving && s % o.move_every == std::uint64_t(o.move_every) - 1)
      regrid(two, o, o.move_axis, (s / o.move_every) % 2 == 0 ? 1 : -1);
  }
  double num = 0, den = 0;
  for_each_leaf(two, [&](const Leaf& l) {
    const double ex = exact(l.centre), err = std::abs(l.m[comp] - ex);
    num += l.volume * err * err;
    den += l.volume * ex * ex;
    r.linf = std::max(r.linf, err / peak);
    if (l.at_interface) r.interface_linf = std::max(r.interface_linf, err / peak);
  });
  r.l2 = std::sqrt(num / den);
  return r;
}

}  // namespace

RefinedProfileError refined_poiseuille(int n, const RefineOptions& o) {
  const Channel ch = poiseuille_channel(o, n, {n, 8, 8});
  const FluidConfig& c = ch.config;
  const double nu = ch.nu, umax = ch.peak, force = c.body_force[1];
  const RefinedBox box = o.wall_gap < 0 ? RefinedBox{{n / 4, 2, 2}, {3 * n / 4, 6, 6}}
                                        : RefinedBox{{o.wall_gap, 2, 2}, {n / 2, 6, 6}};
  auto r = with_two_levels(o, c, box, [&](auto& two) {
    two.initialize([](double, double, double) { return std::array<double, 4>{}; });
    return profile_error(
        two, n, umax, 2, nu,
        [&](const std::array<double, 3>& p) { return force / (2 * nu) * p[0] * (n - p[0]); }, o);
  });
  r.uniform_l2 = poiseuille_body_force(n, o).l2;
  return r;
}

RefinedProfileError refined_couette(int n, const RefineOptions& o) {
  const Channel ch = couette_channel(o, n, {8, 8, n});
  const FluidConfig& c = ch.config;
  const double nu = ch.nu, uwall = ch.peak;
  const RefinedBox box{{2, 2, n / 4}, {6, 6, 3 * n / 4}};
  auto r = with_two_levels(o, c, box, [&](auto& two) {
    two.initialize([](double, double, double) { return std::array<double, 4>{}; });
    return profile_error(
        two, n, uwall, 1, nu, [&](const std::array<double, 3>& p) { return uwall * p[2] / n; }, o);
  });
  r.uniform_l2 = couette(n, o).l2;
  return r;
}

DecayResult refined_taylor_green(int n, const RefineOptions& o) {
  FluidConfig c = base_config(o, {n, n, 6});
  const double nu = lattice::viscosity_from_tau(o.tau);
  const double k = 2 * std::numbers::pi / n;
  const double u0 = 0.02 * 32.0 / n;
  const RefinedBox box{{n / 4, n / 4, 2}, {3 * n / 4, 3 * n / 4, 4}};
  return with_two_levels(o, c, box, [&](auto& two) {
    two.initialize([&](double x, double y, double) {
      const double X = k * x, Y = k * y;
      const double p = -0.25 * u0 * u0 * (std::cos(2 * X) + std::cos(2 * Y));
      return std::array<double, 4>{3.0 * p, -u0 * std::cos(X) * std::sin(Y),
                                   u0 * std::sin(X) * std::cos(Y), 0.0};
    });
    auto energy = [&]() {
      double e = 0;
      for_each_leaf(two,
                    [&](const Leaf& l) { e += l.volume * (l.m[1] * l.m[1] + l.m[2] * l.m[2]); });
      return e;
    };
    const double t_visc = 1.0 / (nu * 2 * k * k);
    const int t1 = static_cast<int>(0.3 * t_visc), t2 = t1 + static_cast<int>(t_visc);
    // Around the middle and back: +x, +y, -x, -y.
    const int moves[][2] = {{0, 1}, {1, 1}, {0, -1}, {1, -1}};
    const auto advance = [&](int s) {
      two.step();
      if (o.move_every > 0 && s % o.move_every == o.move_every - 1) {
        const auto& m = moves[(s / o.move_every) % 4];
        regrid(two, o, m[0], m[1]);
      }
    };
    for (int s = 0; s < t1; ++s) advance(s);
    const double e1 = energy();
    for (int s = t1; s < t2; ++s) advance(s);
    const double e2 = energy();
    return decay_between(n, e1, e2, t1, t2, nu, k);
  });
}

MassResult refined_closed_box_mass(int n, int steps, const RefineOptions& o) {
  FluidConfig c = base_config(o, {n, n, n});
  c.boundaries = lattice::DomainBoundaries::closed_box();
  c.boundaries.faces[lattice::z_hi].velocity = {0.05, 0.02, 0};
  const double k = std::numbers::pi / n;
  const bool given = o.box.hi[0] > o.box.lo[0];
  const RefinedBox box =
      given ? o.box : RefinedBox{{n / 4, n / 4, n / 4}, {3 * n / 4, 3 * n / 4, 3 * n / 4}};
  return with_two_levels(o, c, box, [&](auto& two) {
    two.initialize([&](double x, double y, double z) {
      const double X = k * x, Y = k * y, Z = k * z;
      const double u0 = 0.03;
      return std::array<double, 4>{0.01 * std::cos(X) * std::cos(Y) * std::cos(Z),
                                   u0 * std::sin(X) * std::cos(Y) * std::sin(Z),
                                   -u0 * std::cos(X) * std::sin(Y) * std::sin(Z),
                                   0.5 * u0 * std::sin(2 * X) * std::sin(Y)};
    });
    MassResult r;
    r.steps = steps;
    r.initial = two.total_mass();
    for_each_leaf(two, [&](const Leaf& l) { r.sum_abs_f += l.volume * std::abs(l.m[0]); });
    const bool moving = o.move_every > 0 && o.move_axis >= 0;
    for (int s = 0; s < steps; ++s) {
      two.step();
      if (moving && s % o.move_every == o.move_every - 1)
        regrid(two, o, o.move_axis, (s / o.move_every) % 2 == 0 ? 1 : -1);
      if (moving || s % 100 == 99)
        r.max_abs_drift = std::max(r.max_abs_drift, std::abs(two.total_mass() - r.initial));
    }
    r.final = two.total_mass();
    r.max_abs_drift = std::max(r.max_abs_drift, std::abs(r.final - r.initial));
    r.final_max_speed =
        std::max(two.coarse().check_health().max_speed, two.fine().check_health().max_speed);
    return r;
  });
}

double convergence_order(const std::vector<RefinedProfileError>& runs) {
  std::vector<ProfileError> p;
  for (const auto& r : runs) p.push_back({r.n, r.l2, r.linf, r.steps, 0});
  return convergence_order(p);
}

}  // namespace settler::validation
