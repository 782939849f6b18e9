// The step loop as an ordered list of effects, each joining only the stages it declares.
//
// As a LAMMPS fix declares with setmask() where in the timestep it acts, an Effect declares its
// stages, and the loop calls, stage by stage, only the effects registered for it, timing each.
// The scene builder instantiates only what a scene needs (no integrator for a fixed body, no
// lubrication for a single body, no boundary pass without faces to fill), so a run's list of
// active effects and their seconds say what the scene cost and why.
//
// A step:  geometry -> boundaries -> sweep -> levels -> forces -> integrate
//   geometry    bodies moved last step: solid cells, refilling, boundary links
//   boundaries  ghost and solid source slots for the coming sweep; hydrodynamic force
//   sweep       the fused stream-collide
//   levels      a refined run's coarser levels catch up with the finest one (refinement)
//   forces      forces on bodies besides the fluid's (gravity)
//   integrate   bodies advance (with lubrication and contact in sub-steps where the scene has
//               the contacts effect)
#pragma once

#include <any>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include <nlohmann/json.hpp>

#include "body/rigid_body.hpp"
#include "coupling/body_coupling.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::scene {

enum Stage : unsigned {
  kGeometry = 1u << 0,
  kBoundaries = 1u << 1,
  kSweep = 1u << 2,
  kForces = 1u << 3,
  kIntegrate = 1u << 4,
  kLevels = 1u << 5,
};
inline constexpr Stage kStageOrder[] = {kGeometry, kBoundaries, kSweep,
                                        kLevels,   kForces,     kIntegrate};
const char* stage_name(Stage s);

// What one effect hands others during a step (issue 39): each kind is a type declared beside
// the effect that produces it, naming its value and what it holds before its producer first
// runs (so a scene without the producer reads that), e.g.
//   struct Scale { using Value = double; static Value initial() { return 1; } };
// (reynolds_control.hpp's GravityScale, refinement.hpp's FineWindow). A producer with memory
// hands its kinds on again after a restore (Effect::resumed).
// A reader includes the producer's header and asks for the kind; no other effect sees it.
class SharedState {
 public:
  template <class Kind>
  typename Kind::Value& get() {
    std::any& slot = slots_[std::type_index(typeid(Kind))];
    if (!slot.has_value()) slot = typename Kind::Value(Kind::initial());
    return std::any_cast<typename Kind::Value&>(slot);
  }
  template <class Kind>
  const typename Kind::Value& get() const {
    static const typename Kind::Value initial = Kind::initial();
    const auto it = slots_.find(std::type_index(typeid(Kind)));
    return it == slots_.end() ? initial : std::any_cast<const typename Kind::Value&>(it->second);
  }

 private:
  std::map<std::type_index, std::any> slots_;
};

// Everything an effect may read or change during a step.
template <class T>
struct World {
  lattice::FluidLattice<T>& fluid;
  std::vector<body::RigidBody>& bodies;
  std::vector<coupling::Wrench> hydro;     // from the fluid, this step
  std::vector<coupling::Wrench> external;  // from everything else, this step
  double time = 0;                         // lattice time at the start of the step
  SharedState shared;                      // what effects hand each other, by kind
};

// What effects carry from one step to the next, by name, for checkpoints.
using State = std::map<std::string, std::vector<double>>;

template <class T>
class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  virtual unsigned stages() const = 0;  // a mask of Stage bits
  virtual void run(Stage stage, World<T>& world) = 0;
  // Checkpoints: an effect with memory across steps writes it here and reads it back, so that
  // a resumed run continues bit for bit. Keys are the effect's own; the loop prefixes them.
  virtual void save(State&) const {}
  virtual void restore(const State&) {}
  // After restore: hand on again what the effect hands others (World::shared is not in
  // checkpoints), so that a resumed run that steps no further reads what its twin did.
  virtual void resumed(World<T>&) {}
  // What the effect did, for result.json (null: nothing to say).
  virtual nlohmann::json report() const { return nullptr; }
};

struct EffectTiming {
  std::string name;
  unsigned stages;
  double seconds;
  nlohmann::json report = nullptr;  // Effect::report()
};

template <class T>
class StepLoop {
 public:
  StepLoop(lattice::FluidLattice<T>& fluid, std::vector<body::RigidBody>& bodies)
      : world_{fluid, bodies, {}, {}, 0.0, {}} {}

  // `id` keys the effect's memory in checkpoints (its registration's name, which stays when the
  // instance's name says more, as "periodic+walls" does; empty: the instance's name); `former`,
  // the keys older checkpoints used for it, which restore reads where `id` is absent.
  void add(std::unique_ptr<Effect<T>> effect, std::string id = {},
           std::vector<std::string> former = {});
  void step();
  World<T>& world() { return world_; }
  std::vector<std::string> active_effects() const;
  const std::vector<std::unique_ptr<Effect<T>>>& effects() const { return effects_; }
  std::vector<EffectTiming> timings() const;
  void save(State& s) const;     // every effect's memory, and the lattice time
  void restore(const State& s);  // throws std::runtime_error if the effects differ

 private:
  World<T> world_;
  std::vector<std::unique_ptr<Effect<T>>> effects_;
  std::vector<std::string> ids_;
  std::vector<std::vector<std::string>> former_;
  std::vector<double> seconds_;
};

}  // namespace settler::scene
