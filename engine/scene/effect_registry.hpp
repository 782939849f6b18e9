// Effects by name (issue 18): the one list of every effect a step loop can hold, in the order
// they run within a stage, each with the rule that says when a scene needs it. A simulation
// asks each registration in turn; a new physical effect is its own class (scene/effect.hpp)
// plus one line in this list (effect_registry.cpp).
//
// The assembled list is then checked before the first step, with messages: no effect twice,
// exactly one fused sweep, at most one integrator (stage integrate), and one wherever a body
// moves, since a free or prescribed body nobody integrates would silently stand still; the
// Reynolds controller needs gravity_buoyancy after it (it sets the scale that one reads): the
// ordering rules are data (effect_order_rules), each naming what one effect hands the next.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "refine/two_level.hpp"
#include "scene/effect.hpp"
#include "scene/scene.hpp"

namespace settler::scene {

// What a registration sees while a simulation is assembled.
template <class T>
struct Assembly {
  const Scene& scene;
  lattice::FluidLattice<T>& fluid;
  bool moving = false;                           // a free or prescribed body
  bool free = false;                             // a free body
  bool contacts = false;                         // the scene wants the contact model
  refine::TwoLevelLattice<T>* levels = nullptr;  // a refined run's levels (fluid is the fine)
};

template <class T>
struct EffectRegistration {
  // The effect's stable name: it keys the effect's memory in checkpoints, whatever its
  // instance calls itself ("periodic+walls").
  const char* name;
  // The effect this scene needs, or nullptr when it needs none of this kind.
  std::unique_ptr<Effect<T>> (*make)(const Assembly<T>&);
  // The scene keys it reads (a section "contacts" or a key "fidelity.refill"), in the scene's
  // own tables (scene.cpp), which check and document them: `settler scene effects` lists them.
  std::vector<const char*> knobs;
  // What older checkpoints keyed its memory by, read where its name is absent.
  std::vector<const char*> former;
};

template <class T>
const std::vector<EffectRegistration<T>>& effect_registry();

// An ordering rule of the list, as data: `first` writes something that `then` reads within the
// same stage, so where `first` is in a list, `then` must be there too, and after it.
struct EffectOrder {
  const char* first;
  const char* then;
  const char* what;         // what first hands then, for the messages
  const char* then_absent;  // what a scene without `then` lacks, in the user's words
};
const std::vector<EffectOrder>& effect_order_rules();

// Throws std::logic_error naming what is wrong with an assembled effect list.
void check_effect_list(const std::vector<EffectTiming>& effects, bool moving);

}  // namespace settler::scene
