// A refined run (issue 36): the effect "refinement", which runs the coarse level beside the
// finest one and moves the fine box with the bodies.
//
// The scene is written at the resolution at the bodies, so bodies, contacts, gravity and the
// Reynolds controller are those of a uniform run at that resolution; the step loop steps the
// finest level (World::fluid), a window of the domain whose cells the bodies are coupled to
// through the FineWindow it hands on. The coarse level, of half the resolution, covers the whole
// box with its walls and periodic faces (refine::TwoLevelLattice). Each fine step:
//   geometry    at the start of a coarse step, the box follows the bodies by at most one coarse
//               cell per axis; the FineWindow says where the window now lies (bounce-back
//               re-marks the bodies' cells there)
//   boundaries  the shell's contents for the coming fine sweep (before_fine_step)
//   levels      after it; every second fine step ends a coarse step: coalescence and the
//               coarse sweep, with the tank bottom's force of the step scaled to the coarse level
// The box is sized at the start around every body with its margin and wake (Refinement); it
// grows when the bodies spread beyond that, shrinks when they close in (with 2 coarse cells of
// slack between the two), and must stay 2 coarse cells from walls.
#pragma once

#include <memory>
#include <vector>

#include "coupling/body_coupling.hpp"
#include "refine/two_level.hpp"
#include "scene/effect.hpp"
#include "scene/scene.hpp"

namespace settler::scene {

// What the effect hands on (World::shared): where World::fluid lies in the bodies' coordinates
// and how many times it moved, which bounce-back follows. A uniform run's lattice is the whole
// domain and never moves (no moves).
struct FineWindow {
  struct Value {
    coupling::LatticeFrame frame;
    std::uint64_t moves = 0;
  };
  static Value initial() { return {}; }
};

// The coarse level's configuration for a scene's lattice (written at the resolution at the
// bodies): half the cells per axis, tau and forces scaled acoustically (the fine level that
// refine::fine_config makes from it has the scene's tau and force again). Throws
// std::invalid_argument naming the axis if a cell count is odd.
lattice::FluidConfig coarse_config(const lattice::FluidConfig& scene_lattice);

// The box of whole coarse cells that holds every body with its margin and wake, at the bodies'
// poses; its size stays the run's. Throws std::invalid_argument (naming
// fidelity.refinement) for a scene the box cannot serve.
refine::RefinedBox refined_box(const Scene& s, const std::vector<body::RigidBody>& bodies,
                               const lattice::FluidConfig& coarse);

// Where the fine lattice of a box lies in the scene's cells, in the periodic image nearest
// `near` (a point of the bodies, which keep unwrapped positions across periodic faces).
coupling::LatticeFrame fine_frame(const refine::RefinedBox& box, const lattice::FluidConfig& coarse,
                                  const body::Vec3& near);

// The cells of each level, finest first: the scene's lattice alone in a uniform run; the fine
// lattice (the box and its shell) and the coarse one in a refined run, with the box where the
// scene releases its bodies. Throws std::invalid_argument as refined_box does.
std::vector<double> level_cells(const Scene& s);
// Cell updates per step of the finest level: each level's cells over its step (the coarse one
// steps every second fine step). A uniform run's: its cells.
double cell_updates_per_step(const Scene& s);

template <class T>
std::unique_ptr<Effect<T>> make_refinement(const Scene& s, refine::TwoLevelLattice<T>& levels);

}  // namespace settler::scene
