// The phase-diagram label of a run: one of Table C1's ten falling patterns and one of
// Figure 20b's four contact regimes, from the features (features.hpp).
//
// Four decisions are made, each with a value, a confidence in [0.5, 1] (0.5 at its threshold,
// 1 at a factor of 3 or more from it) and the reason in words; a decision the run is too
// short to be sure of (not settled, a slow drift, a contact still lasting, disks still closing
// in) is a provisional best guess below 0.5:
//   dynamics     steady | periodic | chaotic | tumbling
//   motion       planar | 3d                 (Figure 20a's regimes I and II)
//   contact      enduring | multiple | single | none
//   orientation  vertical | horizontal | mixed  (of the disks' axes; mixed: one of each)
// The pattern is the Table C1 row the decisions are nearest to (docs/CLASSIFIER.md): matched
// exactly, its confidence is the weakest decision's; otherwise below 0.5, with the decisions
// it overturns named. Only a run too short to tell (or one that did not finish) is
// unclassified (kUnclassified). The contact regime stands on its own decision. `settled`: no
// decision is provisional (what `settle` in a scene waits for).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/features.hpp"
#include "analysis/labels.hpp"

namespace settler::analysis {

// The classifier's version, stored with every label: raise it with any change that can move a
// label (a threshold, a decision, a row of Table C1), so that `settler reclassify` relabels the
// runs labelled before. 0 is a label stored before versions were recorded.
//   1  the first recorded
//   2  the swing judged on the sign-continuous axis: theta no longer jumps by 180 deg where a
//      disk's axis passes the horizontal (issue 40)
inline constexpr int kClassifierVersion = 2;

// A label below this confidence is a provisional guess or the nearest row only: comparisons
// total it apart, the diagram draws it faded.
inline constexpr double kLowConfidence = 0.5;

struct Decision {
  std::string value;  // kUnclassified when it cannot be made
  double confidence = 0;
  std::string why;
  bool provisional = false;  // a best guess of a run too short to be sure (confidence < 0.5)
};

struct Classification {
  Pattern pattern;  // Table C1's row, or not decided
  std::string pattern_name;
  ContactLabel contact_regime;  // or not decided
  double pattern_confidence = 0, contact_confidence = 0;
  std::string reason;    // why unclassified, unsure or not exact (empty for a settled exact match)
  bool settled = false;  // every decision made and none provisional
  std::vector<std::string> disagreeing;  // decisions the nearest row overturns
  Decision dynamics, motion, contact, orientation;
};

Classification classify(const Features& f, const Thresholds& t = {});

// Table C1's row for a pattern number (1..10): its description.
std::string pattern_description(int pattern);

// {"pattern": 1..10 or kUnclassified, "pattern_name", "contact_regime", "confidence",
//  "reason", "decisions", "classifier_version"} (what result.json and `settler classify` hold,
//  beside the features).
nlohmann::json to_json(const Classification& c);

}  // namespace settler::analysis
