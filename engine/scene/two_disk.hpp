// The paper's set-up as a scene (section 3): two identical disks of dimensionless moment of
// inertia I*, released in tandem with pitch theta0 and centres d2 apart, to settle at a
// Reynolds number Re (on d_eq, eq 5.2).
//
//   I*  -> aspect ratio by eq 1.1 inverted at rho_s/rho_f = 1.2 (Table 1), d_c and l_c at the
//          volume of the sphere of diameter d_eq
//   Re  -> nu = u_ref d_eq / Re, and gravity such that the Clift et al. drag of a broadside
//          disk at Re_dc = Re d_c / d_eq balances the buoyant weight at speed u_ref: the disks
//          should fall at about u_ref; with re_control (the default) that gravity is the
//          controller's start, scaled during the early fall until the lowest disk falls at
//          u_ref (scene/reynolds_control.hpp; the measured Re is what the results report)
//   domain 9.4 x 37.6 x 9.4 d_eq, walls in x and z, periodic in y (with a tank bottom: the
//   weight balanced by a uniform force on the fluid); the upper disk ("trailing")
//   at (Lx/2, Ly - 6.27 d_eq, Lz/2), the lower ("leading") d2 below, both at rest.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace settler::scene {

// Above this cell Reynolds number (Re / d_eq) a point that does not name them runs the recursive
// regularized operator and the linear rule (resolve_low_viscosity, two_disk_knobs.hpp). MRT's
// largest stable one in the stability map, rounded down: 42 ran, 62 diverged in the bulk of the
// wake (a Fig 16 pair beside a wall, d_eq 12, quadratic; bench/stability_map.py). With rr the
// quadratic rule then diverged at a rim in the paper's box (Fig 16 and the thin pair at Re 700,
// step ~11 300 at d_eq 12) where the linear one ran both (docs/ACCURACY.md, "Stability map").
inline constexpr double kLowViscosityCellRe = 40;

struct TwoDiskParameters {
  double istar = 5.97e-3, re = 100, theta0 = 60, d2 = 2.82;  // d2 in d_eq
  double deq = 8, u_ref = 0.04, density_ratio = 1.2;
  std::int64_t steps = 0;  // 0: a fall of three domain heights at u_ref
  // Scale gravity during the early fall so that the leading disk lands at Re (the Clift-based
  // gravity below is only the start: a pair falls 21-27 % faster than one disk).
  bool re_control = true;
  // The paper's "very deep tank": a uniform force on the fluid balances the disks' buoyant
  // weight, so the periodic column does not accelerate downwards as a whole (without it a disk
  // at Re 50 speeds up by a further 2 % of its speed over a run, docs/SCENES.md).
  bool tank_bottom = true;
  // Coulomb friction of the disks' solid contacts (contact/friction.hpp); 0: the paper's law.
  double friction = 0;
  // A seeded tilt of each disk's axis out of the plane of release (scene/perturbation.hpp), so
  // that planar or 3D motion is the physics' answer, reproducible from the seed.
  ReleasePerturbation perturbation = kDefaultReleasePerturbation;
  // Run past `steps` until the labels settle, at most cap x steps (scene/until_settled.hpp).
  UntilSettled until_settled = kDefaultUntilSettled;
  int trajectory_every = 50, checkpoint_every = 10000, fields_every = 0;
  Fidelity fidelity;
  // The low-viscosity rules, each spent once resolved (0) and turned off by its own key given
  // (or by a job's stored identity, which names both): above these cell Reynolds numbers the
  // operator becomes rr and the bounce-back rule linear.
  double rr_above_cell_re = kLowViscosityCellRe;
  double linear_above_cell_re = kLowViscosityCellRe;
};

Scene two_disk_scene(const TwoDiskParameters& p);  // throws std::invalid_argument naming the knob

// The pieces of the set-up, shared with the validation programs:
// the section 3 box (9.4 x 37.6 x 9.4 d_eq, walls in x and z, periodic in y),
lattice::GridShape paper_shape(double deq);
std::array<lattice::FaceKind, 6> paper_faces();
// a disk's orientation at pitch theta0 (its axis theta0 from y, in the y-z plane),
body::Quat pitch_orientation(double theta0_deg);
// and the gravity whose buoyant weight balances Clift's drag at Re_dc and speed u.
double gravity_for_reynolds(double re_dc, double u, double dc, double deq, double density_ratio);

// Limits a scene must meet before it runs. Errors stop it; warnings are printed.
struct Finding {
  bool error;
  std::string message;  // says which knob to turn
  // The knob's JSON path: the sweep/builder key for a two-disk scene ("fidelity.deq",
  // "fidelity.u_ref", "d2"), the scene document's key otherwise ("fluid.viscosity",
  // "bodies[1].shape.length", "domain.cells").
  std::string field = "";
};
// The limits behind those findings, each with its evidence (the messages cite it).
struct ValidityLimits {
  double tau_min = 0.5 + 1e-3;  // error at or below: the stability edge tau = 1/2
  double tau_warn = 0.505;      // warning below: thin disks diverged at 0.502-0.5036 (quadratic)
  double mach_max = 0.3;        // error above: compressible flow
  double mach_warn = 0.17;      // warning above: Ma^2 errors grow past ~3 %
  double grid_re_warn = 40;     // u/nu above: past the paper's own 31 (Re 1000 at d_eq 31.88)
  double half_re_warn = 26;     // Re below, with half storage: measured down to Re_dc 50 only
  double min_thickness = 1.4142135623730951;  // cells: diagonal links pass through thinner
  // lattice + bodies + output
  double bytes_per_cell_float = 100, bytes_per_cell_double = 180, bytes_per_cell_half = 62;
  double memory_fraction = 0.8;   // of the machine's memory a lattice may take
  double near_gap = 1;            // cells: bodies this close at release are in contact at once
  double domain_margin = 2;       // cells the domain must exceed the largest body by
  double si_rounding_warn = 0.1;  // cells an SI box may grow or shrink by rounding to cells
};

// The memory a run of the scene takes, about (its lattice in the scene's precision).
double memory_bytes(const Scene& s, const ValidityLimits& lim = {});

std::vector<Finding> check_validity(const Scene& s, double memory_bytes_available = 0,
                                    const ValidityLimits& limits = {});

}  // namespace settler::scene
