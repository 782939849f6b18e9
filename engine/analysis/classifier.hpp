// The phase-diagram label of a run: one of Table C1's ten falling patterns and one of
// Figure 20b's four contact regimes, from the features (features.hpp).
//
// Four decisions are made, each with a value, a confidence in [0.5, 1] (0.5 at its threshold,
// 1 at a factor of 3 or more from it) and the reason in words:
//   dynamics     steady | periodic | chaotic | tumbling
//   motion       planar | 3d                 (Figure 20a's regimes I and II)
//   contact      enduring | multiple | single | none
//   orientation  vertical | horizontal | mixed  (of the disks' axes; mixed: one of each)
// A pattern is the Table C1 row that all four match; when a decision cannot be made (too short,
// not settled, still closing in) or no row matches, the label is "unclassified" with the reason.
// A label is never guessed. The contact regime stands on its own decision.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/features.hpp"

namespace settler::analysis {

struct Decision {
  std::string value;  // "unclassified" when it cannot be made
  double confidence = 0;
  std::string why;
};

struct Classification {
  int pattern = 0;  // 1..10, 0: unclassified
  std::string pattern_name;
  std::string contact_regime;  // enduring | multiple | single | none | unclassified
  double pattern_confidence = 0, contact_confidence = 0;
  std::string reason;  // why unclassified (empty when both labels are made)
  Decision dynamics, motion, contact, orientation;
};

Classification classify(const Features& f, const Thresholds& t = {});

// Table C1's row for a pattern number (1..10): its description.
std::string pattern_description(int pattern);

// {"pattern": 1..10 or "unclassified", "pattern_name", "contact_regime", "confidence",
//  "reason", "decisions"} (what result.json and `settler classify` hold, beside the features).
nlohmann::json to_json(const Classification& c);

}  // namespace settler::analysis
