// Moving solid bodies in the lattice: interpolated bounce-back, momentum exchange, refilling.
//
// Paper section 2.1.1-2.1.2. Each step, in each body's neighbourhood only:
//   update_geometry()  cells whose centre lies inside a body become solid; cells a body has
//                      left are refilled (eq 2.14); boundary links are rebuilt: a link is a
//                      fluid cell x_f whose incoming population q would come from a solid cell
//                      x_b = x_f - e_q, with q_w = |x_f - x_w| / |x_f - x_b| from the exact
//                      intersection of the link with the surface.
//   apply()            writes, for every link, the Bouzidi value of f_q(x_f, t+1) into the
//                      solid source slot (eqs 2.8-2.11: quadratic when x_ff and x_fff are fluid,
//                      linear otherwise, plain half-way bounce-back when only x_f is fluid and
//                      q_w <= 1/2), and returns force and torque on each body by the Galilean-
//                      invariant momentum exchange (eqs 2.12-2.13), or the conventional one.
// Populations are read and written through FluidLattice::slot(), so none of this depends on
// the in-place storage scheme. Periodic axes are handled by wrapping cell indices.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "body/rigid_body.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::coupling {

using body::Vec3;

enum class Interpolation { simple, linear, quadratic };
inline const EnumNames<Interpolation>& enum_names(Interpolation) {
  static const EnumNames<Interpolation> t{{Interpolation::simple, "simple"},
                                          {Interpolation::linear, "linear"},
                                          {Interpolation::quadratic, "quadratic"}};
  return t;
}

// galilean: the paper's eq 2.12 (Wen et al. 2014), the force does not depend on the frame.
// conventional: Ladd's f*_qbar e_qbar - f_q e_q, exactly the momentum the fluid loses, so that
// fluid + bodies conserve momentum to round-off (the Galilean term (f_q - f*_qbar) u_w has no
// counterpart in the fluid, because interpolated bounce-back does not conserve mass at a link).
enum class MomentumExchange { galilean, conventional };
inline const EnumNames<MomentumExchange>& enum_names(MomentumExchange) {
  static const EnumNames<MomentumExchange> t{{MomentumExchange::galilean, "galilean"},
                                             {MomentumExchange::conventional, "conventional"}};
  return t;
}

// Whether bounce-back hands the momentum of covered and uncovered cells to the body
// (scene::make_bounce_back); automatic: on for the conventional exchange only.
enum class CoverImpulses { automatic, on, off };
inline const EnumNames<CoverImpulses>& enum_names(CoverImpulses) {
  static const EnumNames<CoverImpulses> t{
      {CoverImpulses::automatic, "auto"}, {CoverImpulses::on, "on"}, {CoverImpulses::off, "off"}};
  return t;
}

// How the step's mass balance at a body goes back into the fluid (conserve_mass). The lattice is
// in incompressible form (u = j, rho0 = 1), so mass added without momentum leaves the cells'
// velocity as it was in any frame either way. rest: all of it in the rest population, which
// leaves the cell off equilibrium in its pressure (a trace of the stress that the bulk rate
// relaxes). equilibrium: w_q of it in direction q, the equilibrium's own share of a density, over
// the pairs of directions that stay in the fluid (the rest, at a cell next to a body).
enum class MassReturn { rest, equilibrium };
inline const EnumNames<MassReturn>& enum_names(MassReturn) {
  static const EnumNames<MassReturn> t{{MassReturn::rest, "rest"},
                                       {MassReturn::equilibrium, "equilibrium"}};
  return t;
}

// How a cell that a moving body uncovers is filled. neighbour: eq 2.14, the equilibrium at the
// wall velocity plus the non-equilibrium of the neighbour along the outward normal (the paper);
// equilibrium: that equilibrium alone. Near tau 1/2 the copied non-equilibrium is what blows up
// at a falling pair's rear surface (docs/ACCURACY.md "Stability map", issue 37).
enum class Refill { neighbour, equilibrium };
inline const EnumNames<Refill>& enum_names(Refill) {
  static const EnumNames<Refill> t{{Refill::neighbour, "neighbour"},
                                   {Refill::equilibrium, "equilibrium"}};
  return t;
}

using body::Wrench;

struct Link {
  std::size_t cell;    // padded index of x_f
  std::size_t solid;   // padded index of x_b = x_f - e_q
  std::size_t ff;      // x_f + e_q  (valid when order >= 2, or order 1 with q_w <= 1/2)
  std::size_t fff;     // x_f + 2 e_q (valid when order 2)
  Vec3 wall;           // x_w, unwrapped lattice coordinates consistent with the body's position
  float qw;            // in (0, 1]
  std::uint8_t q;      // the incoming direction at x_f
  std::uint8_t order;  // 0 half-way bounce-back, 1 linear, 2 quadratic
};

struct CouplingStats {
  std::array<std::size_t, 3> links_by_order{};  // 0, 1, 2
  std::size_t solid_cells = 0, refilled_cells = 0, refilled_without_neighbour = 0;
  // Since construction: the fluid's (excess) mass in the cells bodies covered, in the cells
  // refilled behind them, the mass the links added (f written minus f heading for the wall),
  // and what was put back around the bodies to balance them.
  double mass_covered = 0, mass_refilled = 0, mass_links = 0, mass_returned = 0;
};

// Where the lattice lies in the bodies' coordinates: the lattice's cell (x, y, z) is the
// bodies' cell origin + (x, y, z), modulo period along an axis that has one. A uniform run's
// lattice is the whole domain (origin 0, its periodic extents as periods: the default); a
// refined run's finest level is a window of the domain that moves with the bodies.
struct LatticeFrame {
  std::array<long, 3> origin{};
  std::array<long, 3> period{};  // cells; 0: not periodic
};

template <class T>
class BodyCoupler {
 public:
  BodyCoupler(lattice::FluidLattice<T>& fluid, Interpolation interpolation,
              MomentumExchange exchange = MomentumExchange::galilean);

  // Throws std::invalid_argument if a body leaves the domain through a non-periodic face.
  void update_geometry(const std::vector<body::RigidBody>& bodies);
  void apply(const std::vector<body::RigidBody>& bodies, std::vector<Wrench>& wrenches);

  const std::vector<Link>& links(std::size_t body) const { return links_[body]; }
  // Momentum the fluid handed to each body in the last update_geometry(): that of the cells the
  // body covered, minus that of the cells refilled behind it. Apply it with the force. The first
  // call places the bodies: the fluid found inside them is discarded, not handed over.
  const std::vector<Wrench>& impulses() const { return impulses_; }
  const CouplingStats& stats() const { return stats_; }
  // The fluid's mass changes at a body: interpolated bounce-back does not conserve it at a
  // link, and a moving body covers and refills cells of different densities (the net drifted
  // by -5.5e-5 per cell over 2 500 steps of a sphere settling in a closed box). On (the
  // default), each apply() puts the step's balance back into the fluid cells next to the body
  // without momentum (MassReturn says how), and the fluid's mass is kept to round-off.
  void set_conserve_mass(bool on) { conserve_mass_ = on; }
  void set_mass_return(MassReturn m) { mass_return_ = m; }
  // The lattice moved under the bodies by whole cells, its populations with it (a refined
  // level's window following them): the cells the bodies were placed on are marked solid where
  // they now lie and the links rebuilt. Nothing is covered or refilled, since no body moved;
  // the next update_geometry() goes on from that placement. A lattice of another shape is one
  // built anew (a refined box resized), which holds no solid cell yet: its cells are marked
  // afresh.
  void reframe(const LatticeFrame& frame, const std::vector<body::RigidBody>& bodies);
  const LatticeFrame& frame() const { return frame_; }
  void set_refill(Refill r) { refill_ = r; }

 private:
  struct Cell {
    std::size_t index;  // padded index of the wrapped cell
    Vec3 centre;        // unwrapped centre
    bool surface;       // some lattice neighbour lies outside the body (cells_inside)
  };
  bool wrap(const std::array<long, 3>& c, std::size_t& index) const;
  using Placement = std::pair<Vec3, body::Quat>;  // a body's position and orientation
  std::vector<Cell> cells_inside(const body::RigidBody& b, const Placement& at) const;
  std::size_t mark_solid(std::vector<std::vector<Cell>>& now);
  void build_links(const std::vector<body::RigidBody>& bodies);
  // A cell's usable neighbour along each direction (wrapped across periodic faces), or kNone.
  static constexpr std::size_t kNone = ~std::size_t{0};
  using Neighbours = std::array<std::size_t, lattice::d3q19::kQ>;
  void refill(std::size_t index, const Vec3& centre, const body::RigidBody& b,
              const Neighbours& neighbours);
  Vec3 momentum(std::size_t index) const;  // sum f*_q e_q of a cell
  void return_mass(const std::vector<double>& debt);

  lattice::FluidLattice<T>& fluid_;
  Interpolation interpolation_;
  MomentumExchange exchange_;
  std::vector<Wrench> impulses_;
  bool placed_ = false;               // update_geometry() has run once
  std::vector<Placement> placed_at_;  // the poses it ran with last
  LatticeFrame frame_;
  bool conserve_mass_ = true;
  MassReturn mass_return_ = MassReturn::rest;
  Refill refill_ = Refill::neighbour;
  std::vector<double> mass_debt_;         // per body: covered minus refilled since the last apply()
  std::vector<std::vector<Cell>> solid_;  // per body, cells covered now
  std::vector<std::uint64_t> solid_mark_;  // bit per padded cell: solid at the last update
  lattice::GridShape marked_on_;           // the lattice's shape solid_mark_ was made for
  std::vector<std::uint64_t> link_mark_;   // bit per padded cell: scratch, all clear between uses
  std::vector<std::vector<Link>> links_;   // per body
  std::vector<std::vector<std::size_t>> link_cells_;  // per body: distinct cells of its links
  CouplingStats stats_;
};

}  // namespace settler::coupling
