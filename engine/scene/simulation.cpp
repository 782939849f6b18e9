// Composition of a scene's effects (see simulation.hpp).
#include "scene/simulation.hpp"

#include "scene/contacts.hpp"
#include "scene/effect_registry.hpp"
#include "scene/refinement.hpp"

#include <algorithm>
#include <cmath>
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
    for (int k = 0; k < 3; ++k) cfg.body_force[k] += f[k];
  }
  return cfg;
}

}  // namespace

body::Pose prescribed_pose(const body::Pose& start, double t) {
  body::Pose p = start;
  p.position += t * start.velocity;
  const double angle = t * start.angular_velocity.norm();
  if (angle > 0)
    p.orientation = body::Quat(Eigen::AngleAxisd(angle, start.angular_velocity.normalized())) *
                    start.orientation;
  return p;
}

namespace {

std::vector<body::RigidBody> make_bodies(const Scene& scene) {
  std::vector<body::RigidBody> bodies;
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const BodySpec& spec = scene.bodies[i];
    bodies.emplace_back(make_shape(spec), spec.density, release_pose(scene, i), spec.motion);
    if (spec.motion == body::Motion::prescribed) {
      const body::Pose start = spec.initial;
      bodies.back().set_trajectory([start](double t) { return prescribed_pose(start, t); });
    }
  }
  return bodies;
}

template <class T>
std::unique_ptr<refine::TwoLevelLattice<T>> make_levels(const Scene& s,
                                                        const std::vector<body::RigidBody>& b) {
  if (s.fidelity.refinement.levels < 2) return nullptr;
  const lattice::FluidConfig coarse = coarse_config(config_with_tank(s));
  return std::make_unique<refine::TwoLevelLattice<T>>(coarse, refined_box(s, b, coarse),
                                                      s.fidelity.refinement.coupling);
}

}  // namespace

template <class T>
Simulation<T>::Simulation(const Scene& scene)
    : scene_(scene),
      bodies_(make_bodies(scene)),
      levels_(make_levels<T>(scene, bodies_)),
      uniform_(levels_ ? nullptr
                       : std::make_unique<lattice::FluidLattice<T>>(config_with_tank(scene))),
      fluid_(levels_ ? levels_->fine() : *uniform_),
      loop_(fluid_, bodies_) {
  const body::Vec3 u = scene.fluid_velocity;
  if (levels_) {
    levels_->initialize([u](double, double, double) {
      return std::array<double, 4>{0, u.x(), u.y(), u.z()};
    });
    body::Vec3 centre = body::Vec3::Zero();
    for (const auto& b : bodies_) centre += b.pose().position / double(bodies_.size());
    loop_.world().shared.template get<FineWindow>() = {
        fine_frame(levels_->box(), levels_->coarse().config(), centre), 1};
  } else {
    fluid_.initialize([u](int, int, int) { return std::array<double, 4>{0, u.x(), u.y(), u.z()}; });
  }
  bool moving = false, free = false;
  for (const BodySpec& spec : scene.bodies) {
    moving = moving || spec.motion != body::Motion::fixed;
    free = free || spec.motion == body::Motion::free;
  }
  // Every registered effect the scene needs, in the registry's order; then the list is checked.
  const Assembly<T> assembly{scene_, fluid_, moving, free, wants_contacts(scene), levels_.get()};
  for (const auto& r : effect_registry<T>())
    if (auto e = r.make(assembly))
      loop_.add(std::move(e), r.name, {r.former.begin(), r.former.end()});
  check_effect_list(loop_.timings(), moving);
}

template <class T>
const contact::ContactModel* Simulation<T>::contacts() const {
  for (const auto& e : loop_.effects())
    if (const auto* c = dynamic_cast<const ContactIntegrator<T>*>(e.get())) return &c->model();
  return nullptr;
}

template class Simulation<float>;
template class Simulation<double>;
template class Simulation<lattice::Fp16s>;

}  // namespace settler::scene
