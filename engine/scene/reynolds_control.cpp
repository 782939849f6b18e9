// The Reynolds controller (see reynolds_control.hpp).
#include "scene/reynolds_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::scene {

namespace {

template <class T>
class ReynoldsController final : public Effect<T> {
 public:
  ReynoldsController(const ReynoldsControl& c, const body::Vec3& gravity, double nu, double length,
                     std::int64_t steps)
      : c_(c),
        down_(gravity.normalized()),
        g_(gravity.norm()),
        u_target_(c.target * nu / length),
        fast_steps_(blocks(c.block, length)),
        window_steps_(c.window_block > 0 ? blocks(c.window_block, length) : 0),
        fast_until_(std::llround(c.fast_until * double(steps))) {}

  std::string name() const override { return "reynolds_control"; }
  unsigned stages() const override { return kGeometry | kForces; }

  void run(Stage stage, World<T>& w) override {
    const bool fast = w.time < double(fast_until_);
    if (stage == kGeometry) {  // the scale of this step, before anything reads it
      if (!fast) {
        if (!in_window_) start_window();
        lowest_scale_ = std::min(lowest_scale_, scale_);
        highest_scale_ = std::max(highest_scale_, scale_);
        window_scale_sum_ += scale_, ++window_scale_steps_;
      }
      hand_on(w);
      return;
    }
    if (fast || window_steps_ > 0) sample(w, fast);  // forces: this step's fluid force is in
  }

  void resumed(World<T>& w) override { hand_on(w); }

  void save(State& s) const override {
    s["memory"] = {scale_,
                   sum_u_,
                   sum_drag_,
                   sum_weight_,
                   double(in_block_),
                   double(updates_),
                   first_update_time_,
                   lowest_scale_,
                   highest_scale_,
                   double(in_window_),
                   window_start_scale_,
                   window_sum_u_,
                   double(window_samples_),
                   last_mean_,
                   window_scale_sum_,
                   double(window_scale_steps_)};
  }
  void restore(const State& s) override {
    const auto& m = s.at("memory");
    if (m.size() != 16)
      throw std::runtime_error("checkpoint: reynolds_control's memory is malformed");
    scale_ = m[0], sum_u_ = m[1], sum_drag_ = m[2], sum_weight_ = m[3];
    in_block_ = std::int64_t(m[4]), updates_ = int(m[5]), first_update_time_ = m[6];
    lowest_scale_ = m[7], highest_scale_ = m[8], in_window_ = m[9] != 0;
    window_start_scale_ = m[10], window_sum_u_ = m[11];
    window_samples_ = std::int64_t(m[12]);
    last_mean_ = m[13], window_scale_sum_ = m[14], window_scale_steps_ = std::int64_t(m[15]);
  }

  nlohmann::json report() const override {
    nlohmann::json window = nullptr;
    if (highest_scale_ > 0)
      window = {
          {"lowest", lowest_scale_},
          {"highest", highest_scale_},
          {"mean", window_scale_sum_ / double(std::max<std::int64_t>(1, window_scale_steps_))}};
    return {{"target", c_.target},
            {"u_target", u_target_},
            {"gravity_scale", scale_},
            {"gravity_scale_after_fast", window},
            {"corrections", updates_},
            {"first_correction_step",
             updates_ > 0 ? nlohmann::json(first_update_time_) : nlohmann::json(nullptr)},
            {"fast_until_step", fast_until_},
            {"block_steps", fast_steps_},
            {"window_block_steps", window_steps_}};
  }

 private:
  std::int64_t blocks(double lengths, double length) const {
    return std::max<std::int64_t>(8, std::llround(lengths * length / u_target_));
  }

  // The scale of this step and, once the window opened, its mean (what the labels scale by).
  void hand_on(World<T>& w) const {
    auto& handed = w.shared.template get<GravityScale>();
    handed.now = scale_;
    if (window_scale_steps_ > 0)
      handed.window_mean = window_scale_sum_ / double(window_scale_steps_);
  }

  void start_window() {
    in_window_ = true;
    window_start_scale_ = scale_;
    sum_u_ = sum_drag_ = sum_weight_ = window_sum_u_ = window_scale_sum_ = 0;
    in_block_ = window_samples_ = window_scale_steps_ = 0;
  }

  void sample(const World<T>& w, bool fast) {
    const body::RigidBody* lowest = nullptr;
    double drag = 0, weight = 0;
    for (std::size_t b = 0; b < w.bodies.size(); ++b) {
      const auto& body = w.bodies[b];
      if (body.motion() != body::Motion::free) continue;
      if (!lowest || body.pose().position.dot(down_) > lowest->pose().position.dot(down_))
        lowest = &body;
      drag -= w.hydro[b].force.dot(down_);
      weight += (body.density() - 1) * body.shape().volume() * g_ * scale_;
    }
    if (!lowest) return;
    const double speed = lowest->pose().velocity.dot(down_);
    sum_u_ += speed;
    sum_drag_ += drag, sum_weight_ += weight;
    if (!fast) window_sum_u_ += speed, ++window_samples_;
    if (++in_block_ < (fast ? fast_steps_ : window_steps_)) return;
    // Early: this block's mean speed. After: the window's mean so far, since the window's mean
    // Re is what is measured (a swinging pair's leader changes speed by 10 % from block to block).
    const double u = fast ? sum_u_ / double(in_block_) : window_sum_u_ / double(window_samples_);
    const double r = sum_drag_ / sum_weight_;
    sum_u_ = sum_drag_ = sum_weight_ = 0, in_block_ = 0;
    // Too early to read (still at rest, or rising): wait for the next block. The first
    // correction also waits for two blocks whose speeds agree within 10 %: the fluid force
    // holds the added mass's reaction, so drag / weight stays near 1 while a thin disk still
    // accelerates, and a correction then would overshoot.
    if (!(u > 0.2 * u_target_) || !(r > 0)) return;
    if (updates_ == 0 && fast) {
      const bool steady = last_mean_ > 0 && std::abs(u / last_mean_ - 1) < 0.1;
      last_mean_ = u;
      if (!steady) return;
    }
    scale_ *= std::clamp(r * std::pow(u_target_ / u, c_.gain), 0.5, 2.0);
    if (!fast && c_.window_band > 0)
      scale_ = std::clamp(scale_, window_start_scale_ * (1 - c_.window_band),
                          window_start_scale_ * (1 + c_.window_band));
    if (updates_++ == 0) first_update_time_ = w.time + 1;  // the step this one ends
  }

  ReynoldsControl c_;
  body::Vec3 down_;
  double g_, u_target_;
  std::int64_t fast_steps_, window_steps_, fast_until_;
  // Memory across steps (checkpointed).
  double scale_ = 1;
  double sum_u_ = 0, sum_drag_ = 0, sum_weight_ = 0;
  std::int64_t in_block_ = 0;
  int updates_ = 0;
  double first_update_time_ = 0;
  double lowest_scale_ = 1e300, highest_scale_ = 0;  // after the early fall
  bool in_window_ = false;
  double window_start_scale_ = 1;
  double window_sum_u_ = 0;  // the lowest body's speed summed since fast_until
  std::int64_t window_samples_ = 0;
  double last_mean_ = 0;         // the last block's speed, until the first correction
  double window_scale_sum_ = 0;  // the applied scale summed over the steps since fast_until
  std::int64_t window_scale_steps_ = 0;
};

}  // namespace

template <class T>
std::unique_ptr<Effect<T>> make_reynolds_control(const Scene& s) {
  const ReynoldsControl& c = s.reynolds_control;
  if (!(c.target > 0)) return nullptr;
  auto refuse = [](const std::string& why) {
    throw std::invalid_argument("scene.reynolds_control.target: " + why);
  };
  if (!(s.gravity.norm() > 0)) refuse("needs gravity: it reaches the target by scaling it");
  const BodySpec* lowest = nullptr;
  const body::Vec3 down = s.gravity.normalized();
  for (const auto& b : s.bodies)
    if (b.motion == body::Motion::free &&
        (!lowest || b.initial.position.dot(down) > lowest->initial.position.dot(down)))
      lowest = &b;
  if (!lowest) refuse("needs a free body to fall");
  for (const auto& b : s.bodies)
    if (b.motion == body::Motion::free && !(b.density > 1))
      refuse(
          fmt::format("body '{}' is not heavier than the fluid (density {}): the controller "
                      "scales the gravity of falling bodies",
                      b.name, b.density));
  const double length = c.length > 0 ? c.length : make_shape(*lowest)->equivalent_diameter();
  return std::make_unique<ReynoldsController<T>>(c, s.gravity, s.viscosity, length, s.steps);
}

template std::unique_ptr<Effect<float>> make_reynolds_control<float>(const Scene&);
template std::unique_ptr<Effect<double>> make_reynolds_control<double>(const Scene&);
template std::unique_ptr<Effect<lattice::Fp16s>> make_reynolds_control<lattice::Fp16s>(
    const Scene&);

}  // namespace settler::scene
