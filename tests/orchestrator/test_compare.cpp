// Scoring results against the paper's diagram (issue 17) on a hand-made store: agreeing and
// disagreeing labels, unmatched entries, the edges of "close enough" (Re within 10 % of a point,
// inside a range, the same Table 1 I*), low confidence totalled apart, and an export read back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "compare.hpp"
#include "report.hpp"
#include "store.hpp"
#include "sweep.hpp"

using namespace settler::orchestrator;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Two entries: a point (I* 5.97e-3, Re 100: pattern 1, enduring) and a range (I* 2.86e-2,
// Re 200-1000: patterns 5/6/9/10, contacts single or none), and one nobody matches.
json reference() {
  const json theta = {30, 80};
  return {{"title", "test reference"},
          {"entries",
           {{{"id", "p"},
             {"kind", "point"},
             {"istar", 5.97e-3},
             {"re", 100},
             {"theta0", theta},
             {"patterns", {1}},
             {"contact_regimes", {"enduring"}},
             {"certainty", "stated"},
             {"source", {{"section", "5.2"}}}},
            {{"id", "r"},
             {"kind", "range"},
             {"istar", 2.86e-2},
             {"re_from", 200},
             {"re_to", 1000},
             {"theta0", theta},
             {"patterns", {5, 6, 9, 10}},
             {"contact_regimes", {"single", "none"}},
             {"certainty", "region"},
             {"source", {{"section", "5.6"}}}},
            {{"id", "lonely"},
             {"kind", "point"},
             {"istar", 1.37e-1},
             {"re", 1000},
             {"theta0", theta},
             {"patterns", {10}},
             {"contact_regimes", json::array()},
             {"certainty", "stated"},
             {"source", {{"section", "5.5"}}}}}}};
}

json row(int job, double istar, double re, json pattern, const std::string& regime,
         double confidence = 0.9, double theta0 = 60, const std::string& status = "done") {
  return {{"job", job},
          {"istar", istar},
          {"re", re},  // the target (every stored row has one)
          {"theta0", theta0},
          {"status", status},
          {"re_measured", re},
          {"pattern", pattern},
          {"contact_regime", regime},
          {"pattern_confidence", confidence},
          {"contact_confidence", confidence},
          {"params", {{"deq", job < 5 ? 8 : 12}}}};
}

const json* match(const json& c, const std::string& id, int job) {
  for (const auto& e : c["entries"])
    if (e["id"] == id)
      for (const auto& m : e["matches"])
        if (m["job"] == job) return &m;
  return nullptr;
}

}  // namespace

TEST(Compare, AgreeingDisagreeingAndUnmatchedWithTheEdgesOfCloseEnough) {
  const json rows = {
      row(1, 5.97e-3, 109.9, 1, "enduring"),                       // inside 10 %: agrees
      row(2, 5.97e-3, 90.5, 3, "multiple"),                        // inside: both differ
      row(3, 5.97e-3, 110.5, 1, "enduring"),                       // 10.5 % away: no match
      row(4, 5.98e-3, 100, "unclassified", "enduring", 0.2),       // same I*: compared, low
      row(5, 2.86e-2, 200, 5, "single"),                           // the range's lower edge
      row(6, 2.86e-2, 999, 4, "none", 0.3),                        // pattern differs, low
      row(7, 2.86e-2, 199, 5, "single"),                           // below the range
      row(8, 6.88e-2, 300, 9, "none"),                             // another I*: no entry
      row(9, 5.97e-3, 100, 1, "enduring", 0.9, 5),                 // theta0 5: outside 30-80
      row(10, 5.97e-3, 100, 1, "enduring", 0.9, 60, "diverged")};  // not finished
  const json c = compare_with_reference(reference(), result_rows_from_json(rows));
  ASSERT_TRUE(match(c, "p", 1));
  EXPECT_EQ((*match(c, "p", 1))["pattern_agrees"], true);
  EXPECT_EQ((*match(c, "p", 2))["pattern_agrees"], false);
  EXPECT_EQ((*match(c, "p", 2))["contact_agrees"], false);
  EXPECT_FALSE(match(c, "p", 3));
  EXPECT_EQ((*match(c, "p", 4))["pattern_agrees"], false);  // unclassified never agrees
  EXPECT_TRUE(match(c, "r", 5));
  EXPECT_EQ((*match(c, "r", 6))["contact_agrees"], true);
  EXPECT_FALSE(match(c, "r", 7));
  for (int j : {8, 9, 10}) EXPECT_FALSE(match(c, "p", j) || match(c, "r", j)) << j;
  const auto& t = c["totals"];
  // Patterns: p 1 yes, 2 no, 4 no; r 5 yes, 6 no.  Contacts: p 1 yes, 2 no, 4 yes; r 5, 6 yes.
  EXPECT_EQ(t["patterns"]["agree"], 2);
  EXPECT_EQ(t["patterns"]["compared"], 5);
  EXPECT_EQ(t["patterns"]["low_confidence"]["compared"], 2);
  EXPECT_EQ(t["patterns"]["low_confidence"]["agree"], 0);
  EXPECT_EQ(t["contact_regimes"]["agree"], 4);
  EXPECT_EQ(t["contact_regimes"]["compared"], 5);
  EXPECT_EQ(t["entries_matched"], 2);
  EXPECT_EQ(t["entries"], 3);
  // Per resolution: jobs 1-4 at d_eq 8, 5-6 at 12.
  EXPECT_EQ(c["by_deq"]["8"]["patterns"]["compared"], 3);
  EXPECT_EQ(c["by_deq"]["12"]["contact_regimes"]["agree"], 2);
  const std::string text = comparison_text(c);
  EXPECT_NE(text.find("patterns: 2 agree of 5 compared"), std::string::npos) << text;
  EXPECT_NE(text.find("no finished job matches"), std::string::npos) << text;
  EXPECT_NE(text.find("[low confidence]"), std::string::npos) << text;
  // Which release each label rests on (issue 35): these rows name no perturbation.
  EXPECT_EQ((*match(c, "p", 1))["release"], "exact");
  EXPECT_NE(text.find("exact release"), std::string::npos) << text;
}

TEST(Compare, AMatchSaysHowItsPairWasReleasedAndAtWhichUref) {
  json seeded = row(1, 5.97e-3, 100, 3, "multiple");
  seeded["params"] = {{"deq", 12}, {"u_ref", 0.04}, {"perturbation", {{"tilt", 0.5}, {"seed", 1}}}};
  json exact = row(2, 5.97e-3, 101, 1, "enduring");
  exact["params"] = {{"deq", 12}, {"u_ref", 0.01}, {"perturbation", {{"tilt", 0}, {"offset", 0}}}};
  json csv = row(3, 5.97e-3, 99, 1, "enduring");
  csv.erase("params");
  csv["deq"] = 12;
  const json c = compare_with_reference(reference(), result_rows_from_json({seeded, exact, csv}));
  EXPECT_EQ((*match(c, "p", 1))["release"], "tilt 0.5 deg");
  EXPECT_EQ((*match(c, "p", 1))["u_ref"], 0.04);
  EXPECT_EQ((*match(c, "p", 2))["release"], "exact");
  EXPECT_TRUE((*match(c, "p", 3))["release"].is_null());  // an export without params
  const std::string text = comparison_text(c);
  EXPECT_NE(text.find("u_ref 0.04, tilt 0.5 deg release"), std::string::npos) << text;
  EXPECT_NE(text.find("u_ref 0.01, exact release"), std::string::npos) << text;
}

TEST(Compare, RunsThatDidNotFinishAreListedUnderTheirTargetAndNotCounted) {
  json diverged = row(11, 1.37e-1, 994, "unclassified", "unclassified", 0, 60, "diverged");
  diverged["re"] = 1000;
  diverged["steps"] = 4600;
  json elsewhere = row(12, 1.37e-1, 700, "unclassified", "unclassified", 0, 60, "diverged");
  elsewhere["re"] = 700;  // 30 % from the point: not listed
  json failed = row(13, 5.97e-3, 0, "unclassified", "unclassified", 0, 60, "failed");
  failed["re"] = 105;  // inside the point p's 10 %, beside a finished job
  json running = row(14, 1.37e-1, 0, "unclassified", "unclassified", 0, 60, "running");
  running["re"] = 1000;  // no result and no failure yet: not listed
  json no_istar = diverged;
  no_istar.erase("istar");  // an export row of another builder: skipped, not an error
  json no_re = row(15, 5.97e-3, 100, 1, "enduring");
  no_re.erase("re_measured");  // finished without a measured Re: not compared
  const json rows = {
      diverged, elsewhere, failed, running, no_istar, no_re, row(1, 5.97e-3, 101, 1, "enduring")};
  const json c = compare_with_reference(reference(), result_rows_from_json(rows));
  for (const auto& e : c.at("entries")) {
    const json& unfinished = e.at("not_finished");
    if (e["id"] == "lonely") {
      ASSERT_EQ(unfinished.size(), 1u) << e.dump();
      EXPECT_EQ(unfinished[0]["job"], 11);
      EXPECT_EQ(unfinished[0]["status"], "diverged");
      EXPECT_TRUE(e.at("matches").empty());
    } else if (e["id"] == "p") {
      ASSERT_EQ(unfinished.size(), 1u) << e.dump();
      EXPECT_EQ(unfinished[0]["job"], 13);
      EXPECT_EQ(e.at("matches").size(), 1u);
    } else {
      EXPECT_TRUE(unfinished.empty()) << e.dump();
    }
  }
  // Only the finished job counts; one entry has nothing but a run that diverged.
  EXPECT_EQ(c["totals"]["patterns"]["compared"], 1);
  EXPECT_EQ(c["totals"]["entries_matched"], 1);
  EXPECT_EQ(c["totals"]["entries_not_finished_only"], 1);
  const std::string text = comparison_text(c);
  EXPECT_NE(text.find("job 11 (d_eq 12, target Re 1000): diverged at step 4600, not compared"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("entries with a matching job: 1 of 3 (1 more with only runs that did not "
                      "finish)"),
            std::string::npos)
      << text;
  // The short form (the daemon's, at the end of a campaign) leaves out only the entries no job
  // matches at all: the one with a diverged run stays, the range nobody ran goes.
  const std::string short_text = comparison_text(c, true);
  EXPECT_NE(short_text.find("\nlonely "), std::string::npos) << short_text;
  EXPECT_EQ(short_text.find("\nr "), std::string::npos) << short_text;
  EXPECT_NE(short_text.find("(1 entries without a matching job left out"), std::string::npos)
      << short_text;
}

TEST(Compare, AJobKeyRunAgainCountsOnceByItsLastRow) {
  json before = row(1, 5.97e-3, 100, 1, "enduring");  // agrees, from before a fix
  json after = row(7, 5.97e-3, 102, 3, "multiple");   // the same key run again: differs
  json other = row(2, 5.97e-3, 98, 1, "enduring");    // another key at the point
  before["key"] = after["key"] = "k1";
  other["key"] = "k2";
  const json c =
      compare_with_reference(reference(), result_rows_from_json(json{before, other, after}));
  EXPECT_EQ(c["totals"]["patterns"]["compared"], 2);
  EXPECT_EQ(c["totals"]["patterns"]["agree"], 1);
  EXPECT_EQ(c["totals"]["rows_superseded"], 1);
  EXPECT_FALSE(match(c, "p", 1));
  EXPECT_TRUE(match(c, "p", 7));
  EXPECT_NE(comparison_text(c).find("1 rows of a job key run again later left out"),
            std::string::npos);
}

TEST(Compare, AStoresResultsAndItsExportsScoreAlike) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-compare";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Store store(dir / "s.db");
  store.submit(sweep_from_json({{"settler_sweep", 1},
                                {"name", "c"},
                                {"istar", {5.97e-3}},
                                {"re", {100, 255}},
                                {"fidelity", {{"deq", 8}}}}));
  for (int k = 0; k < 2; ++k) {
    const auto j = store.claim(1, 0);
    ASSERT_TRUE(j);
    Outcome o;
    o.kind = AttemptEnd::done;
    o.exit_code = 0;
    o.result = settler::run::run_record_from_json(
        json{{"status", "done"},
             {"re_measured", k == 0 ? 102.0 : 250.0},
             {"pattern", k == 0 ? json(1) : json("unclassified")},
             {"contact_regime", k == 0 ? "enduring" : "multiple"},
             {"classification", {{"confidence", {{"pattern", 0.8}, {"contact_regime", 0.9}}}}}});
    store.finish(j->id, o);
  }
  const auto rows = store.results("c");
  const json ref = paper_reference();
  const json from_store = compare_with_reference(ref, rows);
  EXPECT_GT(from_store["totals"]["patterns"]["compared"].get<int>(), 0);
  // The JSON export and the CSV export read back to the same totals.
  std::ofstream(dir / "results.json") << to_json(rows).dump(1);
  std::ofstream(dir / "results.csv") << results_csv(rows);
  const json from_json = compare_with_reference(ref, results_from_export(dir / "results.json"));
  const json from_csv = compare_with_reference(ref, results_from_export(dir / "results.csv"));
  EXPECT_EQ(from_json["totals"], from_store["totals"]);
  EXPECT_EQ(from_csv["totals"]["patterns"], from_store["totals"]["patterns"]);
  EXPECT_EQ(from_csv["totals"]["contact_regimes"], from_store["totals"]["contact_regimes"]);
  // A folder holding both reads the JSON only (no row counted twice).
  EXPECT_EQ(results_from_export(dir).size(), rows.size());
  EXPECT_THROW(results_from_export(dir / "s.db"), std::runtime_error);
}
