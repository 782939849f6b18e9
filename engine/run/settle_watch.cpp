// Checks of the labels while a run goes on (see settle_watch.hpp).
#include "run/settle_watch.hpp"

#include "run/classify_run.hpp"

namespace settler::run {

using nlohmann::json;

namespace {

// The checks lie on a grid through `steps` itself, so a run settled by then ends exactly there;
// the first one falls one check before the least steps.
std::int64_t first_check(std::int64_t steps, std::int64_t least, std::int64_t every) {
  const std::int64_t before = (steps - least) / every;  // grid points in [least, steps)
  return std::max<std::int64_t>(every, steps - (before + 1) * every);
}

}  // namespace

SettleWatch::SettleWatch(const scene::Scene& s, std::int64_t steps, Labeller labeller)
    : labeller_(std::move(labeller)),
      steps_(steps),
      least_(steps),
      every_(scene::check_interval(s.until_settled, steps)),
      first_(first_check(steps, steps, every_)),
      cap_(steps),
      confidence_(s.until_settled.confidence) {
  if (!s.until_settled.on()) {
    off_why_ = "off (cap <= 1)";
  } else if (const auto why = not_classifiable(s)) {
    off_why_ = "not applicable: " + *why;
  } else {
    cap_ = scene::step_cap(s.until_settled, steps);
    least_ = scene::least_steps(s.until_settled, steps);
    first_ = first_check(steps, least_, every_);
  }
  // The labels' decisions do not depend on the forces' scale, so the weight's scale (which the
  // controller's window sets only at the end) is left at 1 here.
  if (!labeller_) labeller_ = [&s](const io::Trajectory& t) { return classify_trajectory(s, t); };
}

bool SettleWatch::due(std::int64_t k) const {
  return off_why_.empty() && k >= first_ && (k - first_) % every_ == 0;
}

SettleWatch::Check SettleWatch::check(std::int64_t k, const io::Trajectory& t) const {
  const json c = labeller_(t);
  auto text = [](const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
  double confidence = 0;  // the smaller of the two labels' (none given: no early end)
  if (const auto it = c.find("confidence"); it != c.end() && it->is_object() && !it->empty()) {
    confidence = 1;
    for (const auto& [key, v] : it->items())
      confidence = std::min(confidence, v.is_number() ? v.get<double>() : 0.0);
  }
  return {k, text(c["pattern"]), text(c["contact_regime"]), c.value("settled", false), confidence};
}

bool SettleWatch::settled_at(std::int64_t k, const io::Trajectory& t) {
  if (!due(k)) return false;
  checks_.push_back(check(k, t));
  return ends_at_last_check();
}

bool SettleWatch::ends_at_last_check() {
  const std::int64_t k = checks_.empty() ? 0 : checks_.back().step;
  if (k < least_ || checks_.size() < 2) return false;
  const auto &now = checks_.back(), &before = checks_[checks_.size() - 2];
  ended_settled_ = now.settled && before.settled && now.pattern == before.pattern &&
                   now.contact_regime == before.contact_regime;
  if (k < steps_)  // an early end also needs confident labels
    ended_settled_ =
        ended_settled_ && now.confidence >= confidence_ && before.confidence >= confidence_;
  if (ended_settled_) ended_at_ = k;
  return ended_settled_;
}

bool SettleWatch::replay(const io::Trajectory& t, std::int64_t done) {
  checks_.clear();
  for (std::int64_t k = first_; off_why_.empty() && k <= done; k += every_) {
    io::Trajectory then = t;
    then.truncate_after(k);
    checks_.push_back(check(k, then));
  }
  // A run stopped at a check step drained before that check's end test: apply it now.
  ended_settled_ = false;
  return !checks_.empty() && checks_.back().step == done && ends_at_last_check();
}

json SettleWatch::report(std::int64_t done, RunStatus status) const {
  std::string ended_by = status != RunStatus::done              ? name_of(status)
                         : ended_settled_ && ended_at_ < steps_ ? "settled early"
                         : ended_settled_                       ? "settled"
                         : off_why_.empty()                     ? "cap"
                                                                : "steps";
  json checks = json::array();
  for (const auto& c : checks_)
    checks.push_back({{"step", c.step},
                      {"pattern", c.pattern},
                      {"contact_regime", c.contact_regime},
                      {"settled", c.settled},
                      {"confidence", c.confidence}});
  json r = {{"ended_by", ended_by},        {"steps", done},
            {"least_steps", least_},       {"steps_requested", steps_},
            {"cap_steps", cap_},           {"early_end_confidence", confidence_},
            {"check_every_steps", every_}, {"checks", checks}};
  if (!off_why_.empty()) r["watch"] = off_why_;
  return r;
}

}  // namespace settler::run
