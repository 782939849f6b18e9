// The paper's section 3 set-up for the validation programs: the domain 9.4 x 37.6 x 9.4 d_eq
// (walls in x and z, periodic in y), the release point d1 = 6.27 d_eq below the top, the pitch
// theta0 (angle between the disk's axis and y: 0 is broadside-on), and the choice of viscosity
// and gravity for a target Reynolds number on d_c through Clift et al.'s drag.
// The pieces come from the scene builder (engine/scene/two_disk.hpp), which owns the set-up.
#pragma once

#include "body/rigid_body.hpp"
#include "scene/scene.hpp"

namespace settler::validation {

// The box as a scene (no bodies, no gravity yet, every fidelity knob at the scene's default):
// the programs add their bodies and knobs and run it with scene::Simulation, as a campaign runs.
scene::Scene paper_scene(double deq, double nu, std::int64_t steps);

// A free disk (diameter dc, length lc, rho_s / rho_f) released at rest `below_top` cells under
// the top of the scene's box, at pitch theta0.
scene::BodySpec paper_disk(const scene::Scene& s, const std::string& name, double dc, double lc,
                           double rho, double below_top, double theta0_deg);

// Pitch of a disk from its axis, degrees (the paper's theta, analysis::pitch_degrees).
double pitch_degrees(const body::RigidBody& b);

struct FluidChoice {
  double nu, g;
};
// nu = u dc / re and g such that the Clift drag at re balances the buoyant weight at speed u.
FluidChoice fluid_for_reynolds(double re_dc, double u, double dc, double deq, double rho);

}  // namespace settler::validation
