// Points at their target Reynolds number (issue 17): the effect "reynolds_control".
//
// The paper reaches an Re by choosing the viscosity at fixed gravity. settler keeps the
// viscosity (so tau, and with it stability and the near-contact behaviour, are fixed before the
// run) and scales gravity instead: the same dimensionless point, since the Galileo number that
// results is the one whose fall has the target Re.
//
// The controller follows the lowest free body's speed u along gravity (the leader, which may
// change as bodies interact) and the free bodies' total drag D and buoyant weight W. At the end
// of each block it scales gravity by (D/W) (u_target/u)^gain, u_target = Re nu / length, each
// correction kept within a factor 2: if drag goes as u^gain, that is the weight whose steady
// fall is at u_target, read before the body has reached its terminal speed (D/W < 1 while it
// still accelerates), so corrections start with the first block. Contact forces between the
// bodies cancel in the totals. gain 1.5 is the slope of a disk's drag at the paper's Re.
//   early fall (until fast_until of the run): blocks of `block` lengths of fall;
//   after (the classifier's window opens at half the run): blocks of `window_block` lengths,
//     long enough not to follow a swing, gravity kept within window_band of its value at
//     fast_until; window_block 0 holds it.
// Why not hold it always: in the paper's periodic box a body falls through its own wake once a
// pass, and at fixed gravity a single disk at Re 50 speeds up by 9 % over the run's last two
// thirds (docs/SCENES.md), so a gravity held from the early fall misses the window's mean; the
// band keeps the window's gravity within a stated few per cent.
//
// Joins the geometry stage (it sets the GravityScale for the step, before gravity_buoyancy
// reads it; a resumed run so sees the scale its unbroken twin did) and the forces stage (this
// step's fluid force is known there) to sample.
#pragma once

#include <limits>
#include <memory>

#include "scene/effect.hpp"
#include "scene/scene.hpp"

namespace settler::scene {

// What the controller hands on (World::shared): the factor on the scene's gravity for this
// step, which gravity_buoyancy applies, and its mean since the early fall ended, which scales
// the forces the labels read; 1 and none in a scene without a target.
struct GravityScale {
  struct Value {
    double now = 1;
    double window_mean = std::numeric_limits<double>::quiet_NaN();  // NaN: no window yet
  };
  static Value initial() { return {}; }
};

// nullptr when the scene asks for no target. Throws std::invalid_argument naming the field when
// the scene cannot be controlled (no gravity, no free body).
template <class T>
std::unique_ptr<Effect<T>> make_reynolds_control(const Scene& s);

}  // namespace settler::scene
