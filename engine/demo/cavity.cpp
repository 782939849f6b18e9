// The lid-driven cavity demo (see cavity.hpp).
#include "demo/cavity.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "io/field_output.hpp"

namespace settler::demo {

namespace {

template <class T>
CavityResult run(const CavityOptions& o, const lattice::FluidConfig& cfg, long steps,
                 const std::function<void(const std::string&)>& progress) {
  lattice::FluidLattice<T> lat(cfg);
  lat.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  const int n = o.size;
  io::FieldSeriesWriter writer(o.out, "fields", true, {{0, n / 2}, {1, n / 2}, {2, n / 2}});
  lattice::MacroFields fields;
  auto snapshot = [&] {
    lat.macroscopic(fields);
    writer.write(fields, lat.steps(), double(lat.steps()));
  };
  CavityResult r;
  r.tau = cfg.collision.tau;
  snapshot();
  ++r.snapshots;
  const long every = std::max<long>(1, steps / std::max(1, o.snapshots));
  const long check_every = 100;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last_report = t0;
  double max_speed = 0;
  for (long s = 1; s <= steps; ++s) {
    lat.step();
    if (s % check_every == 0 || s == steps) {
      const auto h = lat.check_health();
      if (!h.ok)
        throw std::runtime_error(fmt::format("diverged at step {}: {} (lower --re or raise --size)",
                                             lat.steps(), h.message()));
      max_speed = h.max_speed;
    }
    if (s % every == 0 || s == steps) {
      snapshot();
      ++r.snapshots;
    }
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_report).count() >= 1.0 || s == steps) {
      last_report = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      const double mlups = double(s) * double(cfg.shape.cells()) / el * 1e-6;
      const double eta = el / double(s) * double(steps - s);
      progress(fmt::format("step {:>7}/{} ({:3.0f}%)  {:7.1f} MLUPS  max|u| {:.4f}  ETA {:.0f} s",
                           s, steps, 100.0 * double(s) / double(steps), mlups, max_speed, eta));
    }
  }
  r.steps = steps;
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.mlups = double(steps) * double(cfg.shape.cells()) / r.seconds * 1e-6;
  r.max_speed = max_speed;
  r.index = writer.index_path();
  return r;
}

}  // namespace

CavityResult run_cavity(const CavityOptions& o,
                        const std::function<void(const std::string&)>& progress) {
  if (o.size < 8 || o.size > 512)
    throw std::invalid_argument(fmt::format("--size {} must be within 8..512 cells", o.size));
  if (!std::isfinite(o.reynolds) || o.reynolds <= 0)
    throw std::invalid_argument(fmt::format("--re {} must be a positive number", o.reynolds));
  if (o.steps < 0) throw std::invalid_argument("--steps must not be negative");
  if (o.snapshots < 1 || o.snapshots > 1000)
    throw std::invalid_argument(fmt::format("--snapshots {} must be within 1..1000", o.snapshots));
  const double nu = o.lid_speed * o.size / o.reynolds;
  const double tau = lattice::tau_from_viscosity(nu);
  constexpr double kMinTau = 0.505;  // below this the coarse cavity corners go unstable
  if (tau < kMinTau) {
    const int need = static_cast<int>(std::ceil((kMinTau - 0.5) / 3.0 * o.reynolds / o.lid_speed));
    throw std::invalid_argument(fmt::format(
        "--re {} at --size {} gives tau = {:.4f} (< {}): raise --size to at least {} or lower --re",
        o.reynolds, o.size, tau, kMinTau, need));
  }
  lattice::FluidConfig cfg;
  cfg.shape = {o.size, o.size, o.size};
  cfg.collision.kind = o.collision;
  cfg.collision.tau = tau;
  cfg.boundaries = lattice::DomainBoundaries::closed_box();
  cfg.boundaries.faces[lattice::z_hi].velocity = {o.lid_speed, 0, 0};
  const long steps =
      o.steps > 0 ? o.steps : static_cast<long>(std::ceil(10.0 * o.size / o.lid_speed));
  return lattice::with_storage_type(
      o.precision, [&](auto storage) { return run<decltype(storage)>(o, cfg, steps, progress); });
}

}  // namespace settler::demo
