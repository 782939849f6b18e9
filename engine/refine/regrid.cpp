// Moving the refined box by one coarse cell (issue 36, stage b): the layer it leaves goes back
// to the coarse level, the layer it enters is filled from it, the rest of the fine field moves
// with the box. Both conversions are those of the coupling (two_level.hpp, Coupling::shifted)
// applied to whole cells, and each keeps its coarse cell's mass exactly.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "refine/two_level.hpp"

namespace settler::refine {

namespace d3q19 = lattice::d3q19;
using lattice::d3q19::kQ;

// The box's cells in the fine lattice: sub-cell d (bit a: the upper half along axis a) of the
// box's coarse cell c (box coordinates, 0 .. hi - lo - 1).
template <class T>
struct TwoLevelLattice<T>::FineField {
  const lattice::FluidLattice<T>& fine;
  std::size_t index(const std::array<int, 3>& c, int d) const {
    return fine.cell_index(2 * c[0] + (d & 1) + 2, 2 * c[1] + ((d >> 1) & 1) + 2,
                           2 * c[2] + ((d >> 2) & 1) + 2);
  }
};

template <class T>
void TwoLevelLattice<T>::move_box(int axis, int dir) {
  if (axis < 0 || axis > 2 || (dir != 1 && dir != -1))
    throw std::invalid_argument("refined box: a move is one coarse cell along x, y or z");
  if (fine_phase() != 0)
    throw std::logic_error("refined box: moved between the two fine steps of a coarse step");
  RefinedBox next = box_;
  next.lo[axis] += dir;
  next.hi[axis] += dir;
  const auto one_from_a_wall = [&](const RefinedBox& b) {
    return !coarse_.periodic(axis) && (b.lo[axis] == 1 || b.hi[axis] == coarse_cells(axis) - 1);
  };
  if (one_from_a_wall(next)) {
    // One cell from a wall is not allowed (validate()): the box goes on to the wall, or from it
    // to 2 cells away, in one regrid (between two walls a box 3 cells narrower than the space
    // goes from one wall to the other).
    while (one_from_a_wall(next)) {
      next.lo[axis] += dir;
      next.hi[axis] += dir;
    }
    return resize_box(next);
  }
  validate(next, coarse_.config());
  const FineField field{fine_};
  const int left = dir > 0 ? box_.lo[axis] : box_.hi[axis] - 1;
  restrict_cells([&](const std::array<int, 3>& c) { return c[axis] == left; }, field);
  // The cells both boxes hold keep their fine field, moved with the box: each population array
  // shifted by two fine cells along the axis, in place. The cells between the box's first and
  // last (shell cells and row padding among them) shift too: the shell's slots are written
  // afresh before each fine sweep and the ghosts by its boundary pass.
  const auto& n = fine_.shape();
  std::array<int, 3> step{0, 0, 0};
  step[axis] = 2 * dir;
  const std::size_t first = fine_.cell_index(2, 2, 2),
                    last = fine_.cell_index(n.nx - 3, n.ny - 3, n.nz - 3);
  const auto offset =
      static_cast<std::ptrdiff_t>(fine_.cell_index(2 + step[0], 2 + step[1], 2 + step[2])) -
      static_cast<std::ptrdiff_t>(first);
  for (int q = 0; q < kQ; ++q) {
    T* f = fine_.slot_base(q);
    std::memmove(f + first, f + first + offset, (last - first + 1) * sizeof(T));
  }
  const int entered = dir > 0 ? box_.hi[axis] : box_.lo[axis] - 1;
  prolong_cells(
      next, [&](const std::array<int, 3>& c) { return c[axis] == entered; },
      [&](const std::array<int, 3>& c) { return !refined(c[0], c[1], c[2]) || c[axis] == left; },
      field);
  box_ = wrapped(next, coarse_.config());
  // Beside a wall the tables depend on where the box is, not only on its shape.
  bool near_wall = near_wall_;
  for (int a = 0; a < 3; ++a)
    near_wall =
        near_wall || (!coarse_.periodic(a) && (box_.lo[a] < 2 || box_.hi[a] > coarse_cells(a) - 2));
  if (!near_wall) return shift_tables(axis, dir);
  // There the shell has fewer cells (none beyond a wall).
  clear_tables();
  build_tables();
  content_.assign(shell_fine_index_.size() * kQ, C(0));
  leave_ = content_;
  next_ = content_;
}

template <class T>
void TwoLevelLattice<T>::resize_box(const RefinedBox& box) {
  if (fine_phase() != 0)
    throw std::logic_error("refined box: resized between the two fine steps of a coarse step");
  validate(box, coarse_.config());
  const RefinedBox next = wrapped(box, coarse_.config()), old = box_;
  const auto in_next = [&](const std::array<int, 3>& c) { return contains(next, c); };
  // The fine lattice at the new size, allocated before anything changes (a failed allocation
  // leaves both levels as they were): the scene's tau and the force it holds now, its step
  // count (so the parity of the in-place storage); the cells both boxes hold are copied.
  lattice::FluidConfig cfg = fine_.config();
  cfg.shape = fine_config(coarse_.config(), next).shape;
  lattice::FluidLattice<T> grown(cfg);
  grown.restore_raw_steps(fine_.steps());
  grown.set_walls_in_sweep(fine_.walls_in_sweep());
  restrict_cells([&](const std::array<int, 3>& c) { return !in_next(c); }, FineField{fine_});
  const FineField from{fine_}, to{grown};
  for (int z = next.lo[2]; z < next.hi[2]; ++z)
    for (int y = next.lo[1]; y < next.hi[1]; ++y)
      for (int x = next.lo[0]; x < next.hi[0]; ++x) {
        const std::array<int, 3> c{x, y, z};
        if (!contains(old, c)) continue;
        std::array<int, 3> in_old, in_new;
        for (int a = 0; a < 3; ++a) {
          const int n = coarse_cells(a);
          in_new[a] = c[a] - next.lo[a];
          in_old[a] = coarse_.periodic(a) ? ((c[a] - old.lo[a]) % n + n) % n : c[a] - old.lo[a];
        }
        for (int d = 0; d < 8; ++d) {
          const std::size_t i = from.index(in_old, d), j = to.index(in_new, d);
          for (int q = 0; q < kQ; ++q) grown.slot(q, j) = fine_.slot(q, i);
        }
      }
  fine_ = std::move(grown);
  // Entered cells take their slopes from coarse cells that hold their fluid: those outside
  // both boxes, those just restricted and the other entered ones.
  prolong_cells(
      next, [&](const std::array<int, 3>& c) { return !contains(old, c); },
      [&](const std::array<int, 3>& c) { return !(contains(old, c) && in_next(c)); },
      FineField{fine_});
  box_ = next;
  clear_tables();
  build_tables();
  content_.assign(shell_fine_index_.size() * kQ, C(0));
  leave_ = content_;
  next_ = content_;
}

template <class T>
void TwoLevelLattice<T>::place_box(const RefinedBox& box) {
  validate(box, coarse_.config());
  const RefinedBox next = wrapped(box, coarse_.config());
  if (next.lo == box_.lo && next.hi == box_.hi) return;
  for (int a = 0; a < 3; ++a)
    if (next.hi[a] - next.lo[a] != box_.hi[a] - box_.lo[a])
      throw std::invalid_argument("refined box: placed at a box of another size");
  for (const RefinedBox* b : {static_cast<const RefinedBox*>(&box_), &next})
    for (int z = b->lo[2]; z < b->hi[2]; ++z)
      for (int y = b->lo[1]; y < b->hi[1]; ++y)
        for (int x = b->lo[0]; x < b->hi[0]; ++x)
          coarse_.set_fluid_index(coarse_index({x, y, z}), b != &next);
  box_ = next;
  clear_tables();
  build_tables();
  content_.assign(shell_fine_index_.size() * kQ, C(0));
  leave_ = content_;
  next_ = content_;
}

template <class T>
std::vector<double> TwoLevelLattice<T>::in_flight() const {
  if (fine_phase() == 0) return {};
  std::vector<double> v(content_.begin(), content_.end());
  v.insert(v.end(), leave_.begin(), leave_.end());
  v.insert(v.end(), slope_.begin(), slope_.end());
  return v;
}

template <class T>
void TwoLevelLattice<T>::restore_in_flight(const std::vector<double>& v) {
  if (v.empty()) return;
  const std::size_t n = content_.size();
  if (v.size() != 2 * n + slope_.size())
    throw std::runtime_error("refined box: the checkpoint's coupling state has another size");
  for (std::size_t i = 0; i < n; ++i) content_[i] = C(v[i]), leave_[i] = C(v[n + i]);
  std::copy(v.begin() + 2 * n, v.end(), slope_.begin());
}

// Only away from walls (move_box rebuilds the tables near one): there every slope cell's
// neighbours lie in the lattice, so which of them are usable does not change with the shift.
template <class T>
void TwoLevelLattice<T>::shift_tables(int axis, int dir) {
  for (SlopeCell& c : slope_cells_) {
    c.at[axis] += dir;
    c.own = coarse_index(c.at);
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> nb = c.at;
        nb[a] += side == 0 ? -1 : 1;
        c.neighbour[a][side] = coarse_index(nb);
      }
  }
  for (Interface& c : interface_) {
    c.at[axis] += dir;
    for (int q = 0; q < kQ; ++q) {
      const auto& e = d3q19::kE[q];
      c.coarse_index[q] = coarse_index({c.at[0] - e[0], c.at[1] - e[1], c.at[2] - e[2]});
    }
  }
}

// The layer the box leaves: each coarse cell takes the mean of its 8 sub-cells, shifted half a
// fine cell forward along each direction (the change over a fine cell from the difference
// between the cell's two halves along each axis); the mass the shift moves, from its rest.
template <class T>
void TwoLevelLattice<T>::restrict_cells(const CellTest& leaving, const FineField& old) {
  // Before the move: read from the fine field as it stands.
  const bool shifted = shifts(), from_equilibria = coupling_ == Coupling::shifted_eq;
  for (int z = box_.lo[2]; z < box_.hi[2]; ++z)
    for (int y = box_.lo[1]; y < box_.hi[1]; ++y)
      for (int x = box_.lo[0]; x < box_.hi[0]; ++x) {
        const std::array<int, 3> c{x, y, z}, in{x - box_.lo[0], y - box_.lo[1], z - box_.lo[2]};
        if (!leaving(c)) continue;
        std::array<double, kQ> v{};
        double moved = 0;
        for (int q = 0; q < kQ; ++q) {
          std::array<double, 3> half_diff{};
          for (int d = 0; d < 8; ++d) {
            const double f = double(fine_.slot(q, old.index(in, d)));
            v[q] += f / 8;
            // shifted_eq: the change of the sub-cells' equilibria, as gather() takes it.
            const double g = from_equilibria ? fine_equilibrium(old.index(in, d), q) : f;
            for (int a = 0; a < 3; ++a) half_diff[a] += ((d >> a) & 1 ? g : -g) / 4;
          }
          const auto& e = d3q19::kE[q];
          const double d =
              shifted && q != 0
                  ? 0.5 * (e[0] * half_diff[0] + e[1] * half_diff[1] + e[2] * half_diff[2])
                  : 0.0;
          v[q] += d;
          moved += d;
        }
        v[0] -= moved;
        const std::size_t i = coarse_index(c);
        coarse_.set_fluid_index(i, true);
        for (int q = 0; q < kQ; ++q) coarse_.slot(q, i) = T(v[q]);
      }
}

// The cells the box enters: each coarse cell's sub-cells reconstructed from it and its coarse
// neighbours whose coarse populations hold their fluid (those just restored among them),
// shifted half a fine cell back.
template <class T>
void TwoLevelLattice<T>::prolong_cells(const RefinedBox& next, const CellTest& entering,
                                       const CellTest& usable, const FineField& fresh) {
  // After the move: the field's box coordinates are those of the next box.
  const bool shifted = shifts();
  const auto f = [&](int q, const std::array<int, 3>& c) {
    return double(coarse_.slot(q, coarse_index(c)));
  };
  // A neighbour beyond a wall holds no fluid: the slope is one-sided there.
  const auto usable_here = [&](const std::array<int, 3>& c) { return in_domain(c) && usable(c); };
  for (int z = next.lo[2]; z < next.hi[2]; ++z)
    for (int y = next.lo[1]; y < next.hi[1]; ++y)
      for (int x = next.lo[0]; x < next.hi[0]; ++x) {
        const std::array<int, 3> c{x, y, z}, in{x - next.lo[0], y - next.lo[1], z - next.lo[2]};
        if (!entering(c)) continue;
        std::array<std::array<double, 3>, kQ> slope{};
        for (int q = 0; q < kQ; ++q)
          for (int a = 0; a < 3; ++a) {
            std::array<int, 3> lo = c, hi = c;
            --lo[a];
            ++hi[a];
            const bool ul = usable_here(lo), uh = usable_here(hi);
            const double vl = ul ? f(q, lo) : f(q, c), vh = uh ? f(q, hi) : f(q, c);
            slope[q][a] = (ul && uh) ? (vh - vl) / 2 : (vh - vl);
          }
        for (int d = 0; d < 8; ++d) {
          std::array<double, kQ> sub;
          double moved = 0;
          for (int q = 0; q < kQ; ++q) {
            const auto& e = d3q19::kE[q];
            double v = f(q, c), along = 0;
            for (int a = 0; a < 3; ++a) {
              v += ((d >> a) & 1 ? 0.25 : -0.25) * slope[q][a];
              along += e[a] * slope[q][a];
            }
            const double shift = shifted && q != 0 ? -0.25 * along : 0.0;
            sub[q] = v + shift;
            moved += shift;
          }
          sub[0] -= moved;
          const std::size_t at = fresh.index(in, d);
          for (int q = 0; q < kQ; ++q) fine_.slot(q, at) = T(sub[q]);
        }
        coarse_.set_fluid_index(coarse_index(c), false);
      }
}

template <class T>
int TwoLevelLattice<T>::follow(const RefinedBox& target_box) {
  const RefinedBox target = wrapped(target_box, coarse_.config());
  int moves = 0;
  for (int a = 0; a < 3; ++a) {
    if (target.hi[a] - target.lo[a] != box_.hi[a] - box_.lo[a])
      throw std::invalid_argument("refined box: a box follows a target of its own size only");
    int ahead = target.lo[a] - box_.lo[a];
    if (ahead == 0) continue;
    if (coarse_.periodic(a)) {
      // The short way round.
      const int n = coarse_cells(a);
      ahead = ((ahead % n) + n) % n;
      if (ahead > n / 2) ahead -= n;
    }
    move_box(a, ahead > 0 ? 1 : -1);
    ++moves;
  }
  return moves;
}

RefinedBox box_around(const std::array<double, 3>& centre, const std::array<int, 3>& size,
                      const lattice::FluidConfig& coarse) {
  const std::array<int, 3> n{coarse.shape.nx, coarse.shape.ny, coarse.shape.nz};
  RefinedBox b;
  for (int a = 0; a < 3; ++a) {
    const bool periodic = coarse.boundaries.faces[2 * a].kind == lattice::FaceKind::periodic;
    const int room =
        periodic ? n[a] - 4 : n[a] - least_gap(coarse, 2 * a) - least_gap(coarse, 2 * a + 1);
    if (size[a] < 1 || size[a] > room)
      throw std::invalid_argument(fmt::format(
          "refined box: {} cells along axis {} do not fit in {} ({} at most, with 2 cells from "
          "each face that is not a resting wall)",
          size[a], a, n[a], room));
    const int lo = static_cast<int>(std::lround(centre[a] - size[a] / 2.0));
    const int gap_lo = least_gap(coarse, 2 * a), gap_hi = least_gap(coarse, 2 * a + 1);
    b.lo[a] = periodic ? lo : std::clamp(lo, gap_lo, n[a] - gap_hi - size[a]);
    // Not one cell from a wall (validate()): at it.
    if (!periodic && b.lo[a] == 1) b.lo[a] = 0;
    if (!periodic && b.lo[a] + size[a] == n[a] - 1) b.lo[a] = n[a] - size[a];
    if (!periodic && (b.lo[a] == 1 || b.lo[a] + size[a] == n[a] - 1))
      throw std::invalid_argument(fmt::format(
          "refined box: {} cells along axis {} of {} lie one cell from a wall wherever they are; "
          "make it {}",
          size[a], a, n[a], n[a]));
    b.hi[a] = b.lo[a] + size[a];
  }
  return wrapped(b, coarse);
}

template void TwoLevelLattice<float>::move_box(int, int);
template void TwoLevelLattice<double>::move_box(int, int);
template void TwoLevelLattice<lattice::Fp16s>::move_box(int, int);
template int TwoLevelLattice<float>::follow(const RefinedBox&);
template void TwoLevelLattice<float>::resize_box(const RefinedBox&);
template void TwoLevelLattice<double>::resize_box(const RefinedBox&);
template void TwoLevelLattice<lattice::Fp16s>::resize_box(const RefinedBox&);
template void TwoLevelLattice<float>::place_box(const RefinedBox&);
template std::vector<double> TwoLevelLattice<float>::in_flight() const;
template void TwoLevelLattice<float>::restore_in_flight(const std::vector<double>&);
template int TwoLevelLattice<double>::follow(const RefinedBox&);
template void TwoLevelLattice<double>::place_box(const RefinedBox&);
template std::vector<double> TwoLevelLattice<double>::in_flight() const;
template void TwoLevelLattice<double>::restore_in_flight(const std::vector<double>&);
template int TwoLevelLattice<lattice::Fp16s>::follow(const RefinedBox&);
template void TwoLevelLattice<lattice::Fp16s>::place_box(const RefinedBox&);
template std::vector<double> TwoLevelLattice<lattice::Fp16s>::in_flight() const;
template void TwoLevelLattice<lattice::Fp16s>::restore_in_flight(const std::vector<double>&);

}  // namespace settler::refine
