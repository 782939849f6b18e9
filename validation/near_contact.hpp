// Near-contact approach runs (issue 21): a body driven at constant speed through fluid towards
// a wall, or two equal bodies closing along their line of centres at 2U (drifting together so
// that the gap sweeps the lattice's phases; the resistance to the approach is the half-
// difference of their forces, by the linearity of creeping flow), with the
// resolved (lattice) force and the near-contact model's force recorded step by step. Spheres
// are held against Brenner's exact resistances (stokes_resistance.hpp); disks, approaching
// face-on, have no exact reference and are judged on the continuity of the total force across
// the hand-off and on its convergence with resolution. `settler-near-contact` runs them and
// prints the tables of docs/CONTACTS.md.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace settler::validation {

enum class Approach { sphere_wall, sphere_pair, disk_wall, disk_pair };
Approach approach_from_name(const std::string& name);  // throws std::invalid_argument
std::string approach_name(Approach a);

struct ApproachSetup {
  Approach kind = Approach::sphere_wall;
  double size = 6;                // sphere radius, or disk diameter d_c, cells
  double aspect = 0.1;            // disks: l / d_c
  double speed = 0.001;           // U: towards the wall, or half a pair's closing speed
  double tau = 2;                 // relaxation time of the shear modes
  double box = 10;                // the periodic sides of the box, in sphere radii (disk d_c / 2)
  double start_gap = 2.5;         // in sphere radii (disk d_c / 2)
  double end_gap = 0.005;         // in sphere radii (disk d_c / 2)
  double handoff_cells = 0;       // the model's hand-off (0: the paper's eps0)
  double face_handoff_cells = 0;  // disks: the squeeze film's hand-off (0: no film)
  bool lubrication = true;        // the model on (its force is recorded apart from the lattice's)
  bool magic_q = false;  // MRT's s_q tied to tau (Lambda = 3/16): walls mid-link at any tau
  std::string interpolation = "quadratic";  // of the bodies' bounce-back: simple, linear, ...
  std::string collision = "mrt";            // the operator: mrt, trt, bgk, rr
};

// One fluid step of the approach; forces are those resisting it (positive), on one body.
struct ApproachStep {
  double gap = 0;          // surface to surface at the step's start, cells
  double resolved = 0;     // from the lattice
  double lubrication = 0;  // from the model, averaged over the step
};

struct ApproachRun {
  ApproachSetup setup;
  double viscosity = 0;  // dynamic, lattice units (rho_f = 1)
  double radius = 0;     // a: sphere radius, disk d_c / 2
  double rc = 0, r_star = 0;
  std::vector<int> shape;  // nx, ny, nz
  std::vector<ApproachStep> steps;
  double seconds = 0;
};

ApproachRun run_approach(const ApproachSetup& s);

// Spheres: Brenner's exact force at a gap (cells) for this run's geometry, 6 pi mu a U lambda.
double exact_force(const ApproachRun& run, double gap);

// What the model would have added at a gap with another hand-off (cells; 0 the paper's): the
// law evaluated offline, so one run shows every threshold (the bodies are driven, so the
// model's force does not change their path or the flow).
double model_force(const ApproachRun& run, double gap, double handoff_cells);

// The mean of f(step) over the steps whose gap lies within one cell of travel centred on
// `gap` (narrowed to [gap/2, 3 gap/2] below one cell): the lattice's force ripples with the
// period of a cell as the surface crosses lattice planes. NaN if no step is in the window.
template <class F>
double mean_over_cell(const ApproachRun& run, double gap, F f) {
  const double half = gap < 1 ? 0.5 * gap : 0.5;
  double sum = 0;
  int n = 0;
  for (const auto& st : run.steps)
    if (st.gap >= gap - half && st.gap <= gap + half) {
      sum += f(st);
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace settler::validation
