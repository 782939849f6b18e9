// Bodies on the fine level of a refined run (issue 36, stage b): one scene run on a uniform
// lattice at the bodies' resolution and refined (fidelity.refinement.levels 2, a coarse level
// of half the resolution outside a box that follows the bodies), the two compared. Shared by
// tests/refine/ (small sizes) and `settler-verify-refine bodies`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fluid_cases.hpp"
#include "scene/scene.hpp"

namespace settler::validation {

struct FallRun {
  std::string health;                // empty while healthy
  std::vector<double> speed, force;  // per step: fall speed, hydrodynamic force against gravity
  std::vector<std::uint64_t> moves;  // steps after which the refined box had moved
  int least_box_x = -1;              // the refined box's least lo along x over the run
  double travelled = 0;              // cells fallen
  double seconds = 0;
};

struct RefinedFall {
  FallRun uniform, refined;
  double speed_uniform = 0, speed_refined = 0;  // mean fall speed over the last third
  double drag_uniform = 0, drag_refined = 0;    // mean force against gravity, the same window
  double rel_speed = 0, rel_drag = 0;           // refined against uniform
  // The refined force's largest change from one step to the next at the steps right after a
  // move of the box, and at all other steps of the window (its ripple).
  double jump_at_moves = 0, ripple = 0;
  double uniform_ripple = 0;  // the uniform run's, over the same window
};

// A sphere of diameter d falling along -y through a periodic box of 6d x 12d x 6d, across the
// periodic face (tau at the bodies 0.6, density 1.5, Re about 5), for `steps` steps.
scene::Scene falling_sphere_scene(int d, int steps, const CaseOptions& o);
// A disk (aspect ratio 1/6, the paper's thick disk) falling broadside in the same box.
scene::Scene falling_disk_scene(int d, int steps, const CaseOptions& o);
// The falling sphere between resting walls in x, released with its centre 1.25 d from the x_lo
// wall (its surface 0.75 d from it): the refined box, its margin 1 d, reaches the wall.
scene::Scene sphere_beside_wall_scene(int d, int steps, const CaseOptions& o);
// The scene run both ways (its fidelity.refinement margins as given, levels 1 and 2).
RefinedFall refined_fall(const scene::Scene& s);

// Two heavy spheres (d 6, density 10) launched apart sideways at 0.05, no gravity, in a 96 x 48
// x 36 periodic box: their spread grows by about 12 cells, more than a refined box's first
// size holds with its margin, so the box must grow with them.
scene::Scene parting_spheres_scene(int steps);
// The same spheres launched towards each other from 23.6 cells apart: they close by about 12
// cells, so the box, sized for them at the start, becomes wider than they need.
scene::Scene closing_spheres_scene(int steps);

}  // namespace settler::validation
