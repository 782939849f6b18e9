// Lubrication and solid contact as an effect of their own (issue 39): the effect "contacts",
// which integrates the bodies in its sub-steps instead of integrate_bodies.
//
// The contact model (contact/contact_model.hpp) advances the bodies through one fluid step in
// sub-steps, each with the interactions (lubrication, solid contact) of that sub-step's poses,
// under the loads of the step (the hydrodynamic wrench, averaged as integrate_bodies averages
// it, plus the external ones). So it is an integrator: a scene gets either this effect or
// integrate_bodies, and the list's check refuses both. What acted, per pair and wall, is kept
// for the trajectory (Simulation::contacts()).
//
// When: where a body moves (fixed bodies alone never touch), as the scene's contacts.mode says:
// "on" always, "off" never, "auto" when a body can come within the model's reach of a wall or
// another body during the run (wants_contacts).
#pragma once

#include <memory>

#include "contact/contact_model.hpp"
#include "scene/effects.hpp"
#include "scene/scene.hpp"

namespace settler::scene {

// Whether the scene gets the contact model. "auto": a free body in a box with a wall or with
// another body always can come within reach; fixed and prescribed bodies move on straight
// lines, so whether they come that close is known before the run (exposed for its tests).
bool wants_contacts(const Scene& s);

// The model's settings from the scene's contacts, viscosity and walls.
contact::ContactSettings contact_settings(const Scene& s);

template <class T>
class ContactIntegrator final : public BodyIntegrator<T> {
 public:
  ContactIntegrator(const Scene& s, bool average_hydrodynamic_force, double max_surface_speed)
      : BodyIntegrator<T>(average_hydrodynamic_force, max_surface_speed),
        model_(contact_settings(s)) {}
  std::string name() const override { return "contacts"; }
  const contact::ContactModel& model() const { return model_; }
  void save(State& s) const override {
    BodyIntegrator<T>::save(s);
    s["contact_normals"] = model_.saved_normals();
    if (const auto slips = model_.saved_slips(); !slips.empty()) s["contact_slips"] = slips;
  }
  void restore(const State& s) override {
    BodyIntegrator<T>::restore(s);
    model_.restore_normals(s.at("contact_normals"));
    // Written only while a friction spring is loaded (and never before friction existed).
    const auto slips = s.find("contact_slips");
    model_.restore_slips(slips == s.end() ? std::vector<double>{} : slips->second);
  }

 private:
  void advance(World<T>& w, const std::vector<coupling::Wrench>& loads) override {
    model_.advance(w.bodies, loads, w.time, 1.0);
  }
  contact::ContactModel model_;
};

}  // namespace settler::scene
