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
      }
      w.gravity_scale = scale_;
      return;
    }
    if (fast || window_steps_ > 0) sample(w, fast);  // forces: this step's fluid force is in
  }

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
                   window_start_scale_};
  }
  void restore(const State& s) override {
    const auto& m = s.at("memory");
    if (m.size() != 11)
      throw std::runtime_error("checkpoint: reynolds_control's memory is malformed");
    scale_ = m[0], sum_u_ = m[1], sum_drag_ = m[2], sum_weight_ = m[3];
    in_block_ = std::int64_t(m[4]), updates_ = int(m[5]), first_update_time_ = m[6];
    lowest_scale_ = m[7], highest_scale_ = m[8], in_window_ = m[9] != 0;
    window_start_scale_ = m[10];
  }

  nlohmann::json report() const override {
    nlohmann::json window = nullptr;
    if (highest_scale_ > 0) window = {{"lowest", lowest_scale_}, {"highest", highest_scale_}};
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

  void start_window() {
    in_window_ = true;
    window_start_scale_ = scale_;
    sum_u_ = sum_drag_ = sum_weight_ = 0, in_block_ = 0;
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
    sum_u_ += lowest->pose().velocity.dot(down_);
    sum_drag_ += drag, sum_weight_ += weight;
    if (++in_block_ < (fast ? fast_steps_ : window_steps_)) return;
    const double u = sum_u_ / double(in_block_), r = sum_drag_ / sum_weight_;
    sum_u_ = sum_drag_ = sum_weight_ = 0, in_block_ = 0;
    // Too early to read (still at rest, or rising): wait for the next block.
    if (!(u > 0.2 * u_target_) || !(r > 0)) return;
    scale_ *= std::clamp(r * std::pow(u_target_ / u, c_.gain), 0.5, 2.0);
    if (!fast && c_.window_band > 0)
      scale_ = std::clamp(scale_, window_start_scale_ * (1 - c_.window_band),
                          window_start_scale_ * (1 + c_.window_band));
    if (updates_++ == 0) first_update_time_ = w.time;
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
  const double length =
      c.length > 0 ? c.length : std::cbrt(6 / std::numbers::pi * make_shape(*lowest)->volume());
  return std::make_unique<ReynoldsController<T>>(c, s.gravity, s.viscosity, length, s.steps);
}

template std::unique_ptr<Effect<float>> make_reynolds_control<float>(const Scene&);
template std::unique_ptr<Effect<double>> make_reynolds_control<double>(const Scene&);

}  // namespace settler::scene
