// Composition of a scene's effects (see simulation.hpp).
#include "scene/simulation.hpp"

#include "scene/effect_registry.hpp"

#include <numbers>

namespace settler::scene {

namespace {

lattice::FluidConfig config_with_tank(const Scene& s) {
  lattice::FluidConfig cfg = fluid_config(s);
  if (s.tank_bottom) {
    body::Vec3 weight = body::Vec3::Zero();
    double solid = 0;
    for (const auto& b : s.bodies) {
      const double v = make_shape(b)->volume();
      solid += v;
      if (b.motion == body::Motion::free) weight += (b.density - 1) * v * s.gravity;
    }
    const body::Vec3 f = -weight / (double(s.shape.cells()) - solid);
    cfg.body_force = {f.x(), f.y(), f.z()};
  }
  return cfg;
}

}  // namespace

bool wants_contacts(const Scene& s) {
  if (s.contacts.mode != ContactsMode::automatic) return s.contacts.mode == ContactsMode::on;
  int free = 0;
  for (const auto& b : s.bodies) free += b.motion == body::Motion::free;
  return s.bodies.size() >= 2 && free >= 1;
}

template <class T>
Simulation<T>::Simulation(const Scene& scene)
    : scene_(scene), fluid_(config_with_tank(scene)), loop_(fluid_, bodies_) {
  fluid_.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  bool moving = false, free = false;
  for (const auto& spec : scene.bodies) {
    bodies_.emplace_back(make_shape(spec), spec.density, spec.initial, spec.motion);
    if (spec.motion == body::Motion::prescribed) {
      const body::Pose start = spec.initial;
      bodies_.back().set_trajectory([start](double t) {
        body::Pose p = start;
        p.position += t * start.velocity;
        const double angle = t * start.angular_velocity.norm();
        if (angle > 0)
          p.orientation =
              body::Quat(Eigen::AngleAxisd(angle, start.angular_velocity.normalized())) *
              start.orientation;
        return p;
      });
    }
    moving = moving || spec.motion != body::Motion::fixed;
    free = free || spec.motion == body::Motion::free;
  }
  if (wants_contacts(scene)) {
    contact::ContactSettings cs;
    for (auto* law : {&cs.pair, &cs.wall}) {
      law->viscosity = scene.viscosity;
      law->restitution = scene.contacts.restitution;
      law->contact_steps = scene.contacts.contact_steps;
      law->lubrication = scene.contacts.lubrication;
      law->solid_contact = scene.contacts.solid_contact;
    }
    cs.pair.layers = scene.contacts.body_layers;
    cs.wall.layers = scene.contacts.wall_layers;
    cs.walls = domain_walls(fluid_config(scene));
    contacts_ = std::make_shared<contact::ContactModel>(cs);
  }
  // Every registered effect the scene needs, in the registry's order; then the list is checked.
  const Assembly<T> assembly{scene_, fluid_, moving, free, contacts_};
  for (const auto& r : effect_registry<T>())
    if (auto e = r.make(assembly)) loop_.add(std::move(e));
  check_effect_list(loop_.timings(), moving);
}

template class Simulation<float>;
template class Simulation<double>;

}  // namespace settler::scene
