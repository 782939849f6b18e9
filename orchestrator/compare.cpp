// Scoring results against the paper's diagram (see compare.hpp).
#include "compare.hpp"
#include "analysis/classifier.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "job_state.hpp"

namespace settler::orchestrator {

using nlohmann::json;
namespace fs = std::filesystem;

json paper_reference() {
  return json::parse(paper_reference_text());
}

namespace {

bool allowed(const json& set, const json& label) {
  for (const auto& a : set)
    if (a == label) return true;
  return false;
}

// The entry's allowed set as text: "{1}", "{single, none}".
std::string set_text(const json& set) {
  std::string out;
  for (const auto& a : set)
    out += (out.empty() ? "" : ", ") + (a.is_string() ? a.get<std::string>() : a.dump());
  return "{" + out + "}";
}

struct Tally {
  int agree = 0, compared = 0, low_agree = 0, low_compared = 0;
  void add(bool agrees, bool low) {
    ++compared, agree += agrees;
    if (low) ++low_compared, low_agree += agrees;
  }
  json to_json() const {
    return {{"agree", agree},
            {"compared", compared},
            {"low_confidence", {{"agree", low_agree}, {"compared", low_compared}}}};
  }
};

// The resolution a comparison groups a row by: d_eq at the bodies, and a refined run's coarse
// level beside it ("32/16").
std::string deq_of(const ResultRow& row) {
  const auto d = row.deq(), c = row.coarse_deq();
  if (!d) return "unknown";
  return c ? fmt::format("{:g}/{:g}", *d, *c) : fmt::format("{:g}", *d);
}

// How a row's pair was released, from its identity: "exact" (no perturbation: the paper's
// protocol) or the seeded tilt and offset (the robustness check); and its lattice velocity
// u_ref, whose Mach number decides the Fig 12 pair's swing (docs/VALIDATION.md). Null where an
// export carries no params (CSV rows). Issue 35: the diagram says which release a label rests on.
json release_of(const ResultRow& r) {
  if (!r.params.is_object() || !r.params.contains("deq")) return nullptr;
  const json p = r.params.value("perturbation", json::object());
  const double tilt = p.value("tilt", 0.0), offset = p.value("offset", 0.0);
  if (tilt == 0 && offset == 0) return "exact";
  std::string out;
  if (tilt != 0) out = fmt::format("tilt {:g} deg", tilt);
  if (offset != 0) out += fmt::format("{}offset {:g} d_eq", out.empty() ? "" : ", ", offset);
  return out;
}
json u_ref_of(const ResultRow& r) {
  return r.params.is_object() && r.params.contains("u_ref") ? r.params["u_ref"] : json(nullptr);
}

// A row's job and key as the comparison names them (null: an export without them).
json row_job(const ResultRow& r) {
  return r.job > 0 ? json(r.job) : json(nullptr);
}
json row_key(const ResultRow& r) {
  return r.key.empty() ? json(nullptr) : json(r.key);
}

// A job key (the same scene and fidelity) run more than once, in one store or in several
// exports, counts once: its last row, so a point rerun after a fix is scored on the rerun.
std::vector<ResultRow> last_row_of_each_key(const std::vector<ResultRow>& all_results,
                                            int& superseded) {
  std::map<std::string, std::size_t> last_of_key;
  for (std::size_t i = 0; i < all_results.size(); ++i)
    if (!all_results[i].key.empty()) last_of_key[all_results[i].key] = i;
  std::vector<ResultRow> results;
  for (std::size_t i = 0; i < all_results.size(); ++i) {
    const ResultRow& r = all_results[i];
    if (!r.key.empty() && last_of_key[r.key] != i) {
      ++superseded;
      continue;
    }
    results.push_back(r);
  }
  return results;
}

// The agreement so far: in total and per d_eq.
struct Score {
  Tally patterns, contacts;
  std::map<std::string, std::pair<Tally, Tally>> by_deq;
};

// A finished row inside the entry: its labels, confidences and whether each agrees (counted).
json scored_match(const json& e, const ResultRow& r, double re, const CompareOptions& o,
                  Score& score) {
  const json pattern = analysis::to_json(r.pattern);
  const json regime = analysis::to_json(r.contact_regime);
  const double pc = r.pattern_confidence.value_or(0), cc = r.contact_confidence.value_or(0);
  json m = {{"job", row_job(r)},
            {"key", row_key(r)},
            {"deq", deq_of(r)},
            {"release", release_of(r)},
            {"u_ref", u_ref_of(r)},
            {"re_measured", re},
            {"re_on_target", r.re_on_target ? json(*r.re_on_target) : json(nullptr)},
            {"pattern", pattern},
            {"contact_regime", regime},
            {"pattern_confidence", pc},
            {"contact_confidence", cc},
            {"pattern_agrees", nullptr},
            {"contact_agrees", nullptr}};
  auto& per = score.by_deq[m["deq"].get<std::string>()];
  if (!e.at("patterns").empty()) {
    const bool ok = allowed(e["patterns"], pattern);
    m["pattern_agrees"] = ok;
    score.patterns.add(ok, pc < o.low_confidence);
    per.first.add(ok, pc < o.low_confidence);
  }
  if (!e.at("contact_regimes").empty()) {
    const bool ok = allowed(e["contact_regimes"], regime);
    m["contact_agrees"] = ok;
    score.contacts.add(ok, cc < o.low_confidence);
    per.second.add(ok, cc < o.low_confidence);
  }
  return m;
}

// One reference entry against the rows: the finished ones inside it, scored, and the
// unfinished ones (diverged, failed, cancelled) whose target lies inside it.
json compare_entry(const json& e, const std::vector<ResultRow>& results, const CompareOptions& o,
                   Score& score) {
  const double istar = e.at("istar");
  const auto theta = e.at("theta0");
  const bool point = e.at("kind") == "point";
  json matches = json::array(), unfinished = json::array();
  const auto inside = [&](double re) {
    return point ? std::abs(re / e.at("re").get<double>() - 1) <= o.point_tolerance
                 : re >= e.at("re_from").get<double>() && re <= e.at("re_to").get<double>();
  };
  for (const auto& r : results) {
    if (r.istar <= 0 || std::abs(r.istar / istar - 1) > o.istar_tolerance) continue;
    if (r.theta0 < theta.at(0).get<double>() - 1e-9 || r.theta0 > theta.at(1).get<double>() + 1e-9)
      continue;
    if (!r.finished()) {
      if (r.status != JobState::diverged && r.status != JobState::failed &&
          r.status != JobState::cancelled)
        continue;  // queued or running: neither a result nor a failure yet
      // Not compared, but listed by its target Re, so that an entry whose runs all diverged
      // does not read as one nobody tried.
      if (r.re > 0 && inside(r.re))
        unfinished.push_back({{"job", row_job(r)},
                              {"key", row_key(r)},
                              {"deq", deq_of(r)},
                              {"status", name_of(r.status)},
                              {"steps", r.steps ? json(*r.steps) : json(nullptr)},
                              {"re_target", r.re}});
      continue;
    }
    if (!r.re_measured) continue;
    const double re = *r.re_measured;
    if (inside(re)) matches.push_back(scored_match(e, r, re, o, score));
  }
  json out = {{"id", e["id"]},
              {"kind", e["kind"]},
              {"istar", istar},
              {"patterns", e["patterns"]},
              {"contact_regimes", e["contact_regimes"]},
              {"certainty", e["certainty"]},
              {"source", e["source"]},
              {"matches", matches},
              {"not_finished", unfinished}};
  if (point)
    out["re"] = e["re"];
  else
    out["re_from"] = e["re_from"], out["re_to"] = e["re_to"];
  return out;
}

}  // namespace

json compare_with_reference(const json& reference, const std::vector<ResultRow>& all_results,
                            const CompareOptions& o) {
  int superseded = 0;
  const auto results = last_row_of_each_key(all_results, superseded);
  Score score;
  json entries = json::array();
  int matched_entries = 0, unfinished_only = 0;
  for (const auto& e : reference.at("entries")) {
    json out = compare_entry(e, results, o, score);
    matched_entries += !out["matches"].empty();
    unfinished_only += out["matches"].empty() && !out["not_finished"].empty();
    entries.push_back(std::move(out));
  }
  json deqs = json::object();
  for (const auto& [deq, t] : score.by_deq)
    deqs[deq] = {{"patterns", t.first.to_json()}, {"contact_regimes", t.second.to_json()}};
  return {{"reference", reference.value("title", "")},
          {"matching",
           {{"point_tolerance", o.point_tolerance},
            {"istar_tolerance", o.istar_tolerance},
            {"low_confidence", o.low_confidence}}},
          {"entries", entries},
          {"totals",
           {{"patterns", score.patterns.to_json()},
            {"contact_regimes", score.contacts.to_json()},
            {"entries", entries.size()},
            {"entries_matched", matched_entries},
            {"rows_superseded", superseded},
            {"entries_not_finished_only", unfinished_only}}},
          {"by_deq", deqs}};
}

std::string comparison_text(const json& c, bool matched_only) {
  std::string out = fmt::format("{}\n", c.value("reference", "the paper's diagram"));
  int left_out = 0;
  for (const auto& e : c["entries"]) {
    if (matched_only && e["matches"].empty() && e.value("not_finished", json::array()).empty()) {
      ++left_out;
      continue;
    }
    const std::string where =
        e["kind"] == "point"
            ? fmt::format("Re {:g}", e["re"].get<double>())
            : fmt::format("Re {:g}-{:g}", e["re_from"].get<double>(), e["re_to"].get<double>());
    out += fmt::format("{:<16} I* {:<8g} {:<12} paper: patterns {} contacts {} ({})\n",
                       e["id"].get<std::string>(), e["istar"].get<double>(), where,
                       set_text(e["patterns"]), set_text(e["contact_regimes"]),
                       e["certainty"].get<std::string>());
    if (e["matches"].empty()) out += "    no finished job matches\n";
    for (const auto& u : e.value("not_finished", json::array())) {
      const std::string at =
          u["steps"].is_number() ? fmt::format(" at step {}", u["steps"].get<long>()) : "";
      out += fmt::format("    job {} (d_eq {}, target Re {:g}): {}{}, not compared\n",
                         u["job"].is_null() ? std::string("?") : u["job"].dump(),
                         u["deq"].get<std::string>(), u["re_target"].get<double>(),
                         u["status"].get<std::string>(), at);
    }
    for (const auto& m : e["matches"]) {
      auto mark = [](const json& v) {
        return v.is_null() ? std::string("")
                           : std::string(v.get<bool>() ? " (agrees)" : " (differs)");
      };
      const std::string pattern =
          m["pattern"].is_string() ? m["pattern"].get<std::string>() : m["pattern"].dump();
      std::string how;
      if (m.value("u_ref", json()).is_number())
        how += fmt::format(", u_ref {:g}", m["u_ref"].get<double>());
      if (m.value("release", json()).is_string())
        how += fmt::format(", {} release", m["release"].get<std::string>());
      out += fmt::format(
          "    job {} (d_eq {}, Re {:.1f}{}{}): pattern {}{}{}, contacts {}{}{}\n",
          m["job"].is_null() ? std::string("?") : m["job"].dump(), m["deq"].get<std::string>(),
          m["re_measured"].get<double>(),
          m["re_on_target"].is_boolean() && !m["re_on_target"].get<bool>() ? ", off target" : "",
          how, pattern, mark(m["pattern_agrees"]),
          m["pattern_confidence"].get<double>() < c["matching"]["low_confidence"].get<double>()
              ? " [low confidence]"
              : "",
          m["contact_regime"].get<std::string>(), mark(m["contact_agrees"]),
          m["contact_confidence"].get<double>() < c["matching"]["low_confidence"].get<double>()
              ? " [low confidence]"
              : "");
    }
  }
  const auto line = [](const char* what, const json& t) {
    return fmt::format("{}: {} agree of {} compared (low confidence: {} of {})", what,
                       t["agree"].get<int>(), t["compared"].get<int>(),
                       t["low_confidence"]["agree"].get<int>(),
                       t["low_confidence"]["compared"].get<int>());
  };
  if (left_out > 0)
    out += fmt::format(
        "({} entries without a matching job left out: settler diagram --compare "
        "paper lists them)\n",
        left_out);
  const auto& t = c["totals"];
  if (t.value("rows_superseded", 0) > 0)
    out += fmt::format("({} rows of a job key run again later left out: each key counts once)\n",
                       t["rows_superseded"].get<int>());
  const int not_finished_only = t.value("entries_not_finished_only", 0);
  out += fmt::format(
      "\n{}\n{}\nentries with a matching job: {} of {}{}\n", line("patterns", t["patterns"]),
      line("contact regimes", t["contact_regimes"]), t["entries_matched"].get<int>(),
      t["entries"].get<int>(),
      not_finished_only > 0
          ? fmt::format(" ({} more with only runs that did not finish)", not_finished_only)
          : "");
  for (const auto& [deq, d] : c["by_deq"].items())
    out += fmt::format("  d_eq {}: {}; {}\n", deq, line("patterns", d["patterns"]),
                       line("contact regimes", d["contact_regimes"]));
  return out;
}

namespace {

// One CSV line into fields ("..." quoting with "" inside, as report.cpp's csv_field writes).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        out.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

json rows_from_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(p.string() + ": empty");
  const auto header = csv_fields(line);
  json rows = json::array();
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const auto f = csv_fields(line);
    if (f.size() != header.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, the header has {}", p.string(), n,
                                           f.size(), header.size()));
    json row;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::string& k = header[i];
      if (f[i].empty()) {
        row[k] = nullptr;
        continue;
      }
      // Text however it reads (a commit or a hash may be all digits).
      if (k == "status" || k == "contact_regime" || k == "key" || k == "commit" ||
          k == "scene_hash" || k == "resolution" ||
          (k == "pattern" && f[i] == analysis::kUnclassified)) {
        row[k] = f[i];
        continue;
      }
      try {
        row[k] = json::parse(f[i]);
      } catch (const json::parse_error&) {
        row[k] = f[i];
      }
    }
    rows.push_back(row);
  }
  return rows;
}

json rows_from_file(const fs::path& p) {
  if (p.extension() == ".csv") return rows_from_csv(p);
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot read");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(p.string() + ": not valid JSON: " + e.what());
  }
  if (j.is_object() && j.contains("results")) j = j["results"];
  if (!j.is_array())
    throw std::runtime_error(p.string() + ": not a results export (an array of rows)");
  return j;
}

// Whether a JSON file is a results export: an array (or {"results": array}) with a row shaped as
// a result row. One that does not parse is an error, not a file to pass over.
bool is_result_export(const fs::path& p) {
  std::ifstream in(p);
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error(p.string() + ": not valid JSON");
  if (j.is_object() && j.contains("results")) j = j["results"];
  return j.is_array() && std::any_of(j.begin(), j.end(), looks_like_result_row);
}

// The file's rows as result rows; a row that is not one is refused, naming the file and field.
std::vector<ResultRow> result_rows_of(const json& rows, const fs::path& p) {
  try {
    return result_rows_from_json(rows, "results");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(p.string() + ": " + e.what());
  }
}

}  // namespace

std::vector<ResultRow> results_from_export(const fs::path& path) {
  if (!fs::is_directory(path)) return result_rows_of(rows_from_file(path), path);
  // A folder: its JSON exports, or its CSV ones if it has none (both would count rows twice).
  // Other JSON files there (benchmark figures beside the results) are not exports: left out.
  std::vector<ResultRow> rows;
  std::vector<fs::path> files;
  for (const char* ext : {".json", ".csv"}) {
    for (const auto& f : fs::directory_iterator(path))
      if (f.path().extension() == ext) files.push_back(f.path());
    if (!files.empty()) break;
  }
  if (files.empty()) throw std::runtime_error(path.string() + ": no *.json or *.csv export in it");
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    if (f.extension() == ".json" && !is_result_export(f)) continue;  // benchmark figures
    for (auto& r : result_rows_of(rows_from_file(f), f)) rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace settler::orchestrator
