// Agreement with the paper as a number the service computes (issue 17): each entry of the
// paper's diagram (schema/reference/paper-diagram.json, compiled in) against the finished jobs
// that match it.
//   point: the same Table 1 I* (within 1 %), theta0 in the entry's range, the measured Re
//          within 10 % of the entry's;
//   range: the same I* and theta0 rule, the measured Re inside [re_from, re_to].
// A label agrees when it is in the entry's allowed set; an entry with an empty set does not
// compare that label. `unclassified` is compared and disagrees (the service gave no label);
// labels of confidence below 0.5 count and are also totalled apart. Jobs that did not finish
// (status other than done) or have no measured Re are not compared; those that ended without a
// result (diverged, failed, cancelled) are listed under the entry their target Re falls in
// (`not_finished`), so an entry whose runs all diverged reads as such. A job may match several
// entries (a point inside a range): each pair is counted. A job key that occurs in several rows
// (run again, or exported twice) counts once, by its last row in the order given.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/classifier.hpp"
#include "result_row.hpp"

namespace settler::orchestrator {

const char* paper_reference_text();  // the file as compiled in
nlohmann::json paper_reference();    // parsed

struct CompareOptions {
  double point_tolerance = 0.10;                     // |Re / Re_entry - 1| for a point
  double istar_tolerance = 0.01;                     // relative, to tell a Table 1 I*
  double low_confidence = analysis::kLowConfidence;  // below: counted, and totalled apart
};

// results: rows as Store::results() or `settler export --format json` give them.
nlohmann::json compare_with_reference(const nlohmann::json& reference,
                                      const std::vector<ResultRow>& results,
                                      const CompareOptions& options = {});
// matched_only: leave out the entries no job matches, finished or not (counted in one line
// instead).
std::string comparison_text(const nlohmann::json& comparison, bool matched_only = false);

// Result rows from an export: a JSON file (settler export --format json), a CSV file (settler
// export), or a folder: every *.json export in it (other JSON documents, such as benchmark
// figures, left out), else every *.csv. Throws std::runtime_error naming the file (and the
// field, for a row that is not a result row).
std::vector<ResultRow> results_from_export(const std::filesystem::path& path);

}  // namespace settler::orchestrator
