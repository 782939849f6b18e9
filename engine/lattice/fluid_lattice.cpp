// The fluid lattice: storage, boundaries and the step (see fluid_lattice.hpp).
#include "lattice/fluid_lattice.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::lattice {

void validate(const FluidConfig& c) {
  const auto& s = c.shape;
  if (s.nx <= 0 || s.ny <= 0 || s.nz <= 0)
    throw std::invalid_argument(fmt::format(
        "shape: every axis needs at least one cell, got {} x {} x {}", s.nx, s.ny, s.nz));
  validate(c.collision);
  validate(c.boundaries);
  for (double f : c.body_force)
    if (!std::isfinite(f) || std::abs(f) > 1e-2)
      throw std::invalid_argument(fmt::format(
          "body_force: component {} must be finite and below 1e-2 in lattice units", f));
}

std::string Health::message() const {
  if (ok) return "healthy";
  return fmt::format("{} = {} at cell ({}, {}, {})", quantity, value, cell[0], cell[1], cell[2]);
}

namespace {
template <class T>
T* align64(std::vector<T>& v) {
  auto p = reinterpret_cast<std::uintptr_t>(v.data());
  return reinterpret_cast<T*>((p + 63) / 64 * 64);
}
// Rows padded to whole 64-byte lines (and at least 8 cells, one byte of fluid bits): a multiple
// of every dispatched target's vector, so the layout, and with it a checkpoint, is the same
// whichever target runs.
template <class T>
std::size_t row_multiple() {
  return std::max<std::size_t>({simd_lanes<T>(), 64 / sizeof(T), 8});
}
}  // namespace

template <class T>
FluidLattice<T>::FluidLattice(const FluidConfig& config)
    : config_((validate(config), config)),
      layout_(config.shape, row_multiple<T>()),
      store_(layout_.padded_cells()) {
  const std::size_t cells = layout_.padded_cells();
  fluid_bits_storage_.assign(cells / 8 + 128, 0);
  fluid_bits_ = align64(fluid_bits_storage_);
  for (int z = 0; z < shape().nz; ++z)
    for (int y = 0; y < shape().ny; ++y)
      for (int x = 0; x < shape().nx; ++x) set_fluid(x, y, z, true);
  if (config_.force_field) {
    for (int a = 0; a < 3; ++a) {
      force_storage_[a].assign(cells + 64, C(0));
      force_[a] = align64(force_storage_[a]);
    }
  }
  links_ = build_boundary_links<T>(layout_, config_.boundaries);
  first_touch();

  for (int q = 0; q < d3q19::kQ; ++q) offset_[q] = layout_.offset(q);
  const std::vector<std::uint8_t> in_sweep = build_wall_patches();
  const std::vector<std::uint8_t> none(in_sweep.size(), 0);
  for (std::uint64_t parity = 0; parity < 2; ++parity) {
    runs_[0][parity] = merge_copy_runs(parity, none);
    runs_[1][parity] = merge_copy_runs(parity, in_sweep);
  }
  args_.arrays = store_.arrays();
  args_.offset = offset_;
  args_.fluid_bits = fluid_bits_;
  args_.row_stride = layout_.row_stride();
  args_.nx = shape().nx;
  args_.ny = shape().ny;
  args_.nz = shape().nz;
  args_.collision = config_.collision;
  const bool uniform = std::any_of(config_.body_force.begin(), config_.body_force.end(),
                                   [](double f) { return f != 0.0; });
  args_.force_mode =
      config_.force_field ? ForceMode::field : (uniform ? ForceMode::uniform : ForceMode::none);
  for (int a = 0; a < 3; ++a) {
    args_.uniform_force[a] = C(config_.body_force[a]);
    args_.force_field[a] = force_[a];
  }
}

// The copy links of one parity as runs (see CopyRun). A link's slots are resolved to the array
// that holds them at this parity and an element index there; sorted by destination, successive
// links join a run while both arrays stay the same, both indices advance by the run's stride and
// the added constant is equal.
template <class T>
std::vector<typename FluidLattice<T>::CopyRun> FluidLattice<T>::merge_copy_runs(
    std::uint64_t parity, const std::vector<std::uint8_t>& skip) const {
  struct Resolved {
    int dst_array, src_array;
    std::ptrdiff_t dst, src;
    C add;
  };
  const auto resolve = [&](std::uint64_t slot, int& array, std::ptrdiff_t& element) {
    const int q = Slot::q(slot);
    const std::size_t i = Slot::i(slot);
    array = parity == 0 ? q : d3q19::opposite(q);
    element = static_cast<std::ptrdiff_t>(i) + (parity == 0 ? offset_[q] : 0);
  };
  const auto& c = links_.copies;
  std::vector<Resolved> links;
  links.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (skip[k]) continue;
    Resolved r;
    resolve(c.dst[k], r.dst_array, r.dst);
    resolve(c.src[k], r.src_array, r.src);
    r.add = c.add[k];
    links.push_back(r);
  }
  std::sort(links.begin(), links.end(), [](const Resolved& a, const Resolved& b) {
    return a.dst_array != b.dst_array ? a.dst_array < b.dst_array : a.dst < b.dst;
  });
  std::vector<CopyRun> runs;
  for (std::size_t k = 0; k < links.size();) {
    const Resolved& first = links[k];
    std::size_t end = k + 1;
    std::ptrdiff_t stride = 0;
    if (end < links.size()) {
      const Resolved& next = links[end];
      stride = next.dst - first.dst;
      if (next.dst_array == first.dst_array && next.src_array == first.src_array &&
          next.src - first.src == stride && next.add == first.add)
        for (++end; end < links.size(); ++end) {
          const Resolved& l = links[end];
          const Resolved& prev = links[end - 1];
          if (l.dst_array != first.dst_array || l.src_array != first.src_array ||
              l.dst - prev.dst != stride || l.src - prev.src != stride || l.add != first.add)
            break;
        }
    }
    runs.push_back({store_.array(first.dst_array) + first.dst,
                    store_.array(first.src_array) + first.src, end - k > 1 ? stride : 1, end - k,
                    first.add});
    k = end;
  }
  return runs;
}

// The copy links the sweep applies (see WallPatch), as patches per parity; returns which links
// they are. A link qualifies when it feeds a cell at x = 1 (x = nx) through the x_lo (x_hi) face
// and no lane writes its source during the sweep: the source slot's owner, the cell that slot
// streams into, is not interior (bounce-back and inlets: the ghost itself; a periodic wrap: the
// ghost on the far side). An outflow copies from the cell next door, which a lane rewrites, so
// its links stay in the pass, except where that cell streams into a ghost (edges, nx = 1).
template <class T>
std::vector<std::uint8_t> FluidLattice<T>::build_wall_patches() {
  const auto& c = links_.copies;
  std::vector<std::uint8_t> in_sweep(c.size(), 0);
  const GridShape& s = shape();
  const std::size_t rows = static_cast<std::size_t>(s.ny) * static_cast<std::size_t>(s.nz);
  const std::size_t sx = layout_.row_stride(), sy = static_cast<std::size_t>(s.ny) + 2;
  const auto coords = [&](std::size_t i) {
    return std::array<int, 3>{int(i % sx), int(i / sx % sy), int(i / (sx * sy))};
  };
  const auto at_parity = [&](std::uint64_t parity, std::uint64_t slot) {
    const int q = Slot::q(slot);
    return &slot_at_parity(parity, q, Slot::i(slot));
  };
  bool any = false;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const int q = Slot::q(c.dst[k]);
    const int ex = d3q19::kE[q][0];
    if (ex == 0) continue;
    const auto ghost = coords(Slot::i(c.dst[k]));
    if (ghost[0] != (ex > 0 ? 0 : s.nx + 1)) continue;  // enters through a y or z face only
    const int qs = Slot::q(c.src[k]);
    const auto owner = coords(static_cast<std::size_t>(
        static_cast<std::ptrdiff_t>(Slot::i(c.src[k])) + layout_.offset(qs)));
    if (layout_.interior(owner[0], owner[1], owner[2])) continue;
    if (!any) {
      for (auto& p : patches_) p.assign(rows * kWallPatches, WallPatch<T>{});
      any = true;
    }
    const int y = ghost[1] + d3q19::kE[q][1], z = ghost[2] + d3q19::kE[q][2];
    const std::size_t row = static_cast<std::size_t>(y - 1) +
                            static_cast<std::size_t>(s.ny) * static_cast<std::size_t>(z - 1);
    for (std::uint64_t parity = 0; parity < 2; ++parity)
      patches_[parity][row * kWallPatches + static_cast<std::size_t>(wall_patch_index(q))] = {
          at_parity(parity, c.src[k]), c.add[k]};
    in_sweep[k] = 1;
    ++in_sweep_links_;
  }
  return in_sweep;
}

// Fault the pages in with the sweep's own thread decomposition.
template <class T>
void FluidLattice<T>::first_touch() {
  const std::size_t plane = layout_.plane_stride();
  const int planes = shape().nz + 2;
  for (int q = 0; q < d3q19::kQ; ++q) {
    T* a = store_.array(q);
#pragma omp parallel for schedule(static)
    for (int z = 0; z < planes; ++z) std::memset(a + plane * z, 0, plane * sizeof(T));
  }
}

template <class T>
void FluidLattice<T>::set_fluid(int x, int y, int z, bool fluid) {
  set_fluid_index(cell_index(x, y, z), fluid);
}

template <class T>
void FluidLattice<T>::set_fluid_index(std::size_t i, bool fluid) {
  const auto bit = static_cast<std::uint8_t>(1u << (i % 8));
  if (fluid)
    fluid_bits_[i / 8] |= bit;
  else
    fluid_bits_[i / 8] &= static_cast<std::uint8_t>(~bit);
}

template <class T>
bool FluidLattice<T>::is_fluid(int x, int y, int z) const {
  const std::size_t i = cell_index(x, y, z);
  return (fluid_bits_[i / 8] >> (i % 8)) & 1u;
}

template <class T>
void FluidLattice<T>::set_force(int x, int y, int z, const Vec3& f) {
  if (!config_.force_field)
    throw std::logic_error("set_force: the lattice was built without a force field");
  const std::size_t i = cell_index(x, y, z);
  for (int a = 0; a < 3; ++a) force_[a][i] = C(f[a]);
}

template <class T>
void FluidLattice<T>::set_uniform_force(const Vec3& f) {
  if (args_.force_mode != ForceMode::uniform)
    throw std::logic_error("set_uniform_force: the lattice was built without a uniform force");
  for (double x : f)
    if (!(std::abs(x) < 1e-2))
      throw std::invalid_argument(fmt::format(
          "set_uniform_force: component {} must be finite and below 1e-2 in lattice units", x));
  config_.body_force = f;
  for (int a = 0; a < 3; ++a) args_.uniform_force[a] = C(f[a]);
}

template <class T>
Vec3 FluidLattice<T>::force_at(std::size_t i) const {
  if (config_.force_field)
    return {double(force_[0][i]), double(force_[1][i]), double(force_[2][i])};
  return config_.body_force;
}

template <class T>
void FluidLattice<T>::initialize(const std::function<std::array<double, 4>(int, int, int)>& init) {
  const auto& s = shape();
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        const std::size_t i = cell_index(x, y, z);
        const bool fluid = is_fluid(x, y, z);
        const auto m = init(x, y, z);
        const double u2 = m[1] * m[1] + m[2] * m[2] + m[3] * m[3];
        for (int q = 0; q < d3q19::kQ; ++q) {
          const auto& e = d3q19::kE[q];
          const double eu = e[0] * m[1] + e[1] * m[2] + e[2] * m[3];
          const double feq = d3q19::weight(q) * (m[0] + 3 * eu + 4.5 * eu * eu - 1.5 * u2);
          slot(q, i) = fluid ? T(feq) : T(0);
        }
      }
}

template <class T>
void FluidLattice<T>::apply_domain_boundaries() {
  // The links are logical slots resolved for this parity. Destinations are ghost slots and
  // sources interior ones, so no link reads what another writes.
  copy_runs(runs_[walls_in_sweep_][steps_ % 2]);

  // Pressure outlet by non-equilibrium extrapolation: the ghost takes the boundary cell's
  // populations with the density shifted so that drho, extrapolated linearly, equals the
  // prescribed value on the face (half a cell out). The velocity terms of the equilibria cancel,
  // and a linear pressure field with any shear profile is reproduced exactly.
  const std::size_t np = links_.pressure.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < np; ++k) {
    const PressureCell& pc = links_.pressure[k];
    const std::size_t i = pc.inner;
    double drho = 0;
    for (int q = 0; q < d3q19::kQ; ++q) drho += double(slot(q, i));
    const double shift = 2.0 * (pc.density - drho);
    for (int q = 1; q < d3q19::kQ; ++q) {
      if (!((pc.directions >> q) & 1u)) continue;
      slot(q, pc.ghost) = T(double(slot(q, i)) + d3q19::weight(q) * shift);
    }
  }
}

template <class T>
void FluidLattice<T>::collide_stream() {
  args_.odd = steps_ % 2 == 1;
  const auto& patches = patches_[steps_ % 2];
  args_.wall_patches = walls_in_sweep_ && !patches.empty() ? patches.data() : nullptr;
  stream_collide<T>(args_);
  ++steps_;
}

template <class T>
void FluidLattice<T>::step() {
  apply_domain_boundaries();
  collide_stream();
}

template <class T>
std::array<double, 4> FluidLattice<T>::macroscopic_at(int x, int y, int z) const {
  return moments(cell_index(x, y, z));
}

template <class T>
std::array<double, 4> FluidLattice<T>::moments(std::size_t i) const {
  // Summed in the groups the kernels use (collision_ops.hpp, moments), which a mirror of the
  // lattice maps onto themselves: a mirrored cell's moments are the mirrored moments to the
  // last bit in double too (in float every order is exact).
  static_assert(d3q19::kE[7][0] == 1 && d3q19::kE[7][1] == 1 && d3q19::kE[9][1] == -1 &&
                    d3q19::kE[13][2] == -1 && d3q19::kE[17][2] == -1,
                "the grouping below follows d3q19.hpp's order");
  const auto f = [&](int q) { return double(slot(q, i)); };
  const auto s = [&](int a, int b) { return f(a) + f(b); };
  const auto d = [&](int a, int b) { return f(a) - f(b); };
  std::array<double, 4> m{
      f(0) + ((s(1, 2) + s(3, 4)) + s(5, 6)) +
          ((s(7, 8) + s(9, 10)) + (s(11, 12) + s(13, 14)) + (s(15, 16) + s(17, 18))),
      d(1, 2) + ((d(7, 8) + d(9, 10)) + (d(11, 12) + d(13, 14))),
      d(3, 4) + ((d(7, 8) - d(9, 10)) + (d(15, 16) + d(17, 18))),
      d(5, 6) + ((d(11, 12) - d(13, 14)) + (d(15, 16) - d(17, 18)))};
  const Vec3 F = force_at(i);
  for (int a = 0; a < 3; ++a) m[a + 1] -= 0.5 * F[a];
  return m;
}

template <class T>
void FluidLattice<T>::macroscopic(MacroFields& out) const {
  const auto& s = shape();
  out.shape = s;
  const std::size_t n = s.cells();
  out.drho.assign(n, 0);
  out.ux.assign(n, 0);
  out.uy.assign(n, 0);
  out.uz.assign(n, 0);
  out.fluid.assign(n, 0);
#pragma omp parallel for collapse(2) schedule(static)
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        const std::size_t o = out.index(x, y, z);
        if (!is_fluid(x, y, z)) continue;
        const auto m = macroscopic_at(x, y, z);
        out.drho[o] = m[0];
        out.ux[o] = m[1];
        out.uy[o] = m[2];
        out.uz[o] = m[3];
        out.fluid[o] = 1;
      }
}

template <class T>
double FluidLattice<T>::total_mass() const {
  const auto& s = shape();
  double mass = 0;
#pragma omp parallel for collapse(2) reduction(+ : mass) schedule(static)
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        if (!is_fluid(x, y, z)) continue;
        const std::size_t i = cell_index(x, y, z);
        for (int q = 0; q < d3q19::kQ; ++q) mass += double(slot(q, i));
      }
  return mass;
}

template <class T>
Health FluidLattice<T>::check_health(double max_speed) const {
  const auto& s = shape();
  Health worst;
  double vmax = 0, energy = 0, mass = 0;
  bool bad = false;
  std::array<int, 3> bad_cell{};
  double bad_value = 0;
  std::string bad_quantity;
#pragma omp parallel reduction(+ : energy, mass)
  {
    double local_max = 0;
#pragma omp for collapse(2) schedule(static)
    for (int z = 0; z < s.nz; ++z)
      for (int y = 0; y < s.ny; ++y)
        for (int x = 0; x < s.nx; ++x) {
          if (!is_fluid(x, y, z)) continue;
          const auto m = macroscopic_at(x, y, z);
          const double u2 = m[1] * m[1] + m[2] * m[2] + m[3] * m[3];
          const double speed = std::sqrt(u2);
          const bool finite = std::isfinite(m[0]) && std::isfinite(speed);
          if (finite) {
            local_max = std::max(local_max, speed);
            energy += 0.5 * (1 + m[0]) * u2;
            mass += m[0];
          }
          if (!finite || speed > max_speed || std::abs(m[0]) > 0.5) {
#pragma omp critical(settler_health)
            if (!bad) {
              bad = true;
              bad_cell = {x, y, z};
              bad_quantity =
                  !finite ? "non-finite value" : (speed > max_speed ? "speed" : "delta-rho");
              bad_value = !finite ? std::numeric_limits<double>::quiet_NaN()
                                  : (speed > max_speed ? speed : m[0]);
            }
          }
        }
#pragma omp critical(settler_health_max)
    vmax = std::max(vmax, local_max);
  }
  worst.max_speed = vmax;
  worst.kinetic_energy = energy;
  worst.mass = mass;
  if (bad) {
    worst.ok = false;
    worst.quantity = bad_quantity;
    worst.value = bad_value;
    worst.cell = bad_cell;
  }
  return worst;
}

template <class T>
double FluidLattice<T>::largest_population() const {
  const std::size_t n = store_.elems_per_array();
  if constexpr (is_half_v<T>) {
    // The largest code's magnitude is the largest value; FP16S's inf and NaN codes lie above
    // every finite one.
    const std::uint16_t limit = 0x7BFF;
    std::uint16_t largest = 0;
#pragma omp parallel for reduction(max : largest) schedule(static)
    for (int q = 0; q < d3q19::kQ; ++q) {
      const auto* f = reinterpret_cast<const std::uint16_t*>(store_.array(q));
      std::uint16_t m = 0;
#pragma omp simd reduction(max : m)
      for (std::size_t i = 0; i < n; ++i) m = std::max<std::uint16_t>(m, f[i] & 0x7FFFu);
      largest = std::max(largest, m);
    }
    return largest > limit ? std::numeric_limits<double>::infinity()
                           : double(T::from_bits(largest));
  } else {
    T largest = 0;
    bool non_finite = false;
#pragma omp parallel for reduction(max : largest) reduction(|| : non_finite) schedule(static)
    for (int q = 0; q < d3q19::kQ; ++q) {
      const T* f = store_.array(q);
      T m = 0, sum = 0;  // a NaN or inf anywhere makes the sum non-finite
#pragma omp simd reduction(max : m) reduction(+ : sum)
      for (std::size_t i = 0; i < n; ++i) {
        m = std::max(m, std::abs(f[i]));
        sum += f[i];
      }
      largest = std::max(largest, m);
      non_finite = non_finite || !std::isfinite(sum);
    }
    return non_finite ? std::numeric_limits<double>::infinity() : double(largest);
  }
}

template <class T>
double FluidLattice<T>::bytes_per_cell() const {
  const auto& c = links_.copies;
  const double links = double(c.size()) * (2 * sizeof(std::uint64_t) + sizeof(C)) +
                       double(links_.pressure.size() * sizeof(PressureCell)) +
                       double((runs_[1][0].size() + runs_[1][1].size()) * sizeof(CopyRun)) +
                       double((patches_[0].size() + patches_[1].size()) * sizeof(WallPatch<T>));
  const double bytes = double(store_.bytes_reserved()) + double(fluid_bits_storage_.size()) +
                       double(3 * force_storage_[0].size() * sizeof(C)) + links;
  return bytes / double(shape().cells());
}

template class FluidLattice<float>;
template class FluidLattice<double>;
template class FluidLattice<Fp16s>;

}  // namespace settler::lattice
