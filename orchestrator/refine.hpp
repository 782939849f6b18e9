// Adaptive refinement of a phase diagram: new (I*, Re) points between neighbouring results
// whose pattern or contact regime differ, so a boundary sharpens without running a finer grid
// everywhere. Neighbours are adjacent values on the I* or the Re axis of the points already run
// (at the same theta0 and d2); the new point is their geometric mean (both axes are
// logarithmic in Figure 20).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace settler::orchestrator {

struct Proposal {
  double istar = 0, re = 0, theta0 = 0, d2 = 0;
  std::string why;  // the two neighbours and what differs
};

// results: Store::results() rows (istar, re, theta0, d2, pattern, contact_regime, status).
// Unclassified and diverged results take no part; points already present are not proposed.
std::vector<Proposal> propose_refinement(const nlohmann::json& results);

// A sweep document (schema/sweep.schema.json) that queues the proposals, with the fidelity and
// run settings of the campaign's own sweep.
nlohmann::json refinement_sweep(const std::vector<Proposal>& p, const nlohmann::json& base,
                                const std::string& name);

}  // namespace settler::orchestrator
