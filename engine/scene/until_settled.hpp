// Run until the labels are settled (issue 17): a run goes at least its `steps`, then on, a
// check at a time, until its phase-diagram labels are settled (no provisional decision) and
// unchanged since the previous check, or until `cap` times its steps. The labels are checked
// every `check_every` of the steps, from one check before `steps` on, so a run settled by then
// ends exactly where a fixed-length run would. Scene documents default to off (cap 0: exactly
// `steps`); the two-disk builder and sweeps to a cap of 2.5.
//
// Early ends (issue 16): with `least` below 1 the checks start one check before least x steps,
// and a run may end before its `steps` once two successive checks agree on settled labels whose
// confidence (the smaller of the pattern's and the contact regime's) is at least `confidence`
// at both. Past `steps` the rule is the one above, whatever the confidence. Default least = 1:
// no early ends.
#pragma once

#include <cstdint>

#include "common/param_table.hpp"

namespace settler::scene {

struct UntilSettled {
  double cap = 0;            // the longest run, in multiples of `steps`; <= 1: exactly `steps`
  double check_every = 0.1;  // share of `steps` between two checks of the labels
  double least = 1;          // the shortest run, in multiples of `steps` (< 1: early ends)
  double confidence = 0.6;   // the least label confidence that lets a run end before `steps`
  bool on() const { return cap > 1; }
};

// The two-disk builder's and sweeps' default.
inline constexpr UntilSettled kDefaultUntilSettled{2.5, 0.1, 1, 0.6};

// The keys "cap", "check_every", "least", "confidence": one table for scene documents and
// sweeps.
const params::Section<UntilSettled>& until_settled_table();

// The steps between two checks, the first check, and the most steps a run may take.
std::int64_t check_interval(const UntilSettled& u, std::int64_t steps);
std::int64_t step_cap(const UntilSettled& u, std::int64_t steps);
// The fewest steps a run may take: least x steps (at least one check), `steps` when off.
std::int64_t least_steps(const UntilSettled& u, std::int64_t steps);

}  // namespace settler::scene
