// Adaptive refinement of a phase diagram: new (I*, Re) points where the diagram is least known,
// so a night's budget sharpens its boundaries instead of running a finer grid everywhere.
//
// Each panel is refined on its own labels (a point with a contact regime but no pattern still
// bounds the contact panel). Candidates are the geometric means (both axes are logarithmic in
// Figure 20) of neighbouring points, adjacent values on the I* or the Re axis at the same
// theta0 and d2, whose labels differ. They are ranked by how uncertain the boundary is there:
// per panel, a logistic model per label (one against the rest, in log I* and log Re, L2
// regularised, each point weighted by its label's confidence) gives the probabilities of the
// two labels at the candidate; the uncertainty is 1 - |2q - 1| with q = p_a / (p_a + p_b), 1
// where the two are even. (Uncertainty sampling, as active-learning studies of phase diagrams
// use it.)
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "result_row.hpp"

namespace settler::orchestrator {

struct Proposal {
  double istar = 0, re = 0, theta0 = 0, d2 = 0;
  double uncertainty = 0;  // in [0, 1]: 1 where the fitted boundary passes
  std::string why;         // the neighbours, what differs, and the fitted probability
};

// results: Store::results() rows (istar, re, theta0, d2, status, pattern, contact_regime,
// pattern_confidence, contact_confidence). Unfinished results take no part, unclassified
// labels none in their panel; points already present are not proposed. Most uncertain first.
std::vector<Proposal> propose_refinement(const std::vector<ResultRow>& results);

// A sweep document (schema/sweep.schema.json) that queues the proposals, with the fidelity and
// run settings of the campaign's own sweep.
nlohmann::json refinement_sweep(const std::vector<Proposal>& p, const nlohmann::json& base,
                                const std::string& name);

}  // namespace settler::orchestrator
