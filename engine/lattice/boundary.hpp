// Conditions on the six faces of the box and the link table that applies them.
//
// The fluid step is a pull scheme, so a boundary condition is a value written, before the sweep,
// into the ghost slot an interior cell pulls from. Every such (cell, direction) pair is found
// once, when the lattice is built, and stored as a link: a copy with an added constant covers
// periodic faces, half-way bounce-back walls (moving or not), velocity inlets and zero-gradient
// outflow; pressure outlets need the cell's density and are kept apart.
// Where a link leaves through two faces at once (an edge of the box) a wall wins over an open
// face, and a periodic axis is wrapped first.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/enum_names.hpp"
#include "lattice/half.hpp"
#include "lattice/layout.hpp"

namespace settler::lattice {

enum class FaceKind { periodic, wall, velocity_inlet, pressure_outlet, outflow };
enum Face : int { x_lo = 0, x_hi, y_lo, y_hi, z_lo, z_hi };

inline const EnumNames<FaceKind>& enum_names(FaceKind) {
  static const EnumNames<FaceKind> t{{FaceKind::periodic, "periodic"},
                                     {FaceKind::wall, "wall"},
                                     {FaceKind::velocity_inlet, "velocity_inlet"},
                                     {FaceKind::pressure_outlet, "pressure_outlet"},
                                     {FaceKind::outflow, "outflow"}};
  return t;
}
const char* face_name(int face);

using Vec3 = std::array<double, 3>;

struct FaceCondition {
  FaceKind kind = FaceKind::periodic;
  Vec3 velocity{};       // wall: tangential wall velocity; velocity_inlet: inflow velocity
  double density = 0.0;  // pressure_outlet: delta-rho at the face (p = cs^2 delta-rho)
  // Optional velocity at a point of the face (lattice coordinates of the wall point, domain
  // [0, n] per axis); overrides `velocity` for walls and inlets, e.g. a parabolic inflow.
  std::function<Vec3(const Vec3&)> profile;
};

struct DomainBoundaries {
  std::array<FaceCondition, 6> faces{};
  static DomainBoundaries all_periodic() { return {}; }
  static DomainBoundaries closed_box();  // no-slip walls on all faces
};

// Throws std::invalid_argument naming the face and the problem.
void validate(const DomainBoundaries& b);

// A slot of a population array: direction q in the top byte, cell index below.
struct Slot {
  static constexpr int kShift = 56;
  static std::uint64_t pack(int q, std::size_t i) {
    return (static_cast<std::uint64_t>(q) << kShift) | static_cast<std::uint64_t>(i);
  }
  static int q(std::uint64_t s) { return static_cast<int>(s >> kShift); }
  static std::size_t i(std::uint64_t s) {
    return static_cast<std::size_t>(s & ((std::uint64_t{1} << kShift) - 1));
  }
};

// ghost[dst] = current[src] + add (the add in the arithmetic type of the storage T)
template <class T>
struct CopyLinks {
  std::vector<std::uint64_t> dst, src;
  std::vector<compute_t<T>> add;
  std::size_t size() const { return dst.size(); }
};

// Pressure outlet (non-equilibrium extrapolation): a ghost cell beyond the outlet takes the
// populations of its inner neighbour across the face, shifted in density:
// ghost(q) = f_q(inner) + 2 w_q (drho_face - drho(inner)), for each direction q it feeds.
struct PressureCell {
  std::size_t ghost, inner;
  std::uint32_t directions;  // bit q set: the ghost feeds an interior cell along q
  double density;
};

template <class T>
struct BoundaryLinks {
  CopyLinks<T> copies;
  std::vector<PressureCell> pressure;
  std::array<std::size_t, 5> count_by_kind{};  // links per FaceKind, for reports
};

template <class T>
BoundaryLinks<T> build_boundary_links(const Layout& layout, const DomainBoundaries& b);

}  // namespace settler::lattice
