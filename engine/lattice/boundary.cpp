// Construction of the domain boundary link table (see boundary.hpp).
#include "lattice/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

namespace settler::lattice {

const char* face_name(int face) {
  static const char* names[] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  return names[face];
}

DomainBoundaries DomainBoundaries::closed_box() {
  DomainBoundaries b;
  for (auto& f : b.faces) f.kind = FaceKind::wall;
  return b;
}

void validate(const DomainBoundaries& b) {
  for (int axis = 0; axis < 3; ++axis) {
    const auto& lo = b.faces[2 * axis];
    const auto& hi = b.faces[2 * axis + 1];
    if ((lo.kind == FaceKind::periodic) != (hi.kind == FaceKind::periodic))
      throw std::invalid_argument(
          fmt::format("boundaries.{}/{}: a periodic face needs a periodic opposite face",
                      face_name(2 * axis), face_name(2 * axis + 1)));
  }
  for (int face = 0; face < 6; ++face) {
    const auto& f = b.faces[face];
    const int axis = face / 2;
    for (double v : f.velocity)
      if (!std::isfinite(v) || std::abs(v) > 0.3)
        throw std::invalid_argument(fmt::format(
            "boundaries.{}.velocity: component {} must be finite and below 0.3 in lattice "
            "units (Mach number; lower the velocity scale)",
            face_name(face), v));
    if (f.kind == FaceKind::wall && f.velocity[axis] != 0.0)
      throw std::invalid_argument(fmt::format(
          "boundaries.{}.velocity: a wall may only move tangentially (normal component {})",
          face_name(face), f.velocity[axis]));
    if (f.kind == FaceKind::pressure_outlet &&
        (!std::isfinite(f.density) || std::abs(f.density) > 0.1))
      throw std::invalid_argument(
          fmt::format("boundaries.{}.density: delta-rho {} must be finite and within +-0.1",
                      face_name(face), f.density));
  }
}

namespace {

// Precedence where a link leaves through two faces: solid walls first, then inflow, then open.
int precedence(FaceKind k) {
  switch (k) {
    case FaceKind::wall:
      return 0;
    case FaceKind::velocity_inlet:
      return 1;
    case FaceKind::pressure_outlet:
      return 2;
    case FaceKind::outflow:
      return 3;
    case FaceKind::periodic:
      return 4;
  }
  return 5;
}

}  // namespace

template <class T>
BoundaryLinks<T> build_boundary_links(const Layout& L, const DomainBoundaries& b) {
  validate(b);
  const GridShape& s = L.shape();
  const int n[3] = {s.nx, s.ny, s.nz};
  bool periodic[3];
  for (int a = 0; a < 3; ++a) periodic[a] = b.faces[2 * a].kind == FaceKind::periodic;

  BoundaryLinks<T> out;
  std::unordered_map<std::size_t, std::size_t> pressure_by_ghost;
  auto on_shell = [&](int x, int y, int z) {
    return x == 1 || x == s.nx || y == 1 || y == s.ny || z == 1 || z == s.nz;
  };
  for (int z = 1; z <= s.nz; ++z)
    for (int y = 1; y <= s.ny; ++y)
      for (int x = 1; x <= s.nx; ++x) {
        if (!on_shell(x, y, z)) continue;
        const int c[3] = {x, y, z};
        const std::size_t cell = L.index(x, y, z);
        for (int q = 1; q < d3q19::kQ; ++q) {
          const auto& e = d3q19::kE[q];
          int src[3], wrapped[3];
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            src[a] = c[a] - e[a];
            wrapped[a] = src[a];
            if (periodic[a]) wrapped[a] = (src[a] - 1 + n[a]) % n[a] + 1;
            if (src[a] < 1 || src[a] > n[a]) inside = false;
          }
          if (inside) continue;  // ordinary streaming
          const std::size_t ghost = L.index(src[0], src[1], src[2]);
          bool wrapped_inside = true;
          int face = -1;
          for (int a = 0; a < 3; ++a) {
            if (wrapped[a] >= 1 && wrapped[a] <= n[a]) continue;
            wrapped_inside = false;
            const int f = 2 * a + (wrapped[a] > n[a] ? 1 : 0);
            if (face < 0 || precedence(b.faces[f].kind) < precedence(b.faces[face].kind)) face = f;
          }
          if (wrapped_inside) {
            out.copies.dst.push_back(Slot::pack(q, ghost));
            out.copies.src.push_back(Slot::pack(q, L.index(wrapped[0], wrapped[1], wrapped[2])));
            out.copies.add.push_back(0);
            out.count_by_kind[static_cast<int>(FaceKind::periodic)]++;
            continue;
          }
          const FaceCondition& fc = b.faces[face];
          // Open faces extrapolate from the ghost's own inner neighbour across the face (not
          // from the cell that pulls from it: they differ along the face for diagonal links).
          int inner[3];
          for (int a = 0; a < 3; ++a) inner[a] = std::clamp(wrapped[a], 1, n[a]);
          const std::size_t inner_cell = L.index(inner[0], inner[1], inner[2]);
          out.count_by_kind[static_cast<int>(fc.kind)]++;
          switch (fc.kind) {
            case FaceKind::wall:
            case FaceKind::velocity_inlet: {
              // Half-way bounce-back, the wall half a link from the cell (paper eq 2.8, q = 1/2).
              Vec3 u = fc.velocity;
              if (fc.profile) {
                const Vec3 wall_point = {x - 0.5 - 0.5 * e[0], y - 0.5 - 0.5 * e[1],
                                         z - 0.5 - 0.5 * e[2]};
                u = fc.profile(wall_point);
              }
              const double eu = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
              out.copies.dst.push_back(Slot::pack(q, ghost));
              out.copies.src.push_back(Slot::pack(d3q19::opposite(q), cell));
              out.copies.add.push_back(compute_t<T>(6.0 * d3q19::weight(q) * eu));
              break;
            }
            case FaceKind::outflow:  // zero normal gradient
              out.copies.dst.push_back(Slot::pack(q, ghost));
              out.copies.src.push_back(Slot::pack(q, inner_cell));
              out.copies.add.push_back(0);
              break;
            case FaceKind::pressure_outlet: {
              auto [it, fresh] = pressure_by_ghost.try_emplace(ghost, out.pressure.size());
              if (fresh) out.pressure.push_back({ghost, inner_cell, 0u, fc.density});
              out.pressure[it->second].directions |= 1u << q;
              break;
            }
            case FaceKind::periodic:
              break;  // unreachable: wrapped above
          }
        }
      }
  return out;
}

template BoundaryLinks<float> build_boundary_links<float>(const Layout&, const DomainBoundaries&);
template BoundaryLinks<double> build_boundary_links<double>(const Layout&, const DomainBoundaries&);
template BoundaryLinks<Fp16s> build_boundary_links<Fp16s>(const Layout&, const DomainBoundaries&);

}  // namespace settler::lattice
