// Interpolated bounce-back, momentum exchange and refilling (see body_coupling.hpp).
#include "coupling/body_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

namespace settler::coupling {

namespace d3q19 = lattice::d3q19;

namespace {

Vec3 e_of(int q) {
  return Vec3(d3q19::kE[q][0], d3q19::kE[q][1], d3q19::kE[q][2]);
}

double feq(int q, double drho, const Vec3& u) {
  const double eu = e_of(q).dot(u);
  return d3q19::weight(q) * (drho + 3 * eu + 4.5 * eu * eu - 1.5 * u.squaredNorm());
}

}  // namespace

template <class T>
BodyCoupler<T>::BodyCoupler(lattice::FluidLattice<T>& fluid, Interpolation interpolation,
                            MomentumExchange exchange)
    : fluid_(fluid), interpolation_(interpolation), exchange_(exchange) {
  const auto& g = fluid.shape();
  const long n[3] = {g.nx, g.ny, g.nz};
  for (int a = 0; a < 3; ++a) frame_.period[a] = fluid.periodic(a) ? n[a] : 0;
}

template <class T>
Vec3 BodyCoupler<T>::momentum(std::size_t index) const {
  Vec3 j = Vec3::Zero();
  for (int q = 1; q < d3q19::kQ; ++q) j += double(fluid_.slot(q, index)) * e_of(q);
  return j;
}

template <class T>
bool BodyCoupler<T>::wrap(const std::array<long, 3>& c, std::size_t& index) const {
  const auto& s = fluid_.shape();
  const long n[3] = {s.nx, s.ny, s.nz};
  long w[3];
  for (int a = 0; a < 3; ++a) {
    w[a] = c[a] - frame_.origin[a];
    if (w[a] >= 0 && w[a] < n[a]) continue;
    const long period = frame_.period[a];
    if (period == 0) return false;
    // Cells stay within a period of the lattice, so one shift suffices most of the time; the
    // modulo is for bodies that travelled many periods.
    w[a] += w[a] < 0 ? period : -period;
    if (w[a] < 0 || w[a] >= period) w[a] = ((w[a] % period) + period) % period;
    if (w[a] >= n[a]) return false;  // a window's lattice: this cell is outside it
  }
  index = fluid_.cell_index(int(w[0]), int(w[1]), int(w[2]));
  return true;
}

// The cells whose centre lies inside the body, row by row along x, each marked `surface` unless
// all its 18 lattice neighbours are inside too (only surface cells can start a link, so the link
// rebuild visits the body's surface, not its volume). A row whose inside cells are one interval
// [x0, x1] (any convex body) tells its neighbours' test by its ends; a row with a gap counts as
// empty for its neighbours and is all surface itself, which is merely conservative.
template <class T>
std::vector<typename BodyCoupler<T>::Cell> BodyCoupler<T>::cells_inside(const body::RigidBody& b,
                                                                        const Placement& at) const {
  const Vec3 p = at.first;
  const body::Mat3 R = at.second.toRotationMatrix(), Rt = R.transpose();
  const Vec3 h = b.shape().aabb_half_extent(R);
  std::array<long, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<long>(std::floor(p[a] - h[a] - 0.5));
    hi[a] = static_cast<long>(std::ceil(p[a] + h[a] - 0.5));
  }
  struct Row {
    long x0 = 1, x1 = 0;  // inside cells span [x0, x1]; empty when x0 > x1
    bool interval = true;
    std::size_t first = 0;  // position of the row's first cell in `cells`
  };
  const long ny = hi[1] - lo[1] + 3, nz = hi[2] - lo[2] + 3;  // one empty row around
  std::vector<Row> rows(static_cast<std::size_t>(ny * nz));
  const auto row_at = [&](long y, long z) -> Row& {
    return rows[static_cast<std::size_t>((z - lo[2] + 1) * ny + (y - lo[1] + 1))];
  };
  std::vector<Cell> cells;
  for (long z = lo[2]; z <= hi[2]; ++z)
    for (long y = lo[1]; y <= hi[1]; ++y) {
      Row& row = row_at(y, z);
      row.first = cells.size();
      for (long x = lo[0]; x <= hi[0]; ++x) {
        const Vec3 centre(x + 0.5, y + 0.5, z + 0.5);
        if (!b.shape().inside(Rt * (centre - p))) continue;
        std::size_t index;
        if (!wrap({x, y, z}, index))
          throw std::invalid_argument(fmt::format(
              "body at ({:.2f}, {:.2f}, {:.2f}) reaches cell ({}, {}, {}) outside the domain "
              "through a non-periodic face",
              p.x(), p.y(), p.z(), x, y, z));
        if (row.x0 > row.x1) row.x0 = x;
        row.x1 = x;
        cells.push_back({index, centre, true});
      }
      row.interval = long(cells.size() - row.first) == row.x1 - row.x0 + 1;
    }
  for (long z = lo[2]; z <= hi[2]; ++z)
    for (long y = lo[1]; y <= hi[1]; ++y) {
      const Row& row = row_at(y, z);
      if (row.x0 > row.x1 || !row.interval) continue;
      // Deep cells: inside this row's ends, and covered by the face-neighbour rows (dy or dz of
      // one) for x-1..x+1 and by the diagonal rows (dy and dz of one) at x.
      long deep_lo = row.x0 + 1, deep_hi = row.x1 - 1;
      for (long dz = -1; dz <= 1; ++dz)
        for (long dy = -1; dy <= 1; ++dy) {
          if (dy == 0 && dz == 0) continue;
          const Row& n = row_at(y + dy, z + dz);
          const long reach = (dy == 0 || dz == 0) ? 1 : 0;
          if (n.x0 > n.x1 || !n.interval) {
            deep_lo = 1, deep_hi = 0;
            continue;
          }
          deep_lo = std::max(deep_lo, n.x0 + reach);
          deep_hi = std::min(deep_hi, n.x1 - reach);
        }
      for (long x = std::max(deep_lo, row.x0); x <= std::min(deep_hi, row.x1); ++x)
        cells[row.first + static_cast<std::size_t>(x - row.x0)].surface = false;
    }
  return cells;
}

// Equilibrium plus non-equilibrium refilling (eq 2.14): the equilibrium at the wall velocity and
// the mean density of the fluid neighbours, plus the non-equilibrium part of the neighbour that
// lies furthest along the outward normal. The paper names the direction minimising
// e_c . n / |e_c||n|; with n the outward normal that direction points into the solid, where no
// fluid neighbour exists, so we read it as the one most aligned with the outward normal.
// Directions equally aligned (within kTie) share the role: their non-equilibrium parts are
// averaged. Keeping the first of them instead let the order of q decide between mirror images
// and broke a mirror-symmetric two-disk release at 1e-6 in 50 steps, where the gap between
// touching disks leaves a cell only off-plane neighbours (issue 35).
template <class T>
void BodyCoupler<T>::refill(std::size_t index, const Vec3& centre, const body::RigidBody& b,
                            const Neighbours& neighbours) {
  constexpr double kTie = 1e-12;
  const Vec3 n = b.rotation() * b.shape().outward_normal(b.to_body(centre));
  const Vec3 uw = b.velocity_at(centre);
  const auto usable = [&](int q) { return neighbours[q] != kNone; };
  const auto neighbour = [&](int q) { return neighbours[q]; };
  std::array<double, d3q19::kQ> alignment{};
  double drho_sum = 0, best = -2;
  int count = 0;
  for (int q = 1; q < d3q19::kQ; ++q) {
    if (!usable(q)) continue;
    drho_sum += fluid_.moments(neighbour(q))[0];
    ++count;
    alignment[q] = e_of(q).normalized().dot(n);
    best = std::max(best, alignment[q]);
  }
  const double drho = count ? drho_sum / count : 0.0;
  std::array<double, d3q19::kQ> neq{};
  int tied = 0;
  for (int q = 1; q < d3q19::kQ && count && refill_ == Refill::neighbour; ++q) {
    if (!usable(q) || alignment[q] < best - kTie) continue;
    const std::size_t nb = neighbour(q);
    const auto m = fluid_.moments(nb);
    const Vec3 unb(m[1], m[2], m[3]);
    for (int k = 0; k < d3q19::kQ; ++k) neq[k] += double(fluid_.slot(k, nb)) - feq(k, m[0], unb);
    ++tied;
  }
  if (!tied && refill_ == Refill::neighbour) ++stats_.refilled_without_neighbour;
  for (int q = 0; q < d3q19::kQ; ++q)
    fluid_.slot(q, index) = T(feq(q, drho, uw) + (tied ? neq[q] / tied : 0.0));
  ++stats_.refilled_cells;
}

template <class T>
void BodyCoupler<T>::update_geometry(const std::vector<body::RigidBody>& bodies) {
  // Bodies where they were at the last update (fixed ones, or a pause): the cells and links
  // are those already built, and nothing was covered or refilled.
  bool unmoved = placed_ && placed_at_.size() == bodies.size();
  for (std::size_t b = 0; unmoved && b < bodies.size(); ++b)
    unmoved = bodies[b].pose().position == placed_at_[b].first &&
              bodies[b].pose().orientation.coeffs() == placed_at_[b].second.coeffs();
  if (unmoved) {
    impulses_.assign(bodies.size(), Wrench{});
    mass_debt_.assign(bodies.size(), 0.0);
    return;
  }
  // Cells solid now, marked in a bitmap over the padded lattice: set here, cleared at the next
  // call from the cells recorded then (before solid_ is resized: a body dropped from the list
  // must not leave its bits), so the cost follows the bodies' cells, not the domain.
  solid_mark_.resize(fluid_.layout().padded_cells() / 64 + 1, 0);
  marked_on_ = fluid_.shape();
  for (const auto& cells : solid_)
    for (const auto& c : cells) solid_mark_[c.index / 64] = 0;
  solid_.resize(bodies.size());
  links_.resize(bodies.size());
  std::vector<std::vector<Cell>> now(bodies.size());
  const auto solid_now = [&](std::size_t i) { return (solid_mark_[i / 64] >> (i % 64)) & 1u; };
  // Bodies are independent: one thread each (two disks on two cores).
  std::string error;
#pragma omp parallel for schedule(dynamic)
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    try {
      now[b] = cells_inside(bodies[b], {bodies[b].pose().position, bodies[b].pose().orientation});
    } catch (const std::exception& e) {
#pragma omp critical(settler_coupling_error)
      error = e.what();
    }
  }
  if (!error.empty()) throw std::invalid_argument(error);
  const std::size_t solid_count = mark_solid(now);
  impulses_.assign(bodies.size(), Wrench{});
  std::vector<double>& mass_debt = mass_debt_;  // covered minus refilled, per body
  mass_debt.assign(bodies.size(), 0.0);
  // Cells being covered hand their momentum to the body that covers them.
  for (std::size_t b = 0; b < bodies.size() && placed_; ++b)
    for (const auto& c : now[b]) {
      if (!fluid_.is_fluid_index(c.index)) continue;
      const double m = fluid_.moments(c.index)[0];
      mass_debt[b] += m;
      stats_.mass_covered += m;
      const Vec3 j = momentum(c.index);
      impulses_[b].force += j;
      impulses_[b].torque += (c.centre - bodies[b].pose().position).cross(j);
    }
  // Refill what the bodies left, from neighbours that were fluid and stay fluid.
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (const auto& c : solid_[b]) {
      if (solid_now(c.index) || fluid_.is_fluid_index(c.index)) continue;
      // Neighbours across a periodic face count like any other: reading them by the raw
      // offset would land in the padding, and leaving them out made a disk whose rear face
      // crossed the periodic y face refill a whole layer from its sideways neighbours only, the
      // one its tilt favours, and kicked it out of the plane (issue 35).
      Neighbours neighbours;
      neighbours.fill(kNone);
      for (int q = 1; q < d3q19::kQ; ++q) {
        std::size_t nb;
        const std::array<long, 3> cc = {long(std::floor(c.centre.x())) + d3q19::kE[q][0],
                                        long(std::floor(c.centre.y())) + d3q19::kE[q][1],
                                        long(std::floor(c.centre.z())) + d3q19::kE[q][2]};
        if (wrap(cc, nb) && fluid_.is_fluid_index(nb) && !solid_now(nb)) neighbours[q] = nb;
      }
      refill(c.index, c.centre, bodies[b], neighbours);
      const double m = fluid_.moments(c.index)[0];
      mass_debt[b] -= m;
      stats_.mass_refilled += m;
      const Vec3 j = momentum(c.index);  // created in the fluid, taken from the body
      impulses_[b].force -= j;
      impulses_[b].torque -= (c.centre - bodies[b].pose().position).cross(j);
    }
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (const auto& c : solid_[b])
      if (!solid_now(c.index)) fluid_.set_fluid_index(c.index, true);
  for (const auto& cells : now)
    for (const auto& c : cells) fluid_.set_fluid_index(c.index, false);
  stats_.solid_cells = solid_count;

  solid_ = std::move(now);
  placed_ = true;
  placed_at_.clear();  // only once the update went through (cells_inside may throw)
  for (const auto& b : bodies) placed_at_.emplace_back(b.pose().position, b.pose().orientation);
  build_links(bodies);
}

// A cell inside two bodies (overlap during a contact) belongs to the first one only, so that no
// slot is written twice and no momentum is counted twice. Marks the cells in solid_mark_ and
// returns their number.
template <class T>
std::size_t BodyCoupler<T>::mark_solid(std::vector<std::vector<Cell>>& now) {
  std::size_t count = 0;
  for (auto& cells : now)
    std::erase_if(cells, [&](const Cell& c) {
      if ((solid_mark_[c.index / 64] >> (c.index % 64)) & 1u) return true;
      solid_mark_[c.index / 64] |= std::uint64_t{1} << (c.index % 64);
      ++count;
      return false;
    });
  return count;
}

// Boundary links around each body where it was placed (solid_, placed_at_), one thread per
// body; and the distinct fluid cells they start from.
template <class T>
void BodyCoupler<T>::build_links(const std::vector<body::RigidBody>& bodies) {
  links_.resize(bodies.size());
  const auto& now = solid_;
  stats_.links_by_order = {};
  std::vector<std::array<std::size_t, 3>> by_order(bodies.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& body = bodies[b];
    const Vec3 p = placed_at_[b].first;
    const body::Mat3 Rt = placed_at_[b].second.toRotationMatrix().transpose();
    auto& links = links_[b];
    links.clear();
    const long extent[3] = {fluid_.shape().nx, fluid_.shape().ny, fluid_.shape().nz};
    by_order[b] = {};
    for (const auto& c : now[b]) {
      if (!c.surface) continue;
      const std::array<long, 3> cb = {long(std::floor(c.centre.x())),
                                      long(std::floor(c.centre.y())),
                                      long(std::floor(c.centre.z()))};
      // Three cells from every face, the cells along a link are plain offsets (no wrapping).
      bool inner = true;
      for (int a = 0; a < 3; ++a) {
        const long local = cb[a] - frame_.origin[a];
        inner = inner && local >= 3 && local < extent[a] - 3;
      }
      const auto along = [&](int q, long k, std::size_t& index) {
        if (inner) {
          index = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c.index) +
                                           k * fluid_.layout().offset(q));
          return true;
        }
        const auto& e = d3q19::kE[q];
        return wrap({cb[0] + k * e[0], cb[1] + k * e[1], cb[2] + k * e[2]}, index);
      };
      for (int q = 1; q < d3q19::kQ; ++q) {
        std::size_t xf, ff, fff;
        if (!along(q, 1, xf) || !fluid_.is_fluid_index(xf)) continue;
        const Vec3 pf = c.centre + e_of(q);
        const double qw = body.shape().entry_fraction(Rt * (pf - p), Rt * (c.centre - p));
        const bool has_ff = along(q, 2, ff) && fluid_.is_fluid_index(ff);
        const bool has_fff = has_ff && along(q, 3, fff) && fluid_.is_fluid_index(fff);
        std::uint8_t order = 0;
        if (interpolation_ == Interpolation::quadratic && has_ff && has_fff)
          order = 2;
        else if (interpolation_ != Interpolation::simple && (has_ff || qw > 0.5))
          order = 1;
        Link l;
        l.cell = xf;
        l.solid = c.index;
        l.ff = has_ff ? ff : xf;
        l.fff = has_fff ? fff : xf;
        l.q = static_cast<std::uint8_t>(q);
        l.order = order;
        l.qw = order == 0 ? 0.5f : float(qw);
        l.wall = pf - double(l.qw) * e_of(q);
        links.push_back(l);
        by_order[b][order]++;
      }
    }
  }
  for (const auto& c : by_order)
    for (int k = 0; k < 3; ++k) stats_.links_by_order[k] += c[k];
  // The fluid cells the links start from, once per rebuild (return_mass uses them every step).
  // Distinct cells by a bitmap (set, then cleared from the list), in the links' order.
  link_cells_.resize(bodies.size());
  link_mark_.resize(fluid_.layout().padded_cells() / 64 + 1, 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    auto& cells = link_cells_[b];
    cells.clear();
    for (const auto& l : links_[b]) {
      std::uint64_t& word = link_mark_[l.cell / 64];
      const std::uint64_t bit = std::uint64_t{1} << (l.cell % 64);
      if (word & bit) continue;
      word |= bit;
      cells.push_back(l.cell);
    }
    for (const std::size_t i : cells) link_mark_[i / 64] = 0;
  }
}

template <class T>
void BodyCoupler<T>::reframe(const LatticeFrame& frame,
                             const std::vector<body::RigidBody>& bodies) {
  if (!placed_ || placed_at_.size() != bodies.size()) {
    frame_ = frame;  // nothing placed yet: the next update_geometry() places the bodies
    const auto& n = fluid_.shape();
    if (n.nx != marked_on_.nx || n.ny != marked_on_.ny || n.nz != marked_on_.nz) {
      // Cells recorded on a lattice of another shape name nothing in this one.
      solid_.clear();
      link_cells_.clear();
      links_.clear();
      solid_mark_.clear();
      link_mark_.clear();
      placed_ = false;
    }
    return;
  }
  const auto& n = fluid_.shape();
  if (n.nx == marked_on_.nx && n.ny == marked_on_.ny && n.nz == marked_on_.nz) {
    // The old marks are on cells that now hold the fluid moved in from further along.
    for (const auto& cells : solid_)
      for (const auto& c : cells) {
        solid_mark_[c.index / 64] = 0;
        fluid_.set_fluid_index(c.index, true);
      }
  } else {
    // A lattice built anew at another size (a refined box resized): its cells are all fluid
    // but for its shell, and the old marks name cells of the old one.
    solid_mark_.assign(fluid_.layout().padded_cells() / 64 + 1, 0);
    link_mark_.assign(solid_mark_.size(), 0);
    marked_on_ = n;
  }
  frame_ = frame;
  std::vector<std::vector<Cell>> now(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) now[b] = cells_inside(bodies[b], placed_at_[b]);
  stats_.solid_cells = mark_solid(now);
  for (const auto& cells : now)
    for (const auto& c : cells) fluid_.set_fluid_index(c.index, false);
  solid_ = std::move(now);
  build_links(bodies);
}

// What a body's covering, refilling and links took from the fluid this step, back into the
// fluid cells next to it (those its links start from), with no momentum. rest: as rest
// population, which stays in the cell through streaming. equilibrium: spread as the
// equilibrium spreads a density, w_q in direction q, but only along the pairs of directions
// that stay in the fluid: a population heading into a body has been read by its link already
// (apply), so mass put there would be lost, and leaving out whole pairs keeps the momentum zero.
template <class T>
void BodyCoupler<T>::return_mass(const std::vector<double>& debt) {
  std::unordered_map<std::size_t, std::uint32_t> into_bodies;  // per link cell, lost directions
  if (mass_return_ == MassReturn::equilibrium)
    for (const auto& links : links_)
      for (const Link& l : links)
        into_bodies[l.cell] |= (1u << l.q) | (1u << lattice::d3q19::opposite(l.q));
  for (std::size_t b = 0; b < debt.size() && b < link_cells_.size(); ++b) {
    const auto& cells = link_cells_[b];
    if (debt[b] == 0 || cells.empty()) continue;
    const double dm = debt[b] / double(cells.size());
    if (mass_return_ == MassReturn::rest) {
      for (const std::size_t i : cells) fluid_.slot(0, i) = T(double(fluid_.slot(0, i)) + dm);
    } else {
      for (const std::size_t i : cells) {
        const std::uint32_t lost = into_bodies[i];
        double kept = 0;  // the weights of the directions that stay in the fluid
        for (int q = 0; q < lattice::d3q19::kQ; ++q)
          if (!(lost >> q & 1u)) kept += lattice::d3q19::weight(q);
        for (int q = 0; q < lattice::d3q19::kQ; ++q) {
          if (lost >> q & 1u) continue;
          T& f = fluid_.slot(q, i);
          f = T(double(f) + lattice::d3q19::weight(q) / kept * dm);
        }
      }
    }
    stats_.mass_returned += debt[b];
  }
}

template <class T>
void BodyCoupler<T>::apply(const std::vector<body::RigidBody>& bodies,
                           std::vector<Wrench>& wrenches) {
  wrenches.assign(bodies.size(), Wrench{});
  std::vector<double> injected(bodies.size(), 0.0);  // mass the links add to the fluid
#pragma omp parallel for schedule(dynamic)
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& body = bodies[b];
    const Vec3 centre = body.pose().position;
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    double mass = 0;
    for (const Link& l : links_[b]) {
      const int q = l.q, qb = d3q19::opposite(q);
      const double qw = l.qw;
      const Vec3 uw = body.velocity_at(l.wall);
      const Vec3 e = e_of(q);
      const double wall = 6.0 * d3q19::weight(q) * e.dot(uw);
      const double fb = fluid_.slot(qb, l.cell);  // f*_qbar(x_f): heading for the wall
      double f;
      if (l.order == 0) {
        f = fb + wall;
      } else if (qw <= 0.5) {
        const double f2 = fluid_.slot(qb, l.ff);
        if (l.order == 1)
          f = 2 * qw * fb + (1 - 2 * qw) * f2 + wall;
        else
          f = qw * (2 * qw + 1) * fb + (1 + 2 * qw) * (1 - 2 * qw) * f2 -
              qw * (1 - 2 * qw) * double(fluid_.slot(qb, l.fff)) + wall;
      } else {
        // f_q(x_ff, t+1) = f*_q(x_f, t) and f_q(x_fff, t+1) = f*_q(x_ff, t): streamed values.
        const double s1 = fluid_.slot(q, l.cell);
        if (l.order == 1)
          f = (fb + wall) / (2 * qw) + (2 * qw - 1) / (2 * qw) * s1;
        else
          f = (fb + wall) / (qw * (2 * qw + 1)) + (2 * qw - 1) / qw * s1 -
              (2 * qw - 1) / (2 * qw + 1) * double(fluid_.slot(q, l.ff));
      }
      fluid_.slot(q, l.solid) = T(f);
      mass += double(T(f)) - fb;  // x_f receives f instead of keeping fb
      // Momentum given to the body: f*_qbar (e_qbar - u_w) - f_q (e_q - u_w), eq 2.12.
      Vec3 df = -(fb + f) * e;
      if (exchange_ == MomentumExchange::galilean) df += (f - fb) * uw;
      force += df;
      torque += (l.wall - centre).cross(df);
    }
    wrenches[b] = {force, torque};
    injected[b] = mass;
  }
  // The step's balance per body: covered minus refilled (update_geometry) minus what the links
  // add. Interpolated bounce-back does not conserve mass at a link, and a moving body covers
  // compressed fluid ahead and refills behind at a lower density; the two nearly cancel but not
  // quite, and the rest drifted (-5.5e-5 per cell over 2 500 steps of a sphere settling in a
  // closed box).
  mass_debt_.resize(bodies.size(), 0.0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    stats_.mass_links += injected[b];
    mass_debt_[b] -= injected[b];
  }
  if (conserve_mass_) return_mass(mass_debt_);
  mass_debt_.assign(bodies.size(), 0.0);
}

template class BodyCoupler<float>;
template class BodyCoupler<double>;
template class BodyCoupler<lattice::Fp16s>;

}  // namespace settler::coupling
