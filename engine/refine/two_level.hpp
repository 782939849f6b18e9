// Two lattice levels, refinement ratio 2 in a fixed box (issue 36, stage a): a fine lattice
// inside a box of whole coarse cells, the coarse lattice everywhere else.
//
// Acoustic scaling: dx and dt halve on the fine level, velocities in lattice units are the
// same, tau_f - 1/2 = 2 (tau_c - 1/2), and a force density halves. One coarse step is two fine
// steps.
//
// The coupling is volumetric and exactly conservative (after Rohde et al. 2006 and Chen et al.
// 2006): a coarse population is the content of a coarse cell, that is of its 8 fine sub-cells.
// Around the box lies a shell one coarse cell thick (the interface cells, coarse fluid cells).
// At the start of a coarse step each interface cell's post-collision populations are copied to
// its 8 sub-cells ("explosion"); through the two fine steps those sub-cells' contents stream
// (without colliding) exactly as fine populations would, feeding the box's fine cells and taking
// up what they send out; content from beyond the shell enters as the coarse population of the
// coarse cell it started the step in. After the two fine steps each interface cell's incoming
// populations are the means over its 8 sub-cells ("coalescence"), and the coarse sweep collides
// them with everything else. Every unit of content that reaches the box or comes from it is
// followed exactly once, and the rest stays with the coarse lattice's own streaming (only
// what is followed is computed: two_level.cpp), so mass is conserved to round-off. Copied as they
// are, though, the contents do not match what the other level expects (Coupling below); the
// corrections that make the coupling second order change single populations, and keep the mass by
// putting what they change into the rest population (docs/VERIFICATION.md, "Refinement").
//
// The box keeps 2 coarse cells from every face of the coarse box but a resting wall, which it may
// reach (least_gap()). There the fine level holds the wall: its cells beyond the wall (the
// shell's place on that side) are solid, the box's fine cells bounce back off it, the shell's
// contents do too, and an interface cell beside the wall coalesces its populations from the
// wall into the slot the coarse wall bounces back (see two_level.cpp, "walls"). Populations are
// reached only through FluidLattice::slot(), so the in-place (AA) storage's two parities are
// handled by the lattice, not here.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "lattice/fluid_lattice.hpp"

namespace settler::refine {

// The smallest coarse tau TRT is allowed across an interface (measured, two_level.cpp).
inline constexpr double kTrtTauMin = 0.55;

// A box of whole coarse cells, 0-based, half-open: [lo, hi) on each axis. Along a periodic
// axis it may cross the face: hi then passes the lattice's end and the cells wrap (a box held
// by a TwoLevelLattice has lo within the lattice).
struct RefinedBox {
  std::array<int, 3> lo{}, hi{};
};

// How populations cross the interface. All are exactly mass-conserving.
//   plain    an interface cell's populations copied alike to its 8 sub-cells, and the means
//            taken back: content is placed at the coarse cell's centre.
//   linear   the sub-cells' contents reconstructed linearly from the coarse neighbours (slopes
//            whose offsets sum to zero over the 8 sub-cells, so each coarse cell's content is
//            kept exactly).
//   shifted  linear, and where content crosses the box's faces it is shifted by half a fine
//            cell along its direction. A fine cell expects a population that collided at every
//            fine step, and the shell holds one that collided once per coarse step: for a
//            relaxation time tau the post-collision non-equilibrium is -(tau - 1) times the
//            change over a cell, and with tau_f = 2 tau_c - 1/2 the two levels differ by half
//            the change over a fine cell, whatever tau (back at the first fine step, forward
//            at the second, where the content has moved one fine cell already; the other way
//            round where content leaves the box). The leaving shift of the second fine step is
//            the first one's taken back, so that over a coarse step the shifts move no
//            momentum. The mass a shift changes stays in the sub-cell's rest population, which
//            remains in the shell and returns to its coarse cell. Second order (measured).
//   shifted_eq  shifted, with the leaving shift (and the shift of the layer a moving box
//            leaves) taken from the change of the fine cells' equilibria instead of their
//            populations. The two differ by the change of the
//            non-equilibrium, a higher order for a smooth flow; but near tau 1/2 the
//            populations' own difference fed what the fine level no longer damps, and the
//            shifted coupling diverged within 2 000 fine steps (coarse tau 0.5012) where
//            leaving this one shift out ran (docs/VERIFICATION.md, "Refinement").
enum class Coupling { plain, linear, shifted, shifted_eq };
inline const EnumNames<Coupling>& enum_names(Coupling) {
  static const EnumNames<Coupling> t{{Coupling::plain, "plain"},
                                     {Coupling::linear, "linear"},
                                     {Coupling::shifted, "shifted"},
                                     {Coupling::shifted_eq, "shifted_eq"}};
  return t;
}

// How near the box may come to a face of the coarse lattice, in coarse cells: 0 at a resting
// wall (the fine level then holds the wall), 2 at any other face that is not periodic (the
// shell and the cells it draws from must be interior coarse cells).
int least_gap(const lattice::FluidConfig& coarse, int face);

// The box of `size` coarse cells per axis whose centre is nearest `centre` (coarse units), held
// where validate() allows it (least_gap() from a face that is not periodic; wrapped across one
// that is): where a refined region following bodies should be. Throws std::invalid_argument
// if no box of that size fits.
RefinedBox box_around(const std::array<double, 3>& centre, const std::array<int, 3>& size,
                      const lattice::FluidConfig& coarse);

// Throws std::invalid_argument saying why the box cannot be refined in this coarse lattice.
void validate(const RefinedBox& box, const lattice::FluidConfig& coarse);
// The same box with lo within the lattice along every periodic axis.
RefinedBox wrapped(RefinedBox box, const lattice::FluidConfig& coarse);

// The fine level's configuration: twice the cells of the box plus the shell, tau and the
// force scaled acoustically.
lattice::FluidConfig fine_config(const lattice::FluidConfig& coarse, const RefinedBox& box);

template <class T>
class TwoLevelLattice {
 public:
  TwoLevelLattice(const lattice::FluidConfig& coarse, const RefinedBox& box,
                  Coupling coupling = Coupling::shifted);

  lattice::FluidLattice<T>& coarse() { return coarse_; }
  lattice::FluidLattice<T>& fine() { return fine_; }
  const lattice::FluidLattice<T>& coarse() const { return coarse_; }
  const lattice::FluidLattice<T>& fine() const { return fine_; }
  const RefinedBox& box() const { return box_; }
  Coupling coupling() const { return coupling_; }
  std::uint64_t steps() const { return coarse_.steps(); }

  // Both levels at the equilibrium of init(x, y, z) -> {drho, ux, uy, uz}, with (x, y, z) a
  // cell centre in coarse cell units (coarse cell i spans [i, i + 1)).
  void initialize(const std::function<std::array<double, 4>(double, double, double)>& init);
  // One coarse step: two fine steps, then the coarse one.
  void step();
  // The same for a caller that steps the fine level itself (bodies on it): before_fine_step()
  // ahead of each fine().step(), after_fine_step() after it; every second one ends a coarse
  // step with the coalescence and the coarse sweep.
  void before_fine_step();
  void after_fine_step();
  // The fine steps done within the coarse step: 0 or 1 between fine steps (the one that comes
  // next), and 2 after the second fine sweep until after_fine_step() ends the coarse step.
  int fine_phase() const;
  // Moves the box by one coarse cell along axis (0-2), towards +axis for dir 1 and -axis for -1,
  // between coarse steps (regrid.cpp); by two where one would leave it one cell from a wall,
  // which validate() refuses. Throws std::invalid_argument where the moved box would not be
  // valid.
  void move_box(int axis, int dir);
  // Moves the box one coarse cell along each axis on which it differs from `target` (of the same
  // size), towards it; returns the number of moves made (0 once there).
  int follow(const RefinedBox& target);
  // Gives the box another size, and a place that may differ too, between coarse steps
  // (regrid.cpp): the fine lattice is built anew at the new size, the cells both boxes hold keep
  // their fine field, the cells left are restricted to the coarse level and those entered
  // filled from it as move_box() does, each coarse cell's mass kept. Throws
  // std::invalid_argument where the new box would not be valid (validate()).
  void resize_box(const RefinedBox& next);

  // Checkpoints: the box placed where a checkpoint had it (the levels' populations and fluid
  // flags are the checkpoint's: only the coupling's tables follow), and, between the two fine
  // steps of a coarse step, the coupling's contents in flight (empty at phase 0).
  void place_box(const RefinedBox& box);
  std::vector<double> in_flight() const;
  void restore_in_flight(const std::vector<double>& v);  // throws std::runtime_error on a size

  // Sum of delta-rho in coarse cell volumes: the coarse fluid cells plus the fine cells / 8.
  double total_mass() const;
  // The fine cell containing fine coordinate (fx, fy, fz) of the box, 0-based from the box's
  // lower corner (0 .. 2 (hi - lo) - 1): {drho, ux, uy, uz}.
  std::array<double, 4> fine_moments(int fx, int fy, int fz) const;
  // Whether coarse cell (x, y, z) lies in the box (its fluid is then on the fine level).
  bool refined(int x, int y, int z) const;

 private:
  struct Interface {
    std::array<int, 3> at;                         // the coarse cell X (unwrapped)
    std::size_t coarse_index[lattice::d3q19::kQ];  // slot cell X - e_q of its incoming along q
    // The population array of that slot: q, or the opposite of q where X - e_q lies beyond a
    // wall: X's own post-collision population towards the wall, which only the wall's
    // bounce-back reads.
    std::array<std::uint8_t, lattice::d3q19::kQ> into;
    std::array<std::uint32_t, 8> shell;  // its sub-cells
  };
  // A coarse cell whose populations are reconstructed linearly: an interface cell or a cell
  // beyond the shell that content comes from.
  struct SlopeCell {
    std::array<int, 3> at;  // the coarse cell (unwrapped)
    std::size_t own;        // its padded index
    // Neighbours along -e_a and +e_a; a refined one is not used (one-sided slope).
    std::array<std::array<std::size_t, 2>, 3> neighbour;
    std::array<std::array<bool, 2>, 3> usable;
  };
  // Per axis, the fine cells whose difference is the change along that axis (0: none).
  struct Stencil {
    std::size_t plus[3], minus[3];
  };
  // Content from beyond the shell, for each fine step: its coarse cell, its position there and
  // its direction (that of the content, or the opposite where it is a shell cell's own content
  // bounced back in place: two_level.cpp, "walls").
  struct CoarseSource {
    std::uint32_t cell[2];
    std::array<double, 3> offset[2];
    std::uint8_t dir[2];
  };
  // The hot path's tables, by direction (built by build_sources()). Only the contents that
  // reach the box, or come from it, are followed: the rest of an interface cell's coalesced
  // populations would be the mean of linear reconstructions of one coarse cell over its 8
  // sub-cells, which is that cell's population itself, and the coarse lattice already holds it
  // in the slot the interface cell pulls (a D3Q19 corner of the shell touches the box along no
  // direction at all). For each fine step k and direction q, the shell cells whose content
  // after the step is followed, by where it comes from: a fine cell of the box (with the
  // stencil of its change along e_q), another shell cell, or beyond the shell. Loops run
  // direction by direction over these, so each population array is resolved once
  // (FluidLattice::slot_base) and no cell branches on its kind.
  struct FromFine {
    std::uint32_t shell;
    std::size_t cell;
  };
  struct FromShell {
    std::uint32_t shell, from;
  };
  struct FromCoarse {
    std::uint32_t shell, source;
  };
  struct ByDirection {
    std::vector<FromFine> fine;
    std::vector<FromShell> shell;
    std::vector<FromCoarse> coarse;
    std::vector<std::uint32_t> wall;  // bounced back off a wall: the shell cell's opposite content
  };
  std::array<std::array<ByDirection, lattice::d3q19::kQ>, 2> sources_;
  // By direction, the box's fine cells whose neighbour against e_q lies beyond a wall: that
  // neighbour's slot along q (dst) takes the cell's own post-collision population against it.
  struct WallLink {
    std::size_t dst, src;
  };
  std::array<std::vector<WallLink>, lattice::d3q19::kQ> walls_;
  bool near_wall_ = false;  // the box within 2 cells of a wall: the tables depend on where it is
  // By direction, sorted: shell cells exploded (content followed from the start), shell cells
  // that feed a fine cell, interface cells coalesced, slope cells whose slopes are used.
  std::array<std::vector<std::uint32_t>, lattice::d3q19::kQ> exploded_, feeds_, coalesced_, sloped_;
  // A shell cell's content, or its slopes, along q (the arrays hold one direction after another).
  std::size_t at(int q, std::size_t shell) const { return q * shell_fine_index_.size() + shell; }
  const double* slopes(std::uint32_t slope_cell, int q) const {
    return &slope_[(q * slope_cells_.size() + slope_cell) * 3];
  }
  double reconstructed(const T* coarse_slots, std::uint32_t slope_cell, int q,
                       const std::array<double, 3>& offset) const;
  std::array<int, 3> fine_extent() const;
  int coarse_cells(int axis) const;
  // The padded index of coarse cell c, wrapped across periodic faces.
  std::size_t coarse_index(const std::array<int, 3>& c) const;
  struct Geometry;
  void build_tables();
  void clear_tables();
  // After a move by one coarse cell: the tables are the same relative to the box but for the
  // coarse cells they name, whose indices are found again (wrapped across periodic faces).
  void shift_tables(int axis, int dir);
  struct FineField;
  using CellTest = std::function<bool(const std::array<int, 3>&)>;  // of a coarse cell
  void restrict_cells(const CellTest& leaving, const FineField& old);
  void prolong_cells(const RefinedBox& next, const CellTest& entering, const CellTest& usable,
                     const FineField& fresh);
  // Whether coarse cell c (unwrapped) lies in box b, wrapped across periodic faces.
  bool contains(const RefinedBox& b, const std::array<int, 3>& c) const;
  // Whether coarse cell c lies within the lattice along every axis that is not periodic.
  bool in_domain(const std::array<int, 3>& c) const;
  void build_shell(Geometry& g);
  void build_interfaces(Geometry& g);
  void build_sources(Geometry& g);
  Stencil stencil_at(const Geometry& g, const std::array<int, 3>& p, int q) const;
  void build_wall_links(const Geometry& g);
  struct Followed;
  Followed followed(const Geometry& g) const;
  std::uint32_t slope_cell_of(Geometry& g, const std::array<int, 3>& coarse_cell);
  void explode();
  double slope_along(std::size_t slope_cell, int q) const;
  // The incompressible equilibrium of population q at fine cell i (padded), from its moments.
  double fine_equilibrium(std::size_t i, int q) const;
  bool shifts() const {
    return coupling_ == Coupling::shifted || coupling_ == Coupling::shifted_eq;
  }
  void gather(int k, std::pair<std::size_t, std::size_t> shells);
  void feed(int k, std::pair<std::size_t, std::size_t> shells);
  void coalesce();

  RefinedBox box_;
  Coupling coupling_;
  lattice::FluidLattice<T> coarse_;
  lattice::FluidLattice<T> fine_;
  std::vector<std::size_t> shell_fine_index_;   // padded fine index of each shell sub-cell
  std::vector<std::uint32_t> shell_interface_;  // its interface cell
  std::vector<std::array<double, 3>>
      shell_offset_;                  // its centre from its coarse cell's, coarse units
  std::vector<double> slope_;         // per direction, slope cell and axis: change per coarse cell
  std::vector<Interface> interface_;  // slope cells 0 .. size - 1 are these, in order
  std::vector<SlopeCell> slope_cells_;
  std::vector<CoarseSource> coarse_sources_;
  // Held in the sweep's compute type: a float or half lattice rounds every population to
  // float anyway, and the arrays stream through the cache twice per fine step.
  using C = lattice::compute_t<T>;
  std::vector<C> content_, next_;  // per direction and shell cell (at())
  std::vector<C> leave_;           // the leaving shift of the first fine step, the same
  // By direction, the stencil of each of the first fine step's FromFine entries.
  std::array<std::vector<Stencil>, lattice::d3q19::kQ> stencils_;
};

}  // namespace settler::refine
