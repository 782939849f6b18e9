// Run until settled: the setting (see until_settled.hpp).
#include "scene/until_settled.hpp"

#include <algorithm>
#include <cmath>

namespace settler::scene {

const params::Section<UntilSettled>& until_settled_table() {
  static const params::Section<UntilSettled> t = [] {
    params::Section<UntilSettled> s(
        "Run on past `steps` until the phase-diagram labels are settled and unchanged between "
        "two checks, or until cap x steps (docs/SCENES.md); result.json says which ended it.");
    s.number("cap", &UntilSettled::cap, params::Range::between(0, 100),
             "the longest run in multiples of steps; 0 or 1: exactly steps")
        .number("check_every", &UntilSettled::check_every, params::Range::between(0.01, 1),
                "share of steps between two checks of the labels")
        .number("least", &UntilSettled::least, params::Range::between(0.2, 1),
                "the shortest run in multiples of steps: below 1, a run whose labels are "
                "settled with the confidence below may end before steps")
        .number("confidence", &UntilSettled::confidence, params::Range::between(0, 1),
                "the least confidence of both labels, at two successive checks, for an end "
                "before steps");
    return s;
  }();
  return t;
}

std::int64_t check_interval(const UntilSettled& u, std::int64_t steps) {
  return std::max<std::int64_t>(1, std::llround(u.check_every * double(steps)));
}

std::int64_t least_steps(const UntilSettled& u, std::int64_t steps) {
  if (!u.on() || u.least >= 1) return steps;
  // At least two checks' worth (never more than steps itself).
  const std::int64_t floor = std::min(2 * check_interval(u, steps), steps);
  return std::clamp<std::int64_t>(std::llround(u.least * double(steps)), floor, steps);
}

std::int64_t step_cap(const UntilSettled& u, std::int64_t steps) {
  return u.on() ? std::max(steps, std::int64_t(std::llround(u.cap * double(steps)))) : steps;
}

}  // namespace settler::scene
