// Points at their target Reynolds number (issue 17): the effect "reynolds_control".
//
// The paper reaches an Re by choosing the viscosity at fixed gravity. settler keeps the
// viscosity (so tau, and with it stability and the near-contact behaviour, are fixed before the
// run) and scales gravity instead: the same dimensionless point, since the Galileo number that
// results is the one whose fall has the target Re.
//
// The controller follows the lowest free body's speed u along gravity (the leader, which may
// change as bodies interact) and, at the end of each block, scales gravity by
// (u_target / u)^gain, u_target = Re nu / length, each correction kept within a factor 2.
//   early fall (until fast_until of the run): blocks of `block` lengths of fall, u averaged over
//     each block's second half; corrections start once two blocks agree within 10 % (the
//     initial acceleration is over). A steady drag balance gives g ~ u^m, m from 1 (Stokes) to
//     2 (Newton), so gain 1 removes a half to two thirds of the error per block.
//   after (the classifier's window opens at half the run): blocks of `window_block` lengths,
//     u averaged over the whole block, long enough not to follow a swing; 0 holds gravity.
// Why not hold it always: in the paper's periodic box a body falls through its own wake once a
// pass, and at fixed gravity a single disk at Re 50 speeds up by 9 % over the run's last two
// thirds (docs/SCENES.md), so a gravity held from the early fall misses the window's mean.
//
// Joins the geometry stage (the step's start, before gravity_buoyancy reads
// World::gravity_scale), so a resumed run sees the scale its unbroken twin did.
#pragma once

#include <memory>

#include "scene/effect.hpp"
#include "scene/scene.hpp"

namespace settler::scene {

// nullptr when the scene asks for no target. Throws std::invalid_argument naming the field when
// the scene cannot be controlled (no gravity, no free body).
template <class T>
std::unique_ptr<Effect<T>> make_reynolds_control(const Scene& s);

}  // namespace settler::scene
