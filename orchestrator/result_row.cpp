// The results row's JSON form (see result_row.hpp).
#include "result_row.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "common/field_error.hpp"

namespace settler::orchestrator {

using nlohmann::json;

namespace {

template <class T>
json or_null(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

// A member of j that may be absent or null; refused when it is there with another kind.
template <class T>
std::optional<T> optional_field(const json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  try {
    if constexpr (std::is_same_v<T, bool>) {
      if (!it->is_boolean()) throw std::invalid_argument("");
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!it->is_string()) throw std::invalid_argument("");
    } else {
      if (!it->is_number()) throw std::invalid_argument("");
    }
    return it->get<T>();
  } catch (const std::exception&) {
    throw FieldError(where + "." + key, fmt::format("{} is not of the row's kind", it->dump()));
  }
}

template <class T>
T required_field(const json& j, const char* key, const std::string& where) {
  if (auto v = optional_field<T>(j, key, where)) return *v;
  throw FieldError(where + "." + key, "missing: a result row has it");
}

ResolutionCheck resolution_from_json(const json& j, const std::string& where) {
  ResolutionCheck c;
  c.state = enum_from_name<ResolutionCheck::State>(required_field<std::string>(j, "state", where),
                                                   where + ".state");
  c.pattern = optional_field<bool>(j, "pattern", where);
  c.contact_regime = optional_field<bool>(j, "contact_regime", where);
  const json deq = j.value("deq", json::array()), jobs = j.value("jobs", json::array());
  const auto pair_of = [&](const json& v, bool integers) {
    return v.is_array() && v.size() == 2 && std::all_of(v.begin(), v.end(), [&](const json& x) {
             return integers ? x.is_number_integer() : x.is_number();
           });
  };
  if (!pair_of(deq, false)) throw FieldError(where + ".deq", "a pair of numbers (coarse, fine)");
  if (!pair_of(jobs, true)) throw FieldError(where + ".jobs", "a pair of job ids (coarse, fine)");
  c.deq = {deq[0].get<double>(), deq[1].get<double>()};
  c.jobs = {jobs[0].get<std::int64_t>(), jobs[1].get<std::int64_t>()};
  return c;
}

}  // namespace

// A job's params (its identity) give the coarsest level's d_eq and, for a refined job,
// refine_levels 2: the disks are then on the level of twice that d_eq.
std::optional<double> ResultRow::deq() const {
  if (const auto d = lattice_deqs(params)) return d->at_bodies;
  return deq_column;
}

std::optional<double> ResultRow::coarse_deq() const {
  if (const auto d = lattice_deqs(params)) return d->coarse;
  return coarse_deq_column;
}

std::optional<LatticeDeqs> lattice_deqs(const json& params) {
  if (!params.is_object() || !params.contains("deq") || !params["deq"].is_number())
    return std::nullopt;
  const double deq = params["deq"].get<double>();
  const bool refined = params.contains("refine_levels") && params["refine_levels"].is_number() &&
                       params["refine_levels"].get<double>() >= 2;
  if (!refined) return LatticeDeqs{deq, std::nullopt};
  return LatticeDeqs{2 * deq, deq};
}

json to_json(const ResolutionCheck& c) {
  return {{"state", name_of(c.state)},
          {"pattern", or_null(c.pattern)},
          {"contact_regime", or_null(c.contact_regime)},
          {"deq", {c.deq[0], c.deq[1]}},
          {"jobs", {c.jobs[0], c.jobs[1]}}};
}

json to_json(const ResultRow& r) {
  json j = {{"job", r.job},
            {"key", r.key},
            {"params", r.params},
            {"istar", r.istar},
            {"re", r.re},
            {"theta0", r.theta0},
            {"d2", r.d2},
            {"status", name_of(r.status)},
            {"re_measured", or_null(r.re_measured)},
            {"pattern", analysis::to_json(r.pattern)},
            {"contact_regime", analysis::to_json(r.contact_regime)},
            {"pattern_confidence", or_null(r.pattern_confidence)},
            {"contact_confidence", or_null(r.contact_confidence)},
            {"steps", or_null(r.steps)},
            {"seconds", or_null(r.seconds)},
            {"re_on_target", or_null(r.re_on_target)},
            {"commit", or_null(r.commit)},
            {"rebuildable", or_null(r.rebuildable)},
            {"scene_hash", or_null(r.scene_hash)},
            {"classifier_version", r.classifier_version}};
  if (r.resolution) j["resolution"] = to_json(*r.resolution);
  return j;
}

json to_json(const std::vector<ResultRow>& rows) {
  json out = json::array();
  for (const auto& r : rows) out.push_back(to_json(r));
  return out;
}

bool looks_like_result_row(const json& j) {
  return j.is_object() && j.contains("status") && (j.contains("istar") || j.contains("key"));
}

ResultRow result_row_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) throw FieldError(where, "a result row is an object");
  ResultRow r;
  r.job = optional_field<std::int64_t>(j, "job", where).value_or(0);
  r.key = optional_field<std::string>(j, "key", where).value_or("");
  if (j.contains("params") && j["params"].is_object()) r.params = j["params"];
  // An export of another builder may leave a point's coordinates out: 0, which matches nothing.
  r.istar = optional_field<double>(j, "istar", where).value_or(0);
  r.re = optional_field<double>(j, "re", where).value_or(0);
  r.theta0 = optional_field<double>(j, "theta0", where).value_or(60);
  r.d2 = optional_field<double>(j, "d2", where).value_or(0);
  r.status =
      enum_from_name<JobState>(required_field<std::string>(j, "status", where), where + ".status");
  r.re_measured = optional_field<double>(j, "re_measured", where);
  r.pattern = analysis::pattern_from_json(j.value("pattern", json()), where + ".pattern");
  r.contact_regime =
      analysis::contact_from_json(j.value("contact_regime", json()), where + ".contact_regime");
  r.pattern_confidence = optional_field<double>(j, "pattern_confidence", where);
  r.contact_confidence = optional_field<double>(j, "contact_confidence", where);
  r.steps = optional_field<std::int64_t>(j, "steps", where);
  r.seconds = optional_field<double>(j, "seconds", where);
  r.re_on_target = optional_field<bool>(j, "re_on_target", where);
  r.commit = optional_field<std::string>(j, "commit", where);
  r.rebuildable = optional_field<bool>(j, "rebuildable", where);
  r.scene_hash = optional_field<std::string>(j, "scene_hash", where);
  r.classifier_version =
      int(optional_field<std::int64_t>(j, "classifier_version", where).value_or(0));
  if (j.contains("resolution") && j["resolution"].is_object())
    r.resolution = resolution_from_json(j["resolution"], where + ".resolution");
  r.deq_column = optional_field<double>(j, "deq", where);
  r.coarse_deq_column = optional_field<double>(j, "coarse_deq", where);
  return r;
}

std::vector<ResultRow> result_rows_from_json(const json& rows, const std::string& where) {
  if (!rows.is_array()) throw FieldError(where, "results are an array of rows");
  std::vector<ResultRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.push_back(result_row_from_json(rows[i], fmt::format("{}[{}]", where, i)));
  return out;
}

}  // namespace settler::orchestrator
