// The step loop and the effects of a scene (see effect.hpp, effects.hpp).
#include "scene/effects.hpp"

#include "scene/refinement.hpp"
#include "scene/reynolds_control.hpp"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::scene {

const char* stage_name(Stage s) {
  switch (s) {
    case kGeometry:
      return "geometry";
    case kBoundaries:
      return "boundaries";
    case kSweep:
      return "sweep";
    case kForces:
      return "forces";
    case kIntegrate:
      return "integrate";
    case kLevels:
      return "levels";
  }
  return "?";
}

template <class T>
void StepLoop<T>::add(std::unique_ptr<Effect<T>> effect, std::string id,
                      std::vector<std::string> former) {
  ids_.push_back(id.empty() ? effect->name() : std::move(id));
  if (effect->name() != ids_.back()) former.push_back(effect->name());
  former_.push_back(std::move(former));
  effects_.push_back(std::move(effect));
  seconds_.push_back(0.0);
}

template <class T>
void StepLoop<T>::step() {
  const std::size_t nb = world_.bodies.size();
  world_.hydro.assign(nb, coupling::Wrench{});
  world_.external.assign(nb, coupling::Wrench{});
  for (Stage stage : kStageOrder)
    for (std::size_t i = 0; i < effects_.size(); ++i) {
      if (!(effects_[i]->stages() & stage)) continue;
      const auto t0 = std::chrono::steady_clock::now();
      effects_[i]->run(stage, world_);
      seconds_[i] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  world_.time += 1.0;
}

template <class T>
std::vector<std::string> StepLoop<T>::active_effects() const {
  std::vector<std::string> names;
  for (const auto& e : effects_) names.push_back(e->name());
  return names;
}

// Effects' memory is keyed by id ("effect/ID/KEY"; ids are unique in a loop), so neither a
// change of the registry's order nor of an instance's name ("walls" to "periodic+walls")
// moves it. Older checkpoints keyed it by the instance's name, or by position and name
// ("effectI/NAME/KEY"): restore reads those where the id's form is absent.
template <class T>
void StepLoop<T>::save(State& s) const {
  s["loop/time"] = {world_.time};
  for (std::size_t i = 0; i < effects_.size(); ++i) {
    State own;
    effects_[i]->save(own);
    for (auto& [key, value] : own) s[fmt::format("effect/{}/{}", ids_[i], key)] = std::move(value);
    s[fmt::format("effect/{}/seconds", ids_[i])] = {seconds_[i]};
  }
}

namespace {

// The memory kept under "effect/KEY_NAME/" or, failing that, "effectI/KEY_NAME/".
State effect_memory(const State& s, const std::string& name) {
  State own;
  const std::string prefix = "effect/" + name + "/";
  for (const auto& [key, value] : s)
    if (key.rfind(prefix, 0) == 0) own[key.substr(prefix.size())] = value;
  if (!own.empty()) return own;
  for (const auto& [key, value] : s) {
    const std::size_t slash = key.find('/');
    if (key.rfind("effect", 0) != 0 || slash == std::string::npos || slash == 6) continue;
    if (key.find_first_not_of("0123456789", 6) != slash) continue;
    if (key.compare(slash + 1, name.size() + 1, name + "/") != 0) continue;
    own[key.substr(slash + name.size() + 2)] = value;
  }
  return own;
}

}  // namespace

template <class T>
void StepLoop<T>::restore(const State& s) {
  world_.time = s.at("loop/time").at(0);
  for (std::size_t i = 0; i < effects_.size(); ++i) {
    State own = effect_memory(s, ids_[i]);
    for (std::size_t k = 0; own.empty() && k < former_[i].size(); ++k)
      own = effect_memory(s, former_[i][k]);
    if (!own.count("seconds"))
      throw std::runtime_error(fmt::format(
          "checkpoint: it holds no state of effect '{}' (a different scene?)", ids_[i]));
    seconds_[i] = own["seconds"].at(0);
    effects_[i]->restore(own);
    effects_[i]->resumed(world_);
  }
}

template <class T>
std::vector<EffectTiming> StepLoop<T>::timings() const {
  std::vector<EffectTiming> t;
  for (std::size_t i = 0; i < effects_.size(); ++i)
    t.push_back({effects_[i]->name(), effects_[i]->stages(), seconds_[i], effects_[i]->report()});
  return t;
}

namespace {

template <class T>
class CollideStream final : public Effect<T> {
 public:
  std::string name() const override { return "collide_stream"; }
  unsigned stages() const override { return kSweep; }
  void run(Stage, World<T>& w) override { w.fluid.collide_stream(); }
};

template <class T>
class Walls final : public Effect<T> {
 public:
  explicit Walls(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  unsigned stages() const override { return kBoundaries; }
  void run(Stage, World<T>& w) override {
    w.fluid.apply_domain_boundaries();
    fluid_ = &w.fluid;
  }
  // The work the pass does: links (ghost slots written per step), those of them the sweep
  // applies instead, the runs the others were merged into and the cells of the pressure outlets.
  nlohmann::json report() const override {
    if (!fluid_) return nullptr;
    const auto& l = fluid_->boundary_links();
    return {{"links", l.copies.size()},
            {"links_in_sweep", fluid_->links_in_sweep()},
            {"runs", fluid_->boundary_runs()},
            {"pressure_cells", l.pressure.size()}};
  }

 private:
  std::string name_;
  const lattice::FluidLattice<T>* fluid_ = nullptr;
};

template <class T>
class BounceBack final : public Effect<T> {
 public:
  BounceBack(lattice::FluidLattice<T>& fluid, coupling::Interpolation i,
             coupling::MomentumExchange e, int relaxation, std::string name, CoverImpulses cover,
             bool conserve_mass, coupling::Refill refill, coupling::MassReturn mass_return)
      : coupler_(fluid, i, e),
        relaxation_(relaxation),
        name_(std::move(name)),
        impulses_(cover == CoverImpulses::on || (cover == CoverImpulses::automatic &&
                                                 e == coupling::MomentumExchange::conventional)) {
    if (relaxation < 1)
      throw std::invalid_argument(
          fmt::format("coupling.impulse_relaxation: {} (allowed: >= 1 steps)", relaxation));
    coupler_.set_conserve_mass(conserve_mass);
    coupler_.set_mass_return(mass_return);
    coupler_.set_refill(refill);
  }
  std::string name() const override { return name_; }
  unsigned stages() const override { return kGeometry | kBoundaries; }
  // The fluid mass bodies took by covering and gave by refilling, and what was put back.
  nlohmann::json report() const override {
    const auto& st = coupler_.stats();
    return {{"mass_covered", st.mass_covered},
            {"mass_refilled", st.mass_refilled},
            {"mass_links", st.mass_links},
            {"mass_returned", st.mass_returned},
            {"links", st.links_by_order[0] + st.links_by_order[1] + st.links_by_order[2]},
            {"links_by_order", st.links_by_order},
            {"refilled_cells", st.refilled_cells},
            {"solid_cells", st.solid_cells}};
  }
  void run(Stage stage, World<T>& w) override {
    if (stage == kGeometry) {
      const auto& window = w.shared.template get<FineWindow>();
      if (window.moves != frame_moves_) {
        coupler_.reframe(window.frame, w.bodies);  // the lattice moved under the bodies
        frame_moves_ = window.moves;
      }
      if (!resume_poses_.empty()) {
        // A resumed run: rebuild the coupler's cells at the poses of its last update before
        // the checkpoint (a first placement: the lattice already holds their solid cells),
        // so that this update covers and refills exactly what the uninterrupted run did.
        std::vector<body::Pose> now;
        for (std::size_t b = 0; b < w.bodies.size(); ++b) {
          now.push_back(w.bodies[b].pose());
          w.bodies[b].restore_pose(resume_poses_[b]);
        }
        coupler_.update_geometry(w.bodies);
        for (std::size_t b = 0; b < w.bodies.size(); ++b) w.bodies[b].restore_pose(now[b]);
        resume_poses_.clear();
      }
      // Fixed bodies need their geometry once: no refilling, no link rebuild after that.
      bool moving = !placed_;
      for (const auto& b : w.bodies) moving = moving || b.motion() != body::Motion::fixed;
      if (moving) {
        coupler_.update_geometry(w.bodies);
        geometry_poses_.clear();
        for (const auto& b : w.bodies) geometry_poses_.push_back(b.pose());
      }
      placed_ = true;
      return;
    }
    coupler_.apply(w.bodies, wrenches_);
    reservoir_.resize(w.bodies.size());
    for (std::size_t b = 0; b < w.bodies.size(); ++b) {
      w.hydro[b].force += wrenches_[b].force;
      w.hydro[b].torque += wrenches_[b].torque;
      if (impulses_ && b < coupler_.impulses().size()) {
        reservoir_[b].force += coupler_.impulses()[b].force;
        reservoir_[b].torque += coupler_.impulses()[b].torque;
      }
      const double share = 1.0 / relaxation_;
      const coupling::Wrench out{share * reservoir_[b].force, share * reservoir_[b].torque};
      reservoir_[b].force -= out.force;
      reservoir_[b].torque -= out.torque;
      w.hydro[b].force += out.force;
      w.hydro[b].torque += out.torque;
    }
  }

  void save(State& s) const override {
    auto& r = s["reservoir"];
    for (const auto& w : reservoir_)
      for (const auto* v : {&w.force, &w.torque}) r.insert(r.end(), v->data(), v->data() + 3);
    auto& p = s["geometry_poses"];
    for (const auto& q : geometry_poses_) {
      const auto row = body::to_row(q);
      p.insert(p.end(), row.begin(), row.end());
    }
  }
  void restore(const State& s) override {
    const auto& r = s.at("reservoir");
    reservoir_.assign(r.size() / 6, coupling::Wrench{});
    for (std::size_t b = 0; b < reservoir_.size(); ++b) {
      reservoir_[b].force = body::Vec3(r[6 * b], r[6 * b + 1], r[6 * b + 2]);
      reservoir_[b].torque = body::Vec3(r[6 * b + 3], r[6 * b + 4], r[6 * b + 5]);
    }
    const auto& p = s.at("geometry_poses");
    resume_poses_.clear();
    for (std::size_t i = 0; i + 13 <= p.size(); i += 13)
      resume_poses_.push_back(body::pose_from_row(&p[i]));
    geometry_poses_ = resume_poses_;
    placed_ = false;  // the next geometry stage places the coupler, then updates as usual
  }

 private:
  coupling::BodyCoupler<T> coupler_;
  std::uint64_t frame_moves_ = 0;  // the FineWindow's moves the coupler has followed
  int relaxation_;
  std::string name_;
  bool impulses_;
  std::vector<coupling::Wrench> wrenches_, reservoir_;
  std::vector<body::Pose> geometry_poses_, resume_poses_;
  bool placed_ = false;
};

template <class T>
class GravityBuoyancy final : public Effect<T> {
 public:
  GravityBuoyancy(const body::Vec3& g, double rho_f, const lattice::Vec3& tank_force,
                  const lattice::Vec3& fluid_force)
      : g_(g), rho_f_(rho_f), tank_force_(tank_force), fluid_force_(fluid_force) {}
  std::string name() const override { return "gravity_buoyancy"; }
  unsigned stages() const override { return kGeometry | kForces; }
  void run(Stage stage, World<T>& w) override {
    if (stage == kGeometry) {
      apply_tank_bottom(w);
      return;
    }
    for (std::size_t b = 0; b < w.bodies.size(); ++b) {
      const auto& body = w.bodies[b];
      if (body.motion() != body::Motion::free) continue;
      w.external[b].force += (body.density() - rho_f_) * body.shape().volume() * scale(w) * g_;
    }
  }

 private:
  static double scale(const World<T>& w) { return w.shared.template get<GravityScale>().now; }
  // The tank bottom's force on the fluid balances the weight under the gravity of this step
  // (set before the sweep, so a resumed run's first sweep sees what the unbroken one did).
  void apply_tank_bottom(World<T>& w) {
    const bool tank = tank_force_[0] != 0 || tank_force_[1] != 0 || tank_force_[2] != 0;
    if (tank && scale(w) != applied_scale_) {
      applied_scale_ = scale(w);
      lattice::Vec3 f;
      for (int k = 0; k < 3; ++k) f[k] = fluid_force_[k] + tank_force_[k] * applied_scale_;
      w.fluid.set_uniform_force(f);
    }
  }

  body::Vec3 g_;
  double rho_f_;
  lattice::Vec3 tank_force_;
  lattice::Vec3 fluid_force_;  // the scene's own force on the fluid, which gravity does not scale
  double applied_scale_ = 1;
};

template <class T>
class IntegrateBodies final : public BodyIntegrator<T> {
 public:
  using BodyIntegrator<T>::BodyIntegrator;
  std::string name() const override { return "integrate_bodies"; }

 private:
  void advance(World<T>& w, const std::vector<coupling::Wrench>& loads) override {
    for (std::size_t b = 0; b < w.bodies.size(); ++b)
      w.bodies[b].advance(loads[b].force, loads[b].torque, 1.0, w.time);
  }
};

}  // namespace

template <class T>
std::unique_ptr<Effect<T>> make_collide_stream() {
  return std::make_unique<CollideStream<T>>();
}
template <class T>
std::unique_ptr<Effect<T>> make_walls(const std::string& name) {
  return std::make_unique<Walls<T>>(name);
}
template <class T>
std::unique_ptr<Effect<T>> make_bounce_back(lattice::FluidLattice<T>& fluid,
                                            coupling::Interpolation i, coupling::MomentumExchange e,
                                            int relaxation, const std::string& name,
                                            CoverImpulses cover, bool conserve_mass,
                                            coupling::Refill refill,
                                            coupling::MassReturn mass_return) {
  return std::make_unique<BounceBack<T>>(fluid, i, e, relaxation, name, cover, conserve_mass,
                                         refill, mass_return);
}
template <class T>
std::unique_ptr<Effect<T>> make_gravity_buoyancy(const body::Vec3& g, double rho_f,
                                                 const lattice::Vec3& tank_force,
                                                 const lattice::Vec3& fluid_force) {
  return std::make_unique<GravityBuoyancy<T>>(g, rho_f, tank_force, fluid_force);
}
template <class T>
std::unique_ptr<Effect<T>> make_integrate_bodies(bool average, double max_surface_speed) {
  return std::make_unique<IntegrateBodies<T>>(average, max_surface_speed);
}

template <class T>
void BodyIntegrator<T>::run(Stage, World<T>& w) {
  if (last_.size() != w.bodies.size()) last_ = w.hydro;
  loads_.resize(w.bodies.size());
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    coupling::Wrench h = w.hydro[b];
    if (average_) {
      h.force = 0.5 * (h.force + last_[b].force);
      h.torque = 0.5 * (h.torque + last_[b].torque);
    }
    loads_[b] = {h.force + w.external[b].force, h.torque + w.external[b].torque};
  }
  advance(w, loads_);
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    auto& body = w.bodies[b];
    // Fastest point of the surface: translation plus rotation at the bounding radius.
    const auto& p = body.pose();
    const double speed =
        p.velocity.norm() + p.angular_velocity.norm() * body.shape().bounding_radius();
    if (!(speed <= max_speed_))
      throw BodyTooFast(fmt::format(
          "body {} at step {:.0f}: its surface moves {:.3g} cells per step (limit {}): lower the "
          "velocity scale (gravity, or the lattice velocity budget of the scene) or raise the "
          "resolution d_eq",
          b, w.time, speed, max_speed_));
  }
  last_ = w.hydro;
}

template <class T>
void BodyIntegrator<T>::save(State& s) const {
  auto& r = s["last_hydro"];
  for (const auto& w : last_)
    for (const auto* v : {&w.force, &w.torque}) r.insert(r.end(), v->data(), v->data() + 3);
}

template <class T>
void BodyIntegrator<T>::restore(const State& s) {
  const auto& r = s.at("last_hydro");
  last_.assign(r.size() / 6, coupling::Wrench{});
  for (std::size_t b = 0; b < last_.size(); ++b) {
    last_[b].force = body::Vec3(r[6 * b], r[6 * b + 1], r[6 * b + 2]);
    last_[b].torque = body::Vec3(r[6 * b + 3], r[6 * b + 4], r[6 * b + 5]);
  }
}

std::vector<contact::Wall> domain_walls(const lattice::FluidConfig& cfg) {
  std::vector<contact::Wall> walls;
  const double extent[3] = {double(cfg.shape.nx), double(cfg.shape.ny), double(cfg.shape.nz)};
  for (int f = 0; f < 6; ++f) {
    if (cfg.boundaries.faces[f].kind != lattice::FaceKind::wall) continue;
    const int axis = f / 2;
    const bool high = f % 2;
    body::Vec3 point = body::Vec3::Zero(), normal = body::Vec3::Zero();
    point[axis] = high ? extent[axis] : 0.0;
    normal[axis] = high ? -1 : 1;
    walls.push_back({point, normal});
  }
  return walls;
}

#define SETTLER_INSTANTIATE(T)                                                             \
  template class StepLoop<T>;                                                              \
  template std::unique_ptr<Effect<T>> make_collide_stream<T>();                            \
  template std::unique_ptr<Effect<T>> make_walls<T>(const std::string&);                   \
  template std::unique_ptr<Effect<T>> make_bounce_back<T>(                                 \
      lattice::FluidLattice<T>&, coupling::Interpolation, coupling::MomentumExchange, int, \
      const std::string&, CoverImpulses, bool, coupling::Refill, coupling::MassReturn);    \
  template std::unique_ptr<Effect<T>> make_gravity_buoyancy<T>(                            \
      const body::Vec3&, double, const lattice::Vec3&, const lattice::Vec3&);              \
  template class BodyIntegrator<T>;                                                        \
  template std::unique_ptr<Effect<T>> make_integrate_bodies<T>(bool, double);
SETTLER_INSTANTIATE(float)
SETTLER_INSTANTIATE(double)
SETTLER_INSTANTIATE(lattice::Fp16s)
#undef SETTLER_INSTANTIATE

}  // namespace settler::scene
