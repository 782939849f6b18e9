// Broad phase, narrow phase, interaction law and sub-stepped velocity Verlet (see
// contact_model.hpp).
#include "contact/contact_model.hpp"

#include "contact/face_film.hpp"
#include "contact/friction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace settler::contact {

using body::Motion;
using body::RigidBody;
using body::Wrench;

void ContactSettings::validate() const {
  pair.validate();
  wall.validate();
  if (substeps_per_contact < 1)
    throw std::invalid_argument(
        fmt::format("contact.substeps_per_contact: {} (allowed: >= 1)", substeps_per_contact));
  if (max_substeps < 1)
    throw std::invalid_argument(
        fmt::format("contact.max_substeps: {} (allowed: >= 1)", max_substeps));
  for (const auto& w : walls)
    if (!(w.normal.norm() > 0) || !w.point.allFinite())
      throw std::invalid_argument("contact.walls: a wall needs a finite point and a normal");
}

ContactModel::ContactModel(ContactSettings s) : settings_(std::move(s)) {
  settings_.validate();
  for (auto& w : settings_.walls) w.normal.normalize();
}

namespace {

// m_e of eqs 2.18-2.19: the reduced mass of two free bodies; against a body that does not
// respond (fixed, or moved on a prescribed path) the mass of the one that does, as for a wall.
double effective_mass(const RigidBody& a, const RigidBody& b) {
  const bool fa = a.motion() == Motion::free, fb = b.motion() == Motion::free;
  if (fa && fb) return a.mass() * b.mass() / (a.mass() + b.mass());
  if (fa || fb) return fa ? a.mass() : b.mass();
  return a.motion() == Motion::prescribed ? a.mass() : b.mass();
}

double surface_speed(const RigidBody& b) {
  return b.pose().velocity.norm() + b.pose().angular_velocity.norm() * b.shape().bounding_radius();
}

// Sub-steps a law needs at effective mass me and characteristic sizes rc, r_star.
int substeps_for(const LawSettings& law, Partner p, double me, double rc, double r_star,
                 int per_contact) {
  int n = 1;
  if (law.solid_contact) n = int(std::ceil(per_contact / law.contact_steps));
  const double eps0 = law.onset(rc);
  if (law.lubrication && law.viscosity > 0 && eps0 > law.layers.eps1) {
    // Lubrication damping c = 6 pi mu R* (lambda(eps1) - lambda(eps0)): keep c h / m_e <= 1/2.
    const double c = 6 * std::numbers::pi * law.viscosity * r_star *
                     (lubrication_lambda(p, law.layers.eps1) - lubrication_lambda(p, eps0));
    n = std::max(n, int(std::ceil(2 * c * law.dt / me)));
  }
  return n;
}

// The gap within which an interaction is followed: where the model acts or the paper's contact
// begins, whichever is wider.
double reach_of(const LawSettings& law, double rc) {
  return std::max(std::max(law.onset(rc), law.layers.eps0) * rc, law.face_handoff_cells);
}

// The mass that a force along n at point x meets: the free bodies' translation and rotation
// in series (a body that does not respond adds nothing); infinite if none responds.
double mass_at_point(const RigidBody* a, const RigidBody& b, const Vec3& x, const Vec3& n) {
  double inverse = 0;
  for (const RigidBody* body : {a, &b}) {
    if (!body || body->motion() != Motion::free) continue;
    const Vec3 rn = (x - body->pose().position).cross(n);
    inverse += 1 / body->mass() + rn.dot(body->inertia_world().inverse() * rn);
  }
  return inverse > 0 ? 1 / inverse : std::numeric_limits<double>::infinity();
}

}  // namespace

int ContactModel::broad_phase(const std::vector<RigidBody>& bodies, double dt) {
  candidates_.clear();
  int needed = 0;
  const int nb = int(bodies.size());
  for (int j = 0; j < nb; ++j) {
    const RigidBody& b = bodies[j];
    const double rb = b.shape().bounding_radius(), rcb = b.shape().characteristic_size();
    // Anything a body may cover in one step, with room to spare.
    const double move_b = 2 * surface_speed(b) * dt;
    if (settings_.pairs)
      for (int i = 0; i < j; ++i) {
        const RigidBody& a = bodies[i];
        if (a.motion() == Motion::fixed && b.motion() == Motion::fixed) continue;
        const double rca = a.shape().characteristic_size();
        const double rc = std::min(rca, rcb), reach = reach_of(settings_.pair, rc);
        const double apart =
            (b.pose().position - a.pose().position).norm() - a.shape().bounding_radius() - rb;
        if (apart > reach + move_b + 2 * surface_speed(a) * dt) continue;
        candidates_.push_back({i, j, reach, {}, false});
        // Sub-steps keep a responding body stable; bodies on given paths do not respond.
        if (a.motion() != Motion::free && b.motion() != Motion::free) continue;
        const double r_star = rca * rcb / (rca + rcb);
        needed = std::max(needed, substeps_for(settings_.pair, Partner::body, effective_mass(a, b),
                                               rc, r_star, settings_.substeps_per_contact));
      }
    if (b.motion() == Motion::fixed) continue;
    for (int k = 0; k < int(settings_.walls.size()); ++k) {
      const Wall& w = settings_.walls[k];
      const double reach = reach_of(settings_.wall, rcb);
      if (w.normal.dot(b.pose().position - w.point) - rb > reach + move_b) continue;
      candidates_.push_back({-1 - k, j, reach, {}, false});
      if (b.motion() != Motion::free) continue;
      needed = std::max(needed, substeps_for(settings_.wall, Partner::wall, b.mass(), rcb, rcb,
                                             settings_.substeps_per_contact));
    }
  }
  return std::max(needed, 1);
}

namespace {

// The squeeze film of faces closing parallel: its normal force and where it acts replace
// lub_n and lub_at where the film resists more (a: null against the wall `wall`).
void squeeze_film(const LawSettings& law, const Wall* wall, const RigidBody* a, const RigidBody& b,
                  int ia, int ib, const ContactGeometry& g, const std::vector<Wrench>& out,
                  double sub_dt, double rc, double& lub_n, Vec3& lub_at) {
  const auto film = wall ? face_film(*wall, b.shape(), b.pose())
                         : face_film(a->shape(), a->pose(), b.shape(), b.pose(), g.normal);
  if (!film) return;
  const double damping = squeeze_film_damping(law.viscosity, film->area, film->gap,
                                              law.face_handoff_cells, law.layers.eps1 * rc);
  const Vec3 va_film = wall ? Vec3::Zero() : a->velocity_at(film->centroid);
  const double vn_film = (b.velocity_at(film->centroid) - va_film).dot(g.normal);
  // The approach speed the sub-step would end with under the other forces: with it, a film
  // pressed by a steady force lets the faces close at force / c, as a real one does.
  const auto accel = [&](const RigidBody* body, int index) -> Vec3 {
    if (!body || body->motion() != Motion::free) return Vec3::Zero();
    return out[index].force / body->mass();
  };
  const double an = (accel(&b, ib) - accel(a, ia)).dot(g.normal);
  const double film_n =
      -implicit_damping(damping, sub_dt, mass_at_point(a, b, film->centroid, g.normal)) *
      (vn_film + sub_dt * an);
  if (std::abs(film_n) > std::abs(lub_n)) {
    lub_n = film_n;
    lub_at = film->centroid;
  }
}

}  // namespace

void ContactModel::interact(const std::vector<RigidBody>& bodies, Candidate& c,
                            std::vector<Wrench>& out, double weight) {
  const RigidBody& b = bodies[c.b];
  const bool wall = c.a < 0;
  const RigidBody* a = wall ? nullptr : &bodies[c.a];
  ContactGeometry g;
  if (wall) {
    g = against_wall(settings_.walls[-1 - c.a], b.shape(), b.pose());
  } else {
    // A cheap bound first: bounding spheres out of reach need no narrow phase.
    const double apart = (b.pose().position - a->pose().position).norm() -
                         a->shape().bounding_radius() - b.shape().bounding_radius();
    if (apart >= c.reach) {
      slips_.erase({c.a, c.b});
      return;
    }
    auto hint = normals_.find({c.a, c.b});
    g = between(a->shape(), a->pose(), b.shape(), b.pose(), kFlatTolerance,
                hint == normals_.end() ? nullptr : &hint->second);
    normals_[{c.a, c.b}] = g.normal;
  }
  if (g.gap >= c.reach) {
    slips_.erase({c.a, c.b});
    return;
  }
  const LawSettings& law = wall ? settings_.wall : settings_.pair;
  const double rcb = b.shape().characteristic_size();
  const double rca = wall ? rcb : a->shape().characteristic_size();
  const double rc = wall ? rcb : std::min(rca, rcb);
  const double r_star = wall ? rcb : rca * rcb / (rca + rcb);
  const double me = wall ? b.mass() : effective_mass(*a, b);
  const Vec3 va = wall ? Vec3::Zero() : a->velocity_at(g.point);
  const double vn = (b.velocity_at(g.point) - va).dot(g.normal);
  const NormalForce f =
      normal_force(wall ? Partner::wall : Partner::body, law, g.gap, vn, rc, r_star, me);
  // Faces closing parallel: the squeeze film, where it resists more than the sphere law.
  double lub_n = f.lubrication;
  Vec3 lub_at = g.point;
  if (law.face_handoff_cells > 0 && law.lubrication && law.viscosity > 0 &&
      g.gap < law.face_handoff_cells && g.gap >= law.layers.eps2 * rc)
    squeeze_film(law, wall ? &settings_.walls[-1 - c.a] : nullptr, a, b, c.a, c.b, g, out, sub_dt_,
                 rc, lub_n, lub_at);
  // Friction acts with the solid contact, at its point; its spring lives while the pair touches.
  Vec3 solid = f.solid * g.normal;
  if (f.touching && law.solid_contact && law.friction > 0)
    solid += friction_force(law, me, g.normal, b.velocity_at(g.point) - va, f.solid, slip_dt_,
                            slips_.try_emplace({c.a, c.b}, Vec3::Zero()).first->second)
                 .force;
  else
    slips_.erase({c.a, c.b});
  const Vec3 lub = lub_n * g.normal;
  const auto apply = [&](const RigidBody& body, int index, double sign) {
    const Vec3 r_lub = lub_at - body.pose().position, r_solid = g.point - body.pose().position;
    out[index].force += sign * (lub + solid);
    out[index].torque += sign * (r_lub.cross(lub) + r_solid.cross(solid));
    lubrication_on_[index].force += sign * weight * lub;
    lubrication_on_[index].torque += sign * weight * r_lub.cross(lub);
    contact_on_[index].force += sign * weight * solid;
    contact_on_[index].torque += sign * weight * r_solid.cross(solid);
  };
  apply(b, c.b, 1);
  if (!wall) apply(*a, c.a, -1);
  InteractionRecord& r = c.record;
  if (!c.seen || g.gap < r.gap) r.gap = g.gap;
  c.seen = true;
  r.a = c.a;
  r.b = c.b;
  r.normal = g.normal;
  r.point = g.point;
  r.lubrication += weight * lub;
  r.contact += weight * solid;
  r.touching = r.touching || f.touching;
  r.in_range = r.in_range || g.gap < law.layers.eps0 * rc;
  r.feature_a = g.first;
  r.feature_b = g.second;
}

namespace {

// A vector per pair as checkpoint rows (a, b, x, y, z), and back.
using PairVectors = std::map<std::pair<int, int>, Vec3>;

std::vector<double> rows_of(const PairVectors& m) {
  std::vector<double> out;
  for (const auto& [pair, v] : m) {
    const double row[5] = {double(pair.first), double(pair.second), v.x(), v.y(), v.z()};
    out.insert(out.end(), row, row + 5);
  }
  return out;
}

PairVectors pair_vectors_of(const std::vector<double>& rows) {
  PairVectors m;
  for (std::size_t i = 0; i + 5 <= rows.size(); i += 5)
    m[{int(rows[i]), int(rows[i + 1])}] = Vec3(rows[i + 2], rows[i + 3], rows[i + 4]);
  return m;
}

}  // namespace

std::vector<double> ContactModel::saved_normals() const {
  return rows_of(normals_);
}
void ContactModel::restore_normals(const std::vector<double>& rows) {
  normals_ = pair_vectors_of(rows);
}
std::vector<double> ContactModel::saved_slips() const {
  return rows_of(slips_);
}
void ContactModel::restore_slips(const std::vector<double>& rows) {
  slips_ = pair_vectors_of(rows);
}

void ContactModel::add_interactions(const std::vector<RigidBody>& bodies, std::vector<Wrench>& out,
                                    double weight) {
  lubrication_on_.resize(bodies.size());
  contact_on_.resize(bodies.size());
  for (auto& c : candidates_) interact(bodies, c, out, weight);
}

void ContactModel::advance(std::vector<RigidBody>& bodies, const std::vector<Wrench>& base,
                           double t, double dt) {
  records_.clear();
  lubrication_on_.assign(bodies.size(), Wrench{});
  contact_on_.assign(bodies.size(), Wrench{});
  const int n = broad_phase(bodies, dt);
  // A spring outlives its contact only while the pair stays a candidate.
  std::erase_if(slips_, [&](const auto& kv) {
    return std::none_of(candidates_.begin(), candidates_.end(), [&](const Candidate& c) {
      return c.a == kv.first.first && c.b == kv.first.second;
    });
  });
  last_substeps_ = candidates_.empty() ? 0 : n;
  if (candidates_.empty()) {
    // Nothing within reach: the plain integrator, exactly as a scene without contacts.
    for (std::size_t i = 0; i < bodies.size(); ++i)
      bodies[i].advance(base[i].force, base[i].torque, dt, t);
    return;
  }
  if (n > settings_.max_substeps)
    throw ContactTooStiff(fmt::format(
        "contact: the interaction law needs {} sub-steps per fluid step (limit {}): raise "
        "contact.contact_steps (N_c), lower the viscosity or raise the resolution",
        n, settings_.max_substeps));
  // Velocity Verlet in n sub-steps; the trapezoid weights make the records the step's impulse
  // divided by dt.
  const double h = dt / n;
  sub_dt_ = h;
  std::vector<Wrench> w = base;
  // The springs move with the sub-steps' drifts: the first evaluation is at last step's poses.
  slip_dt_ = 0;
  add_interactions(bodies, w, 0.5 / n);
  slip_dt_ = h;
  for (int s = 0; s < n; ++s) {
    for (std::size_t i = 0; i < bodies.size(); ++i)
      bodies[i].kick(w[i].force, w[i].torque, 0.5 * h);
    for (std::size_t i = 0; i < bodies.size(); ++i) bodies[i].drift(h, t + s * h);
    w = base;
    add_interactions(bodies, w, (s + 1 == n ? 0.5 : 1.0) / n);
    for (std::size_t i = 0; i < bodies.size(); ++i)
      bodies[i].kick(w[i].force, w[i].torque, 0.5 * h);
  }
  for (const auto& c : candidates_)
    if (c.seen) records_.push_back(c.record);
}

}  // namespace settler::contact
