// A scene made runnable: the fluid, the bodies and the step loop holding only the effects the
// scene calls for, so that a scene without bodies pays for no coupling (docs/ARCHITECTURE.md).
//
//   boundaries   "periodic", "walls" or "periodic+walls", by what the faces hold
//   bounce_back  only with bodies; "bounce_back+refill" when one of them moves
//   gravity_buoyancy  only with gravity and a free body
//   integrate_bodies  only with a free or prescribed body and no contact model
//   contacts     the contact model, which integrates the bodies in its sub-steps instead:
//                mode "auto" builds it for two bodies or more when one of them is free (pairs
//                and walls), mode "on" wherever a body moves, "off" never (scene/contacts.hpp)
// Prescribed bodies move at their initial velocities. The tank bottom (scene.tank_bottom) is a
// uniform upward force on the fluid that balances the free bodies' buoyant weight.
//   refinement   only with fidelity.refinement.levels 2: the coarse level beside the finest
//                one, which is then fluid() (scene/refinement.hpp)
#pragma once

#include <memory>
#include <vector>

#include "contact/contact_model.hpp"
#include "refine/two_level.hpp"
#include "scene/effects.hpp"
#include "scene/scene.hpp"

namespace settler::scene {

template <class T>
class Simulation {
 public:
  explicit Simulation(const Scene& scene);  // throws std::invalid_argument naming the field

  void step() { loop_.step(); }
  const Scene& scene() const { return scene_; }
  // The finest level, where the bodies are: the whole domain in a uniform run, a window of it
  // that follows the bodies in a refined one.
  lattice::FluidLattice<T>& fluid() { return fluid_; }
  // A refined run's two levels; null in a uniform run.
  refine::TwoLevelLattice<T>* levels() { return levels_.get(); }
  std::vector<body::RigidBody>& bodies() { return bodies_; }
  // The contacts effect's model (what acted per pair, for the trajectory); null without one.
  const contact::ContactModel* contacts() const;
  StepLoop<T>& loop() { return loop_; }
  std::vector<std::string> active_effects() const { return loop_.active_effects(); }

 private:
  Scene scene_;
  std::vector<body::RigidBody> bodies_;
  std::unique_ptr<refine::TwoLevelLattice<T>> levels_;  // a refined run's levels
  std::unique_ptr<lattice::FluidLattice<T>> uniform_;   // a uniform run's lattice
  lattice::FluidLattice<T>& fluid_;
  StepLoop<T> loop_;
};

// Where a prescribed body is at time t: its initial velocities held (the scene's paths).
body::Pose prescribed_pose(const body::Pose& start, double t);

}  // namespace settler::scene
