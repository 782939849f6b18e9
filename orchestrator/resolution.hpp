// The resolution check (issue 17): a point run at two fidelities (a sweep's `verify`) is
// "resolution-stable" where the two labels agree. Two jobs are the same point when their
// parameters are equal but for the fidelity (d_eq, u_ref, precision, collision, interpolation,
// steps, trajectory_every); the coarsest is the point's label, the finest its check.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "store.hpp"

namespace settler::orchestrator {

// Sets `resolution` of every result row whose point was run (or queued) at more than one d_eq:
//   {"state": "stable" | "unstable" | "pending" | "not_comparable",
//    "pattern": true | false | null, "contact_regime": true | false | null  (agree; null:
//      a label missing on either side), "deq": [coarse, fine], "jobs": [coarse id, fine id]}
// stable: every panel labelled on both sides agrees; unstable: one disagrees; pending: the
// other job has no result yet; not_comparable: it did not finish, or neither panel is labelled
// on both sides. jobs: the campaign's jobs (for the ones without a result).
void add_resolution_checks(std::vector<ResultRow>& rows, const std::vector<JobRow>& jobs);

}  // namespace settler::orchestrator
