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
                "share of steps between two checks of the labels");
    return s;
  }();
  return t;
}

std::int64_t check_interval(const UntilSettled& u, std::int64_t steps) {
  return std::max<std::int64_t>(1, std::llround(u.check_every * double(steps)));
}

std::int64_t step_cap(const UntilSettled& u, std::int64_t steps) {
  return u.on() ? std::max(steps, std::int64_t(std::llround(u.cap * double(steps)))) : steps;
}

}  // namespace settler::scene
