// The two-level lattice and its volumetric coupling (see two_level.hpp).
#include "refine/two_level.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <omp.h>

namespace settler::refine {

namespace d3q19 = lattice::d3q19;
using lattice::d3q19::kQ;

namespace {

const char* axis_name(int a) {
  return a == 0 ? "x" : (a == 1 ? "y" : "z");
}

int axis_cells(const lattice::GridShape& s, int a) {
  return a == 0 ? s.nx : (a == 1 ? s.ny : s.nz);
}

int wrap(int c, int n) {
  return ((c % n) + n) % n;
}

// The coarse cell holding fine coordinate f of the fine lattice (shell included), per axis.
int coarse_of(int f, int lo) {
  return lo - 1 + static_cast<int>(std::floor(f / 2.0));
}

}  // namespace

namespace {
bool periodic_axis(const lattice::FluidConfig& c, int axis) {
  return c.boundaries.faces[2 * axis].kind == lattice::FaceKind::periodic;
}
}  // namespace

int least_gap(const lattice::FluidConfig& coarse, int face) {
  const lattice::FaceCondition& f = coarse.boundaries.faces[face];
  const bool resting =
      f.kind == lattice::FaceKind::wall && !f.profile && f.velocity == lattice::Vec3{0, 0, 0};
  return resting ? 0 : 2;
}

void validate(const RefinedBox& box, const lattice::FluidConfig& coarse) {
  for (int a = 0; a < 3; ++a) {
    const int n = axis_cells(coarse.shape, a), size = box.hi[a] - box.lo[a];
    if (size <= 0)
      throw std::invalid_argument(fmt::format("refined box: empty along {} ({} to {})",
                                              axis_name(a), box.lo[a], box.hi[a]));
    if (periodic_axis(coarse, a)) {
      // Across a periodic face the box wraps; its shell and the cells the shell's slopes draw
      // from must not meet the box from its other side.
      if (size > n - 4)
        throw std::invalid_argument(fmt::format(
            "refined box: {} cells along the periodic axis {} of {}; at most {} fit with the "
            "shell and its neighbours",
            size, axis_name(a), n, n - 4));
      continue;
    }
    // The shell of interface cells and the cells it draws from must be interior coarse cells,
    // but at a resting wall, which the fine level holds itself.
    const int lo = least_gap(coarse, 2 * a), hi = least_gap(coarse, 2 * a + 1);
    if (box.lo[a] < lo || box.hi[a] > n - hi)
      throw std::invalid_argument(fmt::format(
          "refined box: along {} it spans cells {} to {} of {}; it must stay within {} to {} "
          "(2 cells from a face that is not a resting wall)",
          axis_name(a), box.lo[a], box.hi[a], n, lo, n - hi));
    // One cell from a wall the shell would lie along the wall over a whole face of the box,
    // where its contents turn (two_level.cpp, "walls"): measured first order there.
    if (box.lo[a] == 1 || box.hi[a] == n - 1)
      throw std::invalid_argument(fmt::format(
          "refined box: along {} it spans cells {} to {} of {}, one cell from a wall; it reaches "
          "the wall or keeps 2 cells from it",
          axis_name(a), box.lo[a], box.hi[a], n));
  }
}

RefinedBox wrapped(RefinedBox box, const lattice::FluidConfig& coarse) {
  for (int a = 0; a < 3; ++a)
    if (periodic_axis(coarse, a)) {
      const int n = axis_cells(coarse.shape, a), shift = box.lo[a] - wrap(box.lo[a], n);
      box.lo[a] -= shift;
      box.hi[a] -= shift;
    }
  return box;
}

lattice::FluidConfig fine_config(const lattice::FluidConfig& coarse, const RefinedBox& box) {
  lattice::FluidConfig f = coarse;
  f.shape = {2 * (box.hi[0] - box.lo[0]) + 4, 2 * (box.hi[1] - box.lo[1]) + 4,
             2 * (box.hi[2] - box.lo[2]) + 4};
  f.collision.tau = 2 * (coarse.collision.tau - 0.5) + 0.5;
  for (auto& g : f.body_force) g /= 2;
  // The fine lattice's faces touch only shell cells, which are not fluid: nothing pulls from
  // its ghosts, so the faces' kind does not matter.
  f.boundaries = lattice::DomainBoundaries::all_periodic();
  f.force_field = false;
  return f;
}

template <class T>
TwoLevelLattice<T>::TwoLevelLattice(const lattice::FluidConfig& coarse, const RefinedBox& box,
                                    Coupling coupling)
    : box_((validate(box, coarse), wrapped(box, coarse))),
      coupling_(coupling),
      coarse_(coarse),
      fine_(fine_config(coarse, box)) {
  if (coarse.force_field)
    throw std::invalid_argument("refined box: a per-cell force field is not supported yet");
  // Measured (docs/VERIFICATION.md, "Refinement"): TRT's antisymmetric relaxation time, fixed by
  // its magic parameter, is far from the acoustic scaling near tau 1/2, and the channel flows
  // diverged at tau_c 0.52 while they ran at 0.55.
  if (coarse.collision.kind == lattice::CollisionKind::trt && coarse.collision.tau < kTrtTauMin)
    throw std::invalid_argument(fmt::format(
        "refined box: TRT needs tau_c >= {} across the interface (it diverged at 0.52), this has "
        "{}; use mrt or rr",
        kTrtTauMin, coarse.collision.tau));
  for (int z = box_.lo[2]; z < box_.hi[2]; ++z)
    for (int y = box_.lo[1]; y < box_.hi[1]; ++y)
      for (int x = box_.lo[0]; x < box_.hi[0]; ++x)
        coarse_.set_fluid_index(coarse_index({x, y, z}), false);
  build_tables();
  content_.assign(shell_fine_index_.size() * kQ, C(0));
  leave_ = content_;
  next_ = content_;
}

template <class T>
std::array<int, 3> TwoLevelLattice<T>::fine_extent() const {
  const auto& s = fine_.shape();
  return {s.nx, s.ny, s.nz};
}

template <class T>
bool TwoLevelLattice<T>::contains(const RefinedBox& b, const std::array<int, 3>& c) const {
  for (int a = 0; a < 3; ++a) {
    const int size = b.hi[a] - b.lo[a];
    const int from_lo =
        coarse_.periodic(a) ? wrap(c[a] - b.lo[a], coarse_cells(a)) : c[a] - b.lo[a];
    if (from_lo < 0 || from_lo >= size) return false;
  }
  return true;
}

template <class T>
bool TwoLevelLattice<T>::in_domain(const std::array<int, 3>& c) const {
  for (int a = 0; a < 3; ++a)
    if (!coarse_.periodic(a) && (c[a] < 0 || c[a] >= coarse_cells(a))) return false;
  return true;
}

template <class T>
bool TwoLevelLattice<T>::refined(int x, int y, int z) const {
  return contains(box_, {x, y, z});
}

template <class T>
int TwoLevelLattice<T>::coarse_cells(int axis) const {
  return axis_cells(coarse_.shape(), axis);
}

template <class T>
std::size_t TwoLevelLattice<T>::coarse_index(const std::array<int, 3>& c) const {
  std::array<int, 3> w = c;
  for (int a = 0; a < 3; ++a)
    if (coarse_.periodic(a)) w[a] = wrap(c[a], coarse_cells(a));
  return coarse_.cell_index(w[0], w[1], w[2]);
}

// Fine coordinates of the fine lattice (box and shell), 0-based, and what lies where.
template <class T>
struct TwoLevelLattice<T>::Geometry {
  std::array<int, 3> n, lo;
  std::array<int, 3> coarse_n;     // coarse cells per axis
  std::array<bool, 3> periodic{};  // per axis, of the coarse lattice
  bool inside(const std::array<int, 3>& f) const {
    for (int a = 0; a < 3; ++a)
      if (f[a] < 0 || f[a] >= n[a]) return false;
    return true;
  }
  bool in_box(const std::array<int, 3>& f) const {
    for (int a = 0; a < 3; ++a)
      if (f[a] < 2 || f[a] >= n[a] - 2) return false;
    return true;
  }
  std::array<int, 3> coarse_cell(const std::array<int, 3>& f) const {
    return {coarse_of(f[0], lo[0]), coarse_of(f[1], lo[1]), coarse_of(f[2], lo[2])};
  }
  // Whether fine position f (within the fine lattice or not) lies beyond a wall: outside the
  // coarse lattice along an axis that is not periodic. validate() lets only resting walls come
  // so near.
  bool beyond(const std::array<int, 3>& f) const {
    const auto c = coarse_cell(f);
    for (int a = 0; a < 3; ++a)
      if (!periodic[a] && (c[a] < 0 || c[a] >= coarse_n[a])) return true;
    return false;
  }
  bool in_shell(const std::array<int, 3>& f) const { return inside(f) && shell_of[flat(f)] >= 0; }
  std::size_t flat(const std::array<int, 3>& f) const {
    return static_cast<std::size_t>(f[0]) +
           static_cast<std::size_t>(n[0]) * (f[1] + static_cast<std::size_t>(n[1]) * f[2]);
  }
  // A content: where it is, and its direction. One fine step moves it along its direction, or,
  // where that would take it beyond a wall, turns it round in place (half-way bounce-back).
  struct State {
    std::array<int, 3> at;
    int q;
  };
  State forward(const State& s) const {
    State t{s.at, s.q};
    for (int a = 0; a < 3; ++a) t.at[a] += d3q19::kE[s.q][a];
    return beyond(t.at) ? State{s.at, d3q19::opposite(s.q)} : t;
  }
  // Where a content was one fine step earlier.
  State back(const State& s) const {
    State t{s.at, s.q};
    for (int a = 0; a < 3; ++a) t.at[a] -= d3q19::kE[s.q][a];
    return beyond(t.at) ? State{s.at, d3q19::opposite(s.q)} : t;
  }
  // A fine cell's centre from its coarse cell's, in coarse units, per axis.
  static double offset_of(int f) { return ((f % 2) + 2) % 2 == 0 ? -0.25 : 0.25; }
  std::vector<std::int64_t> shell_of;  // shell index by flat(), -1 in the box and beyond walls
  std::vector<std::array<int, 3>> shell;
  std::map<std::size_t, std::uint32_t> slope_id;  // slope cell by padded coarse index
};

template <class T>
void TwoLevelLattice<T>::clear_tables() {
  shell_fine_index_.clear();
  shell_interface_.clear();
  shell_offset_.clear();
  for (auto& step : sources_)
    for (auto& d : step) d = {};
  for (auto* lists : {&exploded_, &feeds_, &coalesced_, &sloped_})
    for (auto& l : *lists) l.clear();
  interface_.clear();
  slope_cells_.clear();
  coarse_sources_.clear();
  for (auto& st : stencils_) st.clear();
  for (auto& w : walls_) w.clear();
}

template <class T>
void TwoLevelLattice<T>::build_tables() {
  Geometry g{fine_extent(), box_.lo, {}, {}, {}, {}, {}};
  near_wall_ = false;
  for (int a = 0; a < 3; ++a) {
    g.coarse_n[a] = coarse_cells(a);
    g.periodic[a] = coarse_.periodic(a);
    near_wall_ =
        near_wall_ || (!g.periodic[a] && (box_.lo[a] < 2 || box_.hi[a] > g.coarse_n[a] - 2));
  }
  build_shell(g);
  build_interfaces(g);
  build_sources(g);
}

template <class T>
std::uint32_t TwoLevelLattice<T>::slope_cell_of(Geometry& g, const std::array<int, 3>& c) {
  const std::size_t own = coarse_index(c);
  if (const auto it = g.slope_id.find(own); it != g.slope_id.end()) return it->second;
  SlopeCell cell{c, own, {}, {}};
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      std::array<int, 3> nb = c;
      nb[a] += side == 0 ? -1 : 1;
      cell.neighbour[a][side] = coarse_index(nb);
      cell.usable[a][side] = in_domain(nb) && !refined(nb[0], nb[1], nb[2]);
    }
  slope_cells_.push_back(cell);
  return g.slope_id[own] = static_cast<std::uint32_t>(slope_cells_.size() - 1);
}

// Shell cells, numbered in x-fastest order; they are not fluid on the fine level, nor are the
// fine cells beyond a wall.
template <class T>
void TwoLevelLattice<T>::build_shell(Geometry& g) {
  const auto& n = g.n;
  g.shell_of.assign(static_cast<std::size_t>(n[0]) * n[1] * n[2], -1);
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        const std::array<int, 3> f{x, y, z};
        if (g.in_box(f)) continue;
        if (g.beyond(f)) {
          // The shell's place beyond a wall: solid, the box's cells bounce back off it.
          fine_.set_fluid(x, y, z, false);
          continue;
        }
        g.shell_of[g.flat(f)] = static_cast<std::int64_t>(g.shell.size());
        g.shell.push_back(f);
        fine_.set_fluid(x, y, z, false);
        shell_fine_index_.push_back(fine_.cell_index(x, y, z));
        shell_offset_.push_back(
            {Geometry::offset_of(x), Geometry::offset_of(y), Geometry::offset_of(z)});
      }
  shell_interface_.assign(g.shell.size(), 0);
}

// The interface cells: the coarse cells of the shell, each with its 8 sub-cells; they are the
// first slope cells, in the same order.
template <class T>
void TwoLevelLattice<T>::build_interfaces(Geometry& g) {
  for (int z = box_.lo[2] - 1; z <= box_.hi[2]; ++z)
    for (int y = box_.lo[1] - 1; y <= box_.hi[1]; ++y)
      for (int x = box_.lo[0] - 1; x <= box_.hi[0]; ++x) {
        if (refined(x, y, z) || !in_domain({x, y, z})) continue;
        Interface c{};
        c.at = {x, y, z};
        slope_cell_of(g, {x, y, z});
        for (int q = 0; q < kQ; ++q) {
          const auto& e = d3q19::kE[q];
          const std::array<int, 3> from{x - e[0], y - e[1], z - e[2]};
          const bool wall = !in_domain(from);
          c.coarse_index[q] = coarse_index(wall ? c.at : from);
          c.into[q] = static_cast<std::uint8_t>(wall ? d3q19::opposite(q) : q);
        }
        int k = 0;
        for (int dz = 0; dz < 2; ++dz)
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const std::array<int, 3> f{2 * (x - box_.lo[0] + 1) + dx,
                                         2 * (y - box_.lo[1] + 1) + dy,
                                         2 * (z - box_.lo[2] + 1) + dz};
              c.shell[k] = static_cast<std::uint32_t>(g.shell_of[g.flat(f)]);
              shell_interface_[c.shell[k++]] = static_cast<std::uint32_t>(interface_.size());
            }
        interface_.push_back(c);
      }
}

// Which shell contents are followed, per shell cell and direction: at the start of the coarse
// step (exploded), after the first fine step and after the second. After the second: all 8
// sub-cells of an interface cell along q where content of any of them came from the box, that
// is crossed a box cell one or two fine cells behind it (the rest population too, where any
// direction is followed, for the mass the shifts book there). Before that: what feeds the box,
// and what the next fine step follows further.
//
// Walls. A content that a fine step would take beyond a wall turns round in place (half-way
// bounce-back), in the shell as in the box. The coarse lattice bounces an interface cell X's
// population towards the wall back into X, and coalescence writes what X gathers from the wall
// into that population's slot (Interface::into), so mass is kept as long as X's sub-cells gather
// what X's own population sent to the wall. Bounced back beside the wall, though, a fine content
// also moves along it, by a fine cell forward or back, and so may end in the coarse cell beside
// X, whose own population the coarse lattice bounces back in it; in the edge where two walls
// meet it may turn twice and end in X along the direction it started with, where the coarse
// lattice turns it once. Such a content would count twice, and the one it stands in for not at
// all. So a content that ends in X along q but started where the coarse lattice does not take
// it to X along q (and did not come from the box) is X's own content against q, where it is,
// bounced back in place over the coarse step ("in place"), which the coarse lattice does take
// there. It differs from the content it replaces by the change over a fine cell, and the
// exchange between the two coarse populations (in both directions: the step is its own
// reverse) is made none; an error only along the lines where the box's faces meet a wall,
// measured in docs/VERIFICATION.md ("The box at a wall").
template <class T>
struct TwoLevelLattice<T>::Followed {
  std::array<std::vector<std::array<bool, kQ>>, 3> at;  // by stage, shell cell and direction
  std::vector<std::array<bool, kQ>> in_place;           // after the second step
};

template <class T>
typename TwoLevelLattice<T>::Followed TwoLevelLattice<T>::followed(const Geometry& g) const {
  using State = typename Geometry::State;
  const std::size_t shells = g.shell.size();
  Followed f;
  for (auto& v : f.at) v.assign(shells, {});
  f.in_place.assign(shells, {});
  for (const Interface& c : interface_) {
    std::array<bool, kQ> need{};
    for (int q = 1; q < kQ; ++q)
      for (const std::uint32_t s : c.shell) {
        State st{g.shell[s], q};
        for (int k = 0; k < 2 && !need[q]; ++k) {
          st = g.back(st);
          need[q] = g.in_box(st.at);
        }
      }
    for (int q = 1; q < kQ; ++q) need[0] = need[0] || need[q];
    for (const std::uint32_t s : c.shell) f.at[2][s] = need;
    if (!near_wall_) continue;
    const auto own = g.coarse_cell(g.shell[c.shell[0]]);
    for (int q = 1; q < kQ; ++q) {
      if (!need[q]) continue;
      for (const std::uint32_t s : c.shell) {
        const State s1 = g.back({g.shell[s], q});
        if (g.in_box(s1.at)) continue;
        const State s0 = g.back(s1);
        if (g.in_box(s0.at)) continue;
        // Where the coarse lattice takes the population the content started in: along its
        // direction to the next cell, or turned back in its cell at a wall.
        const auto from = g.coarse_cell(s0.at);
        auto to = from;
        for (int a = 0; a < 3; ++a) to[a] += d3q19::kE[s0.q][a];
        const bool turns = !in_domain(to);
        const int dir = turns ? d3q19::opposite(s0.q) : s0.q;
        f.in_place[s][q] = (turns ? from : to) != own || dir != q;
      }
    }
  }
  for (int k = 1; k >= 0; --k)
    for (std::size_t s = 0; s < shells; ++s)
      for (int q = 0; q < kQ; ++q) {
        if (q == 0) {
          f.at[k][s][0] = f.at[2][s][0];
          continue;
        }
        const State to = g.forward({g.shell[s], q});
        bool next = g.in_box(to.at);
        if (!next && g.in_shell(to.at)) {
          const auto t = static_cast<std::size_t>(g.shell_of[g.flat(to.at)]);
          next = f.at[k + 1][t][to.q] && !(k == 1 && f.in_place[t][to.q]);
        }
        f.at[k][s][q] = next;
      }
  return f;
}

// The stencil of the change along e_q at a box cell p that content leaves: per axis where e_q
// moves, the difference from its neighbour against e_q, or to the one along it where that one
// is outside the box.
template <class T>
typename TwoLevelLattice<T>::Stencil TwoLevelLattice<T>::stencil_at(const Geometry& g,
                                                                    const std::array<int, 3>& p,
                                                                    int q) const {
  const auto& e = d3q19::kE[q];
  Stencil st{};
  for (int a = 0; a < 3; ++a) {
    if (e[a] == 0) continue;
    std::array<int, 3> back = p, fwd = p;
    back[a] -= e[a];
    fwd[a] += e[a];
    const bool use_back = g.in_box(back);
    const auto& hi = use_back ? p : fwd;
    const auto& lo = use_back ? back : p;
    if (!use_back && !g.in_box(fwd)) continue;
    st.plus[a] = fine_.cell_index(hi[0], hi[1], hi[2]);
    st.minus[a] = fine_.cell_index(lo[0], lo[1], lo[2]);
  }
  return st;
}

// The box's cells beside a wall pull from the cells beyond it: their own populations turned.
template <class T>
void TwoLevelLattice<T>::build_wall_links(const Geometry& g) {
  if (!near_wall_) return;
  for (int z = 2; z < g.n[2] - 2; ++z)
    for (int y = 2; y < g.n[1] - 2; ++y)
      for (int x = 2; x < g.n[0] - 2; ++x)
        for (int q = 1; q < kQ; ++q) {
          const auto& e = d3q19::kE[q];
          const std::array<int, 3> nb{x - e[0], y - e[1], z - e[2]};
          if (g.beyond(nb))
            walls_[q].push_back(
                WallLink{fine_.cell_index(nb[0], nb[1], nb[2]), fine_.cell_index(x, y, z)});
        }
}

// Where each followed shell content comes from along each direction, which shell cells feed
// the box, and the box's links to the cells beyond a wall.
template <class T>
void TwoLevelLattice<T>::build_sources(Geometry& g) {
  using State = typename Geometry::State;
  const Followed follow = followed(g);
  const auto offsets = [](const std::array<int, 3>& f) {
    return std::array<double, 3>{Geometry::offset_of(f[0]), Geometry::offset_of(f[1]),
                                 Geometry::offset_of(f[2])};
  };
  for (std::size_t s = 0; s < g.shell.size(); ++s)
    for (int q = 0; q < kQ; ++q) {
      const auto& e = d3q19::kE[q];
      std::array<int, 3> to;
      for (int a = 0; a < 3; ++a) to[a] = g.shell[s][a] + e[a];
      const auto shell = static_cast<std::uint32_t>(s);
      if (follow.at[0][s][q]) exploded_[q].push_back(shell);
      if (q != 0 && g.in_box(to)) feeds_[q].push_back(shell);
      const State from = g.back({g.shell[s], q});
      for (int k = 0; k < 2; ++k) {
        if (!follow.at[k + 1][s][q]) continue;
        ByDirection& d = sources_[k][q];
        const auto coarse_source = [&](std::uint32_t cell, const std::array<double, 3>& offset,
                                       int dir) {
          CoarseSource cs{};
          cs.cell[k] = cell;
          cs.offset[k] = offset;
          cs.dir[k] = static_cast<std::uint8_t>(dir);
          d.coarse.push_back(FromCoarse{shell, static_cast<std::uint32_t>(coarse_sources_.size())});
          coarse_sources_.push_back(cs);
        };
        if (k == 1 && follow.in_place[s][q]) {
          // Bounced back in place over the coarse step (see followed()).
          coarse_source(shell_interface_[s], shell_offset_[s], d3q19::opposite(q));
        } else if (from.q != q) {
          d.wall.push_back(shell);
        } else if (!g.inside(from.at)) {
          // From beyond the shell: the coarse cell the content started the coarse step in.
          const State origin = k == 0 ? from : g.back(from);
          coarse_source(slope_cell_of(g, g.coarse_cell(origin.at)), offsets(origin.at), origin.q);
        } else if (g.in_box(from.at)) {
          const auto& p = from.at;
          d.fine.push_back(FromFine{shell, fine_.cell_index(p[0], p[1], p[2])});
          // Beside the first fine step's entries, in the same order.
          if (k == 0) stencils_[q].push_back(stencil_at(g, p, q));
        } else {
          d.shell.push_back(
              FromShell{shell, static_cast<std::uint32_t>(g.shell_of[g.flat(from.at)])});
        }
      }
    }
  for (std::size_t i = 0; i < interface_.size(); ++i)
    for (int q = 0; q < kQ; ++q)
      if (follow.at[2][interface_[i].shell[0]][q])
        coalesced_[q].push_back(static_cast<std::uint32_t>(i));
  // The slopes the followed contents use: those of the exploded cells' interface cells (which
  // feeding uses too) and of the cells content comes from beyond the shell (or in place), in
  // the direction it had there.
  for (int q = 0; q < kQ; ++q)
    for (const std::uint32_t s : exploded_[q]) sloped_[q].push_back(shell_interface_[s]);
  for (int k = 0; k < 2; ++k)
    for (int q = 0; q < kQ; ++q)
      for (const FromCoarse& c : sources_[k][q].coarse) {
        const CoarseSource& cs = coarse_sources_[c.source];
        sloped_[cs.dir[k]].push_back(cs.cell[k]);
      }
  for (auto& cells : sloped_) {
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  }
  slope_.assign(slope_cells_.size() * kQ * 3, 0.0);
  build_wall_links(g);
}

template <class T>
void TwoLevelLattice<T>::initialize(
    const std::function<std::array<double, 4>(double, double, double)>& init) {
  coarse_.initialize([&](int x, int y, int z) { return init(x + 0.5, y + 0.5, z + 0.5); });
  // A box across a periodic face asks for positions in the lattice: wrapped (exactly, they are
  // multiples of 1/4).
  const auto in_lattice = [&](double p, int a) {
    const double n = coarse_cells(a);
    return coarse_.periodic(a) ? p - n * std::floor(p / n) : p;
  };
  const auto& lo = box_.lo;
  fine_.initialize([&](int x, int y, int z) {
    return init(in_lattice(lo[0] - 1 + (x + 0.5) / 2, 0), in_lattice(lo[1] - 1 + (y + 0.5) / 2, 1),
                in_lattice(lo[2] - 1 + (z + 0.5) / 2, 2));
  });
}

namespace {

// This thread's share [first, second) of n items, as a static schedule would hand it out.
std::pair<std::size_t, std::size_t> my_share(std::size_t n) {
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  return {n * t / threads, n * (t + 1) / threads};
}

// The entries [begin, end) of a list sorted by key whose keys fall in a share.
template <class List, class Key>
std::pair<std::size_t, std::size_t> within(const List& list, Key key,
                                           std::pair<std::size_t, std::size_t> share) {
  const auto below = [&](const auto& entry, std::size_t v) { return key(entry) < v; };
  const auto b = std::lower_bound(list.begin(), list.end(), share.first, below);
  const auto e = std::lower_bound(b, list.end(), share.second, below);
  return {static_cast<std::size_t>(b - list.begin()), static_cast<std::size_t>(e - list.begin())};
}

std::size_t itself(std::uint32_t i) {
  return i;
}

constexpr std::size_t kPrefetchAhead = 16;  // entries of a source list read ahead

}  // namespace

// The loops below run direction by direction, each thread over its own share of the shell
// cells (or of the interface cells) with no barrier between directions: a shell cell's rest
// population gathers what the conversions move in direction order, as a loop over cells and
// then directions would, and the threads change no digit.
template <class T>
void TwoLevelLattice<T>::explode() {
#pragma omp parallel
  {
    // Slopes of the populations followed, across their slope cells: central where both
    // neighbours are coarse fluid, one-sided beside the box; none for the plain coupling.
    const auto cells = my_share(slope_cells_.size());
    if (coupling_ != Coupling::plain)
      for (int q = 0; q < kQ; ++q) {
        const T* f = coarse_.slot_base(q);
        const auto [begin, end] = within(sloped_[q], itself, cells);
        for (std::size_t j = begin; j < end; ++j) {
          const std::uint32_t i = sloped_[q][j];
          const SlopeCell& c = slope_cells_[i];
          const double mid = double(f[c.own]);
          double* g = &slope_[(q * slope_cells_.size() + i) * 3];
          for (int a = 0; a < 3; ++a) {
            const bool lo = c.usable[a][0], hi = c.usable[a][1];
            const double vlo = lo ? double(f[c.neighbour[a][0]]) : mid;
            const double vhi = hi ? double(f[c.neighbour[a][1]]) : mid;
            g[a] = (lo && hi) ? (vhi - vlo) / 2 : (vhi - vlo);
          }
        }
      }
#pragma omp barrier
    const auto shells = my_share(shell_fine_index_.size());
    for (int q = 0; q < kQ; ++q) {
      const T* f = coarse_.slot_base(q);
      const auto [begin, end] = within(exploded_[q], itself, shells);
      for (std::size_t j = begin; j < end; ++j) {
        const std::uint32_t s = exploded_[q][j];
        content_[at(q, s)] = C(reconstructed(f, shell_interface_[s], q, shell_offset_[s]));
      }
    }
  }
}

template <class T>
double TwoLevelLattice<T>::reconstructed(const T* coarse_slots, std::uint32_t cell, int q,
                                         const std::array<double, 3>& offset) const {
  const double* g = slopes(cell, q);
  return double(coarse_slots[slope_cells_[cell].own]) + offset[0] * g[0] + offset[1] * g[1] +
         offset[2] * g[2];
}

// The change along e_q over one fine cell of population q, from the slopes of a slope cell.
template <class T>
double TwoLevelLattice<T>::slope_along(std::size_t i, int q) const {
  const double* g = slopes(static_cast<std::uint32_t>(i), q);
  const auto& e = d3q19::kE[q];
  return 0.5 * (e[0] * g[0] + e[1] * g[1] + e[2] * g[2]);
}

template <class T>
double TwoLevelLattice<T>::fine_equilibrium(std::size_t i, int q) const {
  const auto m = fine_.moments(i);
  const auto& e = d3q19::kE[q];
  const double eu = e[0] * m[1] + e[1] * m[2] + e[2] * m[3];
  const double uu = m[1] * m[1] + m[2] * m[2] + m[3] * m[3];
  return d3q19::weight(q) * (m[0] + 3 * eu + 4.5 * eu * eu - 1.5 * uu);
}

// Where each followed shell content comes from, read before the fine sweep overwrites the
// fine cells' populations; for this thread's share of the shell cells.
template <class T>
void TwoLevelLattice<T>::gather(int k, std::pair<std::size_t, std::size_t> shells) {
  const bool shifted = shifts(), from_equilibria = coupling_ == Coupling::shifted_eq;
  C* rest = &next_[at(0, 0)];
  for (int q = 0; q < kQ; ++q) {
    const ByDirection& d = sources_[k][q];
    const T* f = fine_.slot_base(q);
    const T* coarse = coarse_.slot_base(q);
    C* out = &next_[at(q, 0)];
    const C* in = &content_[at(q, 0)];
    C* leave = &leave_[at(q, 0)];
    // The rest population's sources come first, and set it; the other directions' conversions
    // then add to it.
    const auto [fb, fe] = within(
        d.fine, [](const FromFine& x) { return x.shell; }, shells);
    for (std::size_t i = fb; i < fe; ++i) {
      const FromFine& src = d.fine[i];
      // The sources lie on the box's faces, one population array at a time: most reads miss
      // the cache (perf: the load was half of this loop), so they are asked for ahead.
      if (i + kPrefetchAhead < fe) __builtin_prefetch(&f[d.fine[i + kPrefetchAhead].cell]);
      double v = double(f[src.cell]);
      if (shifted && q != 0) {
        // Leaving the box: half a fine cell forward. The second fine step takes back what the
        // first added, so that over a coarse step the shifts move no momentum (a correction
        // measured afresh at each fine step drains momentum through the fine field's
        // alternation between its two steps). The mass that changes stays in the sub-cell's
        // rest population.
        C& shift = leave[src.shell];
        if (k == 0) {
          const Stencil& st = stencils_[q][i];
          shift = 0;
          for (int a = 0; a < 3; ++a)
            if (st.plus[a] != 0)
              shift += 0.5 * (from_equilibria ? fine_equilibrium(st.plus[a], q) -
                                                    fine_equilibrium(st.minus[a], q)
                                              : double(f[st.plus[a]]) - double(f[st.minus[a]]));
        }
        const double dk = k == 0 ? shift : -shift;
        rest[src.shell] -= dk;
        v += dk;
      }
      out[src.shell] = v;
    }
    const auto [sb, se] = within(
        d.shell, [](const FromShell& x) { return x.shell; }, shells);
    for (std::size_t i = sb; i < se; ++i) out[d.shell[i].shell] = in[d.shell[i].from];
    const auto [cb, ce] = within(
        d.coarse, [](const FromCoarse& x) { return x.shell; }, shells);
    for (std::size_t i = cb; i < ce; ++i) {
      const CoarseSource& cs = coarse_sources_[d.coarse[i].source];
      const int dir = cs.dir[k];
      out[d.coarse[i].shell] =
          reconstructed(dir == q ? coarse : coarse_.slot_base(dir), cs.cell[k], dir, cs.offset[k]);
    }
    // Bounced back off a wall: the same shell cell's content against q as it stood.
    const C* turned = &content_[at(d3q19::opposite(q), 0)];
    const auto [wb, we] = within(d.wall, itself, shells);
    for (std::size_t i = wb; i < we; ++i) out[d.wall[i]] = turned[d.wall[i]];
  }
}

// What the shell sends into the box this fine step: its content as it stood.
template <class T>
void TwoLevelLattice<T>::feed(int k, std::pair<std::size_t, std::size_t> shells) {
  const bool shifted = shifts();
  C* rest = &next_[at(0, 0)];
  for (int q = 1; q < kQ; ++q) {
    const std::vector<std::uint32_t>& feeds = feeds_[q];
    T* f = fine_.slot_base(q);
    const C* in = &content_[at(q, 0)];
    const auto [begin, end] = within(feeds, itself, shells);
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t s = feeds[i];
      double v = in[s];
      if (shifted) {
        const double d = 0.5 * (k == 0 ? -1 : 1) * slope_along(shell_interface_[s], q);
        rest[s] -= d;
        v += d;
      }
      f[shell_fine_index_[s]] = T(v);
    }
    // The box's cells beside a wall: their own populations against q, turned.
    const T* own = fine_.slot_base(d3q19::opposite(q));
    const std::vector<WallLink>& links = walls_[q];
    const auto [lb, le] = my_share(links.size());
    for (std::size_t i = lb; i < le; ++i) f[links[i].dst] = own[links[i].src];
  }
}

template <class T>
int TwoLevelLattice<T>::fine_phase() const {
  return static_cast<int>(fine_.steps() - 2 * coarse_.steps());
}

template <class T>
void TwoLevelLattice<T>::before_fine_step() {
  const int k = fine_phase();
  if (k == 0) explode();
    // Gathering reads the box's cells and feeding writes the shell's: no thread's share
    // touches another's.
#pragma omp parallel
  {
    const auto shells = my_share(shell_fine_index_.size());
    gather(k, shells);
    feed(k, shells);
  }
}

template <class T>
void TwoLevelLattice<T>::after_fine_step() {
  content_.swap(next_);
  if (fine_phase() < 2) return;
  coalesce();
  coarse_.step();
}

template <class T>
void TwoLevelLattice<T>::coalesce() {
  // The rest population too: the conversions keep their mass in it. Directions not followed
  // keep the coarse lattice's own post-collision value in the slot (see two_level.hpp).
#pragma omp parallel
  {
    const auto cells = my_share(interface_.size());
    for (int q = 0; q < kQ; ++q) {
      T* f = coarse_.slot_base(q);
      T* towards_wall = coarse_.slot_base(d3q19::opposite(q));
      const C* in = &content_[at(q, 0)];
      const auto [begin, end] = within(coalesced_[q], itself, cells);
      for (std::size_t j = begin; j < end; ++j) {
        const Interface& c = interface_[coalesced_[q][j]];
        double sum = 0;
        for (const std::uint32_t s : c.shell) sum += in[s];
        // The slot interface cell X pulls along q from: f*_q of X - e_q, or beside a wall
        // X's own f* against q, which the wall turns into X's along q.
        (c.into[q] == q ? f : towards_wall)[c.coarse_index[q]] = T(sum / 8);
      }
    }
  }
}

template <class T>
void TwoLevelLattice<T>::step() {
  for (int k = 0; k < 2; ++k) {
    before_fine_step();
    fine_.step();
    after_fine_step();
  }
}

template <class T>
double TwoLevelLattice<T>::total_mass() const {
  return coarse_.total_mass() + fine_.total_mass() / 8;
}

template <class T>
std::array<double, 4> TwoLevelLattice<T>::fine_moments(int fx, int fy, int fz) const {
  return fine_.macroscopic_at(fx + 2, fy + 2, fz + 2);
}

template class TwoLevelLattice<float>;
template class TwoLevelLattice<double>;
template class TwoLevelLattice<lattice::Fp16s>;

}  // namespace settler::refine
