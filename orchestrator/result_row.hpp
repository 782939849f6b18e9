// One finished job as the results table holds it: what `settler export`, the API, `--compare`,
// the refinement and the report read. Typed, with its one JSON form (to_json and
// result_row_from_json), so a field is named in this file and its .cpp alone and a label is
// an analysis::Pattern or ContactLabel, never a string compared by hand.
//
// The JSON form is the export's row (schema: docs/ORCHESTRATOR.md "results"); rows exported
// before a field existed read with it absent (null), so every committed export still reads.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/labels.hpp"
#include "job_state.hpp"

namespace settler::orchestrator {

// The resolution check of a point run at two d_eq (resolution.hpp).
struct ResolutionCheck {
  enum class State { stable, unstable, pending, not_comparable };
  State state = State::pending;
  std::optional<bool> pattern, contact_regime;  // the two agree; null: a label missing
  std::array<double, 2> deq{};                  // coarse, fine
  std::array<std::int64_t, 2> jobs{};
};
inline const EnumNames<ResolutionCheck::State>& enum_names(ResolutionCheck::State) {
  using S = ResolutionCheck::State;
  static const EnumNames<S> t{{S::stable, "stable"},
                              {S::unstable, "unstable"},
                              {S::pending, "pending"},
                              {S::not_comparable, "not_comparable"}};
  return t;
}

struct ResultRow {
  std::int64_t job = 0;
  std::string key;
  nlohmann::json params = nlohmann::json::object();  // the job's identity (TwoDiskParameters)
  double istar = 0, re = 0, theta0 = 60, d2 = 0;     // re: the target; 0: not given
  JobState status = JobState::done;
  std::optional<double> re_measured;
  analysis::Pattern pattern;
  analysis::ContactLabel contact_regime;
  std::optional<double> pattern_confidence, contact_confidence;
  std::optional<std::int64_t> steps;
  std::optional<double> seconds;
  std::optional<bool> re_on_target;   // null: a result from before runs said so
  std::optional<std::string> commit;  // the code behind the row (null: from before)
  std::optional<bool> rebuildable;    // built from a clean tree of a known commit
  std::optional<std::string> scene_hash;
  int classifier_version = 0;  // 0: labelled before versions were recorded
  std::optional<ResolutionCheck> resolution;
  // d_eq from the params, or from a CSV export's own column (CSV rows carry no params).
  std::optional<double> deq_column, coarse_deq_column;

  std::optional<double> deq() const;  // at the bodies
  // A refined run's coarse level's d_eq (fidelity.refinement); none for a uniform lattice.
  std::optional<double> coarse_deq() const;
  bool finished() const { return status == JobState::done; }
};

// The d_eq at the disks and, for a refined job, the coarse level's beside it, from a job's params
// (its identity: deq, the coarsest level's, and refine_levels); none without a deq.
struct LatticeDeqs {
  double at_bodies;
  std::optional<double> coarse;
};
std::optional<LatticeDeqs> lattice_deqs(const nlohmann::json& params);

nlohmann::json to_json(const ResolutionCheck& c);
nlohmann::json to_json(const ResultRow& r);
nlohmann::json to_json(const std::vector<ResultRow>& rows);

// A row as written by to_json, or by an older export. Refuses (FieldError naming the field, as
// "results[3].pattern") a row without a status, or with a value of the wrong kind.
ResultRow result_row_from_json(const nlohmann::json& j, const std::string& where = "row");
std::vector<ResultRow> result_rows_from_json(const nlohmann::json& rows,
                                             const std::string& where = "results");
// Whether a JSON object is shaped as a result row at all (a folder of exports also holds
// benchmark files, whose rows are not).
bool looks_like_result_row(const nlohmann::json& j);

}  // namespace settler::orchestrator
