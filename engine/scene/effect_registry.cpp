// The list of effects and the checks on an assembled list (see effect_registry.hpp).
#include "scene/effect_registry.hpp"

#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "scene/contacts.hpp"
#include "scene/effects.hpp"
#include "scene/refinement.hpp"
#include "scene/reynolds_control.hpp"

namespace settler::scene {

namespace {

// "periodic", "walls" or "periodic+walls": what the faces hold.
std::string boundary_name(const Scene& s) {
  bool periodic = false, walls = false;
  for (auto k : s.faces) (k == lattice::FaceKind::periodic ? periodic : walls) = true;
  return periodic && walls ? "periodic+walls" : (walls ? "walls" : "periodic");
}

template <class T>
std::unique_ptr<Effect<T>> refinement_for(const Assembly<T>& a) {
  return a.levels ? make_refinement<T>(a.scene, *a.levels) : nullptr;
}

template <class T>
std::unique_ptr<Effect<T>> bounce_back_for(const Assembly<T>& a) {
  if (a.scene.bodies.empty()) return nullptr;
  const auto& f = a.scene.fidelity;
  return make_bounce_back<T>(a.fluid, f.interpolation, f.exchange, f.impulse_relaxation,
                             a.moving ? "bounce_back+refill" : "bounce_back", f.cover_impulses,
                             f.conserve_mass, f.refill, f.mass_return);
}

// A refined run's domain faces are its coarse level's, which fills them within its own step;
// the fine window's faces touch only its shell, which the refinement fills and no fluid cell
// streams from the ghosts beyond: a boundary pass there was a tenth of the run's time for
// nothing (measured at Fig 12, 32/16).
template <class T>
std::unique_ptr<Effect<T>> walls_for(const Assembly<T>& a) {
  if (a.levels) return nullptr;
  return make_walls<T>(boundary_name(a.scene));
}

template <class T>
std::unique_ptr<Effect<T>> collide_stream_for(const Assembly<T>&) {
  return make_collide_stream<T>();
}

template <class T>
std::unique_ptr<Effect<T>> reynolds_control_for(const Assembly<T>& a) {
  return make_reynolds_control<T>(a.scene);
}

template <class T>
std::unique_ptr<Effect<T>> gravity_buoyancy_for(const Assembly<T>& a) {
  if (!a.free || !(a.scene.gravity.norm() > 0)) return nullptr;
  // The lattice's force is the scene's own plus the tank bottom's; only the latter follows gravity.
  const auto& own = a.scene.fluid_acceleration;
  lattice::Vec3 tank = a.fluid.config().body_force;
  for (int k = 0; k < 3; ++k) tank[k] -= own[k];
  return make_gravity_buoyancy<T>(a.scene.gravity, 1.0, tank, {own.x(), own.y(), own.z()});
}

template <class T>
std::unique_ptr<Effect<T>> contacts_for(const Assembly<T>& a) {
  if (!a.moving || !a.contacts) return nullptr;
  const auto& f = a.scene.fidelity;
  return std::make_unique<ContactIntegrator<T>>(a.scene, f.force_averaging, f.max_surface_speed);
}

template <class T>
std::unique_ptr<Effect<T>> integrate_bodies_for(const Assembly<T>& a) {
  if (!a.moving || a.contacts) return nullptr;
  const auto& f = a.scene.fidelity;
  return make_integrate_bodies<T>(f.force_averaging, f.max_surface_speed);
}

}  // namespace

template <class T>
const std::vector<EffectRegistration<T>>& effect_registry() {
  static const std::vector<EffectRegistration<T>> registry = {
      // Gravity first: it sets the tank bottom's force on the fluid at the step's start, before
      // bounce-back's refilling reads the force (found by a resume test: a resumed run's first
      // refill saw the unscaled force).
      {"reynolds_control", reynolds_control_for<T>, {"reynolds_control"}, {}},
      {"gravity_buoyancy", gravity_buoyancy_for<T>, {"gravity", "tank_bottom"}, {}},
      // The refined box moves before bounce-back places the bodies' cells in it.
      {"refinement", refinement_for<T>, {"fidelity.refinement"}, {}},
      {"bounce_back",
       bounce_back_for<T>,
       {"fidelity.interpolation", "fidelity.momentum_exchange", "fidelity.impulse_relaxation",
        "fidelity.cover_impulses", "fidelity.conserve_mass", "fidelity.mass_return",
        "fidelity.refill"},
       {}},
      {"walls", walls_for<T>, {"boundaries"}, {}},
      {"collide_stream",
       collide_stream_for<T>,
       {"fidelity.collision", "fidelity.precision", "fidelity.mrt_magic_q", "fidelity.trt_magic",
        "fidelity.bulk_rate", "fluid"},
       {}},
      // One integrator: the contact model sub-steps the bodies with lubrication and contact;
      // without it each body advances alone.
      {"contacts",
       contacts_for<T>,
       {"contacts", "fidelity.force_averaging", "fidelity.max_surface_speed"},
       {"contacts+integrate_bodies"}},
      {"integrate_bodies",
       integrate_bodies_for<T>,
       {"fidelity.force_averaging", "fidelity.max_surface_speed"},
       {}},
  };
  return registry;
}

const std::vector<EffectOrder>& effect_order_rules() {
  static const std::vector<EffectOrder> rules = {
      {"reynolds_control", "gravity_buoyancy", "the gravity scale of the step", "no gravity"},
      {"refinement", "bounce_back", "where the fine window lies", "no body to follow"},
  };
  return rules;
}

void check_effect_list(const std::vector<EffectTiming>& effects, bool moving) {
  std::set<std::string> names;
  std::vector<std::string> sweeps, integrators;
  for (const auto& e : effects) {
    if (!names.insert(e.name).second)
      throw std::logic_error(fmt::format("the effect {} is in the step loop twice", e.name));
    if (e.stages == 0)
      throw std::logic_error(fmt::format("the effect {} joins no stage of the step", e.name));
    if (e.stages & kSweep) sweeps.push_back(e.name);
    if (e.stages & kIntegrate) integrators.push_back(e.name);
  }
  if (sweeps.size() != 1)
    throw std::logic_error(fmt::format(
        "the step loop needs exactly one sweep (stream and collide), it has {}", sweeps.size()));
  if (integrators.size() > 1)
    throw std::logic_error(
        fmt::format("two effects integrate the bodies: {} and {}", integrators[0], integrators[1]));
  // An instance is named by its registration, or by it and a variant ("bounce_back+refill").
  const auto at = [&](const char* name) {
    const std::string variant = std::string(name) + "+";
    for (std::size_t i = 0; i < effects.size(); ++i)
      if (effects[i].name == name || effects[i].name.rfind(variant, 0) == 0) return int(i);
    return -1;
  };
  for (const auto& rule : effect_order_rules()) {
    const int first = at(rule.first);
    if (first < 0) continue;
    const int then = at(rule.then);
    if (then < 0)
      throw std::logic_error(fmt::format("{} sets {}, but the scene has {} (no {})", rule.first,
                                         rule.what, rule.then_absent, rule.then));
    if (then < first)
      throw std::logic_error(
          fmt::format("{} must run before {}, which reads {}", rule.first, rule.then, rule.what));
  }
  if (moving && integrators.empty())
    throw std::logic_error(
        "a body is free or prescribed but no effect integrates it: it would stand still");
}

template const std::vector<EffectRegistration<float>>& effect_registry<float>();
template const std::vector<EffectRegistration<double>>& effect_registry<double>();
template const std::vector<EffectRegistration<lattice::Fp16s>>& effect_registry<lattice::Fp16s>();

}  // namespace settler::scene
