// Verification cases of the two-level lattice (engine/refine/, issue 36 stage a), shared by
// tests/refine/ (small sizes) and `settler-verify-refine` (the tables of docs/VERIFICATION.md,
// "Refinement").
//
// Each case puts a fine box in the middle of a coarse lattice and measures the flow on the
// leaf cells: the coarse cells outside the box and the fine cells inside it, each at its own
// centre. Diffusive scaling on the coarse level (tau_c fixed, velocity ~ 1/N), so a second-order
// coupling keeps the error falling as N^-2.
#pragma once

#include <vector>

#include "fluid_cases.hpp"
#include "refine/two_level.hpp"

namespace settler::validation {

struct RefineOptions : CaseOptions {
  refine::Coupling coupling = refine::Coupling::shifted;
  // Move the box every so many coarse steps (0: never): Taylor-Green around the middle; the
  // channels one cell along move_axis and back.
  int move_every = 0;
  int move_axis = -1;
  // Instead of moving, the box grows by a cell on both sides along the axis, and shrinks back
  // at the next regrid (TwoLevelLattice::resize_box).
  bool resize = false;
  // The Poiseuille channel's box reaches this near its x_lo wall (0: against it) instead of
  // spanning the middle half (-1).
  int wall_gap = -1;
  // The closed box's refined box instead of the middle one (empty: the middle).
  refine::RefinedBox box{};
};

struct RefinedProfileError {
  int n = 0;                  // coarse cells across the channel
  double l2 = 0;              // relative L2 error of the velocity over the leaf cells
  double linf = 0;            // largest error over the leaf cells / the peak velocity
  double interface_linf = 0;  // largest error over the cells next to the interface / peak
  double uniform_l2 = 0;      // the same channel without a fine box, for scale
  std::uint64_t steps = 0;
};

// Channel between walls in x, periodic in y and z, driven along y; the fine box spans the middle
// half of the width and the middle of y and z, so the flow crosses two of its faces (y) and
// shears across two others (x). With o.wall_gap >= 0 it spans from that many cells off the x_lo
// wall to the middle: the fine level holds the wall.
RefinedProfileError refined_poiseuille(int n, const RefineOptions& o);
// Shear flow between a resting wall (z_lo) and one moving along x (z_hi), the fine box in the
// middle half of the gap: the shear crosses the interface planes z = const.
RefinedProfileError refined_couette(int n, const RefineOptions& o);
// 2D Taylor-Green vortex in a periodic n x n box, the fine box over its middle quarter.
DecayResult refined_taylor_green(int n, const RefineOptions& o);
// Closed box of walls with a sliding lid (z_hi) and a swirl, the fine box in the middle or
// o.box; with o.move_every and o.move_axis the box moves a cell along the axis and back.
MassResult refined_closed_box_mass(int n, int steps, const RefineOptions& o);

double convergence_order(const std::vector<RefinedProfileError>& runs);

}  // namespace settler::validation
