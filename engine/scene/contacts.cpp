// When a scene gets the contact model, and the model's settings (see contacts.hpp).
#include "scene/contacts.hpp"

#include <algorithm>

namespace settler::scene {

namespace {

// The model's reach for a body: the larger of the paper's eps0 R_c and the hand-off in cells,
// with a cell to spare.
double reach_of(const Scene& s, const BodySpec& b) {
  const double rc = make_shape(b)->characteristic_size();
  const double eps0 = std::max(s.contacts.body_layers.eps0, s.contacts.wall_layers.eps0);
  return std::max({eps0 * rc, s.contacts.handoff_body, s.contacts.handoff_wall,
                   s.contacts.handoff_face}) +
         1;
}

// The least distance over t in [0, T] of |d0 + t v|.
double least_distance(const body::Vec3& d0, const body::Vec3& v, double T) {
  const double vv = v.squaredNorm();
  const double t = vv > 0 ? std::clamp(-d0.dot(v) / vv, 0.0, T) : 0.0;
  return (d0 + t * v).norm();
}

}  // namespace

bool wants_contacts(const Scene& s) {
  if (s.contacts.mode != ContactsMode::automatic) return s.contacts.mode == ContactsMode::on;
  const auto walls = domain_walls(fluid_config(s));
  int free = 0;
  for (const auto& b : s.bodies) free += b.motion == body::Motion::free;
  // A free body can go anywhere: it meets a wall if there is one, or another body.
  if (free > 0 && (!walls.empty() || s.bodies.size() >= 2)) return true;
  // Fixed and prescribed bodies move on straight lines (or not at all) over the run: whether
  // their bounding spheres come within reach is known in advance.
  const double T = double(s.steps);
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const BodySpec& b = s.bodies[i];
    if (b.motion == body::Motion::fixed) continue;
    const double rb = make_shape(b)->bounding_radius(), reach = reach_of(s, b);
    const body::Vec3 p0 = b.initial.position, v = b.initial.velocity;
    for (const auto& w : walls) {
      const body::Vec3 n = w.normal.normalized();
      // Distance to a plane is linear in t: its least value is at an end of the run.
      const double d = std::min(n.dot(p0 - w.point), n.dot(p0 + T * v - w.point)) - rb;
      if (d < reach) return true;
    }
    for (std::size_t j = 0; j < s.bodies.size(); ++j) {
      if (j == i) continue;
      const BodySpec& o = s.bodies[j];
      const body::Vec3 vo =
          o.motion == body::Motion::fixed ? body::Vec3::Zero() : o.initial.velocity;
      const double apart = least_distance(o.initial.position - p0, vo - v, T) - rb -
                           make_shape(o)->bounding_radius();
      if (apart < std::max(reach, reach_of(s, o))) return true;
    }
  }
  return false;
}

contact::ContactSettings contact_settings(const Scene& s) {
  contact::ContactSettings cs;
  for (auto* law : {&cs.pair, &cs.wall}) {
    law->viscosity = s.viscosity * s.contacts.lubrication_scale;
    law->restitution = s.contacts.restitution;
    law->contact_steps = s.contacts.contact_steps;
    law->lubrication = s.contacts.lubrication;
    law->solid_contact = s.contacts.solid_contact;
    law->friction = s.contacts.friction;
  }
  cs.pair.handoff_cells = s.contacts.handoff_body;
  cs.wall.handoff_cells = s.contacts.handoff_wall;
  cs.pair.face_handoff_cells = cs.wall.face_handoff_cells = s.contacts.handoff_face;
  cs.pair.layers = s.contacts.body_layers;
  cs.wall.layers = s.contacts.wall_layers;
  cs.walls = domain_walls(fluid_config(s));
  return cs;
}

}  // namespace settler::scene
