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
        u_target_(c.target * nu / length),
        fast_steps_(blocks(c.block, length)),
        window_steps_(c.window_block > 0 ? blocks(c.window_block, length) : 0),
        fast_until_(std::llround(c.fast_until * double(steps))) {}

  std::string name() const override { return "reynolds_control"; }
  unsigned stages() const override { return kGeometry; }

  void run(Stage, World<T>& w) override {
    const bool fast = w.time < double(fast_until_);
    if (fast || window_steps_ > 0) sample(w, fast);
    if (!fast) {
      lowest_scale_ = std::min(lowest_scale_, scale_);
      highest_scale_ = std::max(highest_scale_, scale_);
    }
    w.gravity_scale = scale_;
  }

  void save(State& s) const override {
    s["memory"] = {scale_,
                   double(started_),
                   last_mean_,
                   sum_,
                   double(in_block_),
                   double(used_),
                   double(updates_),
                   first_update_time_,
                   lowest_scale_,
                   highest_scale_,
                   double(in_window_)};
  }
  void restore(const State& s) override {
    const auto& m = s.at("memory");
    if (m.size() != 11)
      throw std::runtime_error("checkpoint: reynolds_control's memory is malformed");
    scale_ = m[0], started_ = m[1] != 0, last_mean_ = m[2], sum_ = m[3];
    in_block_ = std::int64_t(m[4]), used_ = std::int64_t(m[5]), updates_ = int(m[6]);
    first_update_time_ = m[7], lowest_scale_ = m[8], highest_scale_ = m[9];
    in_window_ = m[10] != 0;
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

  void sample(const World<T>& w, bool fast) {
    if (!fast && !in_window_) {  // the first step after the early fall: a fresh block
      in_window_ = true;
      sum_ = 0, in_block_ = 0, used_ = 0;
    }
    const body::RigidBody* lowest = nullptr;
    for (const auto& b : w.bodies)
      if (b.motion() == body::Motion::free &&
          (!lowest || b.pose().position.dot(down_) > lowest->pose().position.dot(down_)))
        lowest = &b;
    if (!lowest) return;
    const std::int64_t block = fast ? fast_steps_ : window_steps_;
    if (++in_block_ > (fast ? block / 2 : 0)) {
      sum_ += lowest->pose().velocity.dot(down_);
      ++used_;
    }
    if (in_block_ < block) return;
    const double mean = sum_ / double(std::max<std::int64_t>(1, used_));
    sum_ = 0, in_block_ = 0, used_ = 0;
    if (!started_) {
      started_ = last_mean_ > 0 && mean > 0 && std::abs(mean / last_mean_ - 1) < 0.1;
      last_mean_ = mean;
      if (!started_) return;
    }
    if (!(mean > 0)) return;  // rising or at rest: nothing a scale of gravity can read
    scale_ *= std::clamp(std::pow(u_target_ / mean, c_.gain), 0.5, 2.0);
    if (updates_++ == 0) first_update_time_ = w.time;
  }

  ReynoldsControl c_;
  body::Vec3 down_;
  double u_target_;
  std::int64_t fast_steps_, window_steps_, fast_until_;
  // Memory across steps (checkpointed).
  double scale_ = 1;
  bool started_ = false;
  double last_mean_ = 0, sum_ = 0;
  std::int64_t in_block_ = 0, used_ = 0;
  int updates_ = 0;
  double first_update_time_ = 0;
  double lowest_scale_ = 1e300, highest_scale_ = 0;  // after the early fall
  bool in_window_ = false;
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
