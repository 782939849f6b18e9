// The typed run record (issue 39): the labels as types with one written form, and the results
// row read from and written to JSON. Every row committed under docs/results reads and writes
// back to itself, and a row the types refuse names its field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/labels.hpp"
#include "compare.hpp"
#include "result_row.hpp"
#include "store.hpp"
#include "sweep.hpp"

using namespace settler::orchestrator;
using nlohmann::json;
using settler::analysis::ContactRegime;
using settler::analysis::Pattern;
namespace fs = std::filesystem;

TEST(Labels, APatternIsARowOfTableC1OrNotDecided) {
  EXPECT_FALSE(Pattern().classified());
  EXPECT_EQ(Pattern().text(), "unclassified");
  EXPECT_EQ(Pattern::row(3).text(), "3");
  EXPECT_EQ(settler::analysis::to_json(Pattern::row(10)), json(10));
  EXPECT_EQ(settler::analysis::to_json(Pattern()), json("unclassified"));
  for (int bad : {0, 11, -1}) EXPECT_THROW(Pattern::row(bad), std::invalid_argument) << bad;
  EXPECT_EQ(settler::analysis::pattern_from_json(json(7)), Pattern::row(7));
  EXPECT_EQ(settler::analysis::pattern_from_json(json("unclassified")), Pattern());
  EXPECT_EQ(settler::analysis::pattern_from_json(json()), Pattern());
  for (const json& bad : {json(3.5), json("3"), json(12), json(true), json("steady")})
    EXPECT_THROW(settler::analysis::pattern_from_json(bad), std::invalid_argument) << bad;
  EXPECT_EQ(settler::analysis::pattern_from_text("4"), Pattern::row(4));
  EXPECT_EQ(settler::analysis::pattern_from_text(""), Pattern());
  for (const char* bad : {"4x", "0", "11", "99999999999999999999", "-"})
    EXPECT_THROW(settler::analysis::pattern_from_text(bad), std::invalid_argument) << bad;
}

TEST(Labels, AContactRegimeIsOneOfFourOrNotDecided) {
  EXPECT_EQ(settler::analysis::contact_from_json(json("single")), ContactRegime::single);
  EXPECT_EQ(settler::analysis::contact_from_json(json("unclassified")), std::nullopt);
  EXPECT_EQ(settler::analysis::text_of(std::nullopt), "unclassified");
  try {
    settler::analysis::contact_from_json(json("touching"), "rows[2].contact_regime");
    FAIL() << "an unknown regime was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rows[2].contact_regime"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("enduring, multiple, single, none"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(settler::analysis::contact_from_json(json(3)), std::invalid_argument);
}

// Every committed export row: read into a ResultRow and written back, each of its fields
// comes out as it was (rows from before a field existed get it as null or 0, nothing else).
TEST(ResultRows, EveryCommittedExportRowReadsAndWritesBackToItself) {
  int rows = 0;
  for (const auto& e : fs::recursive_directory_iterator(SETTLER_SOURCE_DIR "/docs/results")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const json doc = json::parse(in, nullptr, false);
    if (!doc.is_array() || doc.empty() || !looks_like_result_row(doc[0])) continue;
    const auto typed = result_rows_from_json(doc);
    ASSERT_EQ(typed.size(), doc.size());
    for (std::size_t i = 0; i < doc.size(); ++i) {
      const json back = to_json(typed[i]);
      for (const auto& [k, v] : doc[i].items())
        EXPECT_EQ(back.at(k), v) << e.path() << " row " << i << " field " << k;
      ++rows;
    }
  }
  EXPECT_GE(rows, 20);
}

TEST(ResultRows, ARowTheTypesRefuseNamesItsField) {
  const json good = {{"job", 1},
                     {"key", "k"},
                     {"istar", 0.1},
                     {"re", 100},
                     {"status", "done"},
                     {"pattern", 3},
                     {"contact_regime", "none"}};
  EXPECT_EQ(result_row_from_json(good).pattern, Pattern::row(3));
  auto refused = [&](const char* field, const json& value) {
    json rows = json::array({good, good});
    rows[1][field] = value;
    try {
      result_rows_from_json(rows);
      return std::string("read");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(refused("pattern", 13).find("results[1].pattern"), std::string::npos);
  EXPECT_NE(refused("contact_regime", "glued").find("results[1].contact_regime"),
            std::string::npos);
  EXPECT_NE(refused("status", "finished").find("results[1].status"), std::string::npos);
  EXPECT_NE(refused("istar", "big").find("results[1].istar"), std::string::npos);
  EXPECT_NE(refused("re_on_target", 1).find("results[1].re_on_target"), std::string::npos);
  EXPECT_NE(refused("resolution", {{"state", "stable"}, {"deq", {12, "x"}}, {"jobs", {1, 2}}})
                .find("results[1].resolution.deq"),
            std::string::npos);
  json no_status = good;
  no_status.erase("status");
  EXPECT_THROW(result_row_from_json(no_status), std::invalid_argument);
}

// A worker's result.json with a label no table knows (another build's) is stored as not
// decided: the results table stays readable, and its other rows with it.
TEST(ResultRows, AResultWithAnUnknownLabelIsStoredAsNotDecidedAndTheTableStaysReadable) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-result-row";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Store store(dir / "s.db");
  const json sweep = {{"settler_sweep", 1},       {"name", "u"},
                      {"istar", {2.86e-2}},       {"re", {30, 60}},
                      {"fidelity", {{"deq", 4}}}, {"run", {{"steps", 300}}}};
  store.submit(sweep_from_json(sweep));
  for (const json& labels : {json{{"pattern", 42}, {"contact_regime", "glued"}},
                             json{{"pattern", 2}, {"contact_regime", "multiple"}}}) {
    const auto j = store.claim(1, 0);
    ASSERT_TRUE(j);
    Outcome o;
    o.kind = AttemptEnd::done;
    o.exit_code = 0;
    json result = {{"status", "done"}, {"re_measured", 31.0}};
    result.update(labels);
    o.result = settler::run::run_record_from_json(result);
    store.finish(j->id, o);
  }
  auto rows = store.results();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[0].pattern.classified());
  EXPECT_FALSE(rows[0].contact_regime.has_value());
  EXPECT_EQ(rows[1].pattern, Pattern::row(2));
  EXPECT_EQ(rows[1].contact_regime, ContactRegime::multiple);
  // A row an older build stored with such labels (before they were checked on the way in)
  // reads as not decided too, and the other rows with it.
  store.db_for_tests().exec(
      "UPDATE results SET pattern = 42, contact_regime = 'glued' WHERE job_id = " +
      std::to_string(rows[0].job));
  rows = store.results();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[0].pattern.classified());
  EXPECT_FALSE(rows[0].contact_regime.has_value());
  EXPECT_EQ(rows[1].pattern, Pattern::row(2));
  // The stored record keeps the unknown label as it was written.
  ASSERT_TRUE(store.result_document(rows[0].job));
  EXPECT_EQ(settler::run::to_json(*store.result_document(rows[0].job))["pattern"], 42);
  // A stored record another program broke reads as none, and new labels leave it as it is,
  // saying so, while the other row takes them.
  store.db_for_tests().exec("UPDATE results SET result = '{\"steps\": 1}' WHERE job_id = " +
                            std::to_string(rows[0].job));
  EXPECT_FALSE(store.result_document(rows[0].job));
  const auto labels = settler::run::RunLabels::of_classification(
      {{"pattern", 5}, {"contact_regime", "none"}, {"classifier_version", 7}});
  EXPECT_EQ(store.relabel({{rows[0].job, labels}, {rows[1].job, labels}}),
            std::vector<std::int64_t>{rows[0].job});
  rows = store.results();
  EXPECT_FALSE(rows[0].pattern.classified());
  EXPECT_EQ(rows[1].pattern, Pattern::row(5));
  EXPECT_EQ(rows[1].classifier_version, 7);
  fs::remove_all(dir);
}

// A folder of exports (as docs/results): benchmark figures beside the exports are passed over,
// a truncated export is an error naming the file, and an export with a bad row names the row.
TEST(ResultRows, AFolderOfExportsReadsItsExportsAndRefusesABrokenOne) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-export-folder";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const json row = {{"job", 1},  {"key", "k"},       {"istar", 0.1},
                    {"re", 100}, {"status", "done"}, {"pattern", 3}};
  std::ofstream(dir / "a-export.json") << json::array({row, row}).dump();
  std::ofstream(dir / "b-bench.json") << json::array({{{"mlups", 700}, {"size", 160}}}).dump();
  EXPECT_EQ(results_from_export(dir).size(), 2u);
  std::ofstream(dir / "c-truncated.json") << R"([{"job": 1, "status": "do)";
  try {
    results_from_export(dir);
    FAIL() << "a truncated export was passed over";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c-truncated.json"), std::string::npos) << e.what();
  }
  fs::remove(dir / "c-truncated.json");
  json bad = row;
  bad["contact_regime"] = "glued";
  std::ofstream(dir / "d-bad.json") << json::array({row, bad}).dump();
  try {
    results_from_export(dir);
    FAIL() << "a bad row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("d-bad.json: results[1].contact_regime"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}
