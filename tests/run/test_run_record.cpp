// result.json as a type (run/run_record.hpp): a record of an older build reads and writes back
// to the same document; keys a build does not know are kept; a key of the wrong type is refused
// with its name; a label no table knows reads as not decided; relabelling changes the labels only.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/field_error.hpp"
#include "run/run_record.hpp"

using namespace settler;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json fixture() {  // the record of a refined Fig 12 run, written by b1a88f4's build
  std::ifstream in(fs::path(SETTLER_SOURCE_DIR) / "tests/run/data/result-by-b1a88f4.json");
  return json::parse(in);
}

std::string refusal(const json& j) {
  try {
    run::run_record_from_json(j);
  } catch (const FieldError& e) {
    return e.field();
  }
  return "(accepted)";
}

}  // namespace

TEST(RunRecord, AnOlderBuildsRecordReadsAndWritesBackAsItWas) {
  const json j = fixture();
  const auto r = run::run_record_from_json(j);
  EXPECT_EQ(run::to_json(r), j);
  EXPECT_TRUE(r.other.empty()) << r.other;  // every key of it is known
  EXPECT_EQ(r.status, run::RunStatus::done);
  EXPECT_EQ(r.steps, 32000);
  EXPECT_EQ(r.code->commit, "b1a88f4c8496");
  EXPECT_EQ(r.labels.pattern, analysis::Pattern::row(2));
  EXPECT_EQ(r.labels.contact, analysis::ContactRegime::multiple);
  EXPECT_EQ(r.labels.classifier_version(), j["classification"]["classifier_version"].get<int>());
  EXPECT_EQ(r.labels.pattern_confidence(),
            j["classification"]["confidence"]["pattern"].get<double>());
  ASSERT_TRUE(r.reynolds);
  EXPECT_EQ(r.reynolds->target, 100.0);
  EXPECT_EQ(r.reynolds->on_target, j["re_on_target"].get<bool>());
  ASSERT_TRUE(r.label_gravity());
  EXPECT_DOUBLE_EQ(r.label_gravity()->y(), j["gravity_window_mean"][1].get<double>());
}

TEST(RunRecord, AHandMadeRecordKeepsWhatItLacksAbsentAndWhatItDoesNotKnow) {
  const json j = {{"status", "done"},
                  {"code", {{"commit", "0123456789ab"}}},
                  {"pattern", 3},
                  {"contact_regime", "single"},
                  {"re_on_target", false},  // where it aimed, not said
                  {"from_a_newer_build", {{"x", 1}}}};
  const auto r = run::run_record_from_json(j);
  EXPECT_FALSE(r.steps);
  EXPECT_FALSE(r.seconds);
  ASSERT_TRUE(r.reynolds);
  EXPECT_EQ(r.reynolds->on_target, false);
  EXPECT_FALSE(r.reynolds->target);
  EXPECT_EQ(r.other, json({{"from_a_newer_build", {{"x", 1}}}}));
  json back = run::to_json(r);
  // What this build always writes, as null where there is none; nothing else is added.
  for (const char* k : {"message", "resumed_from", "re_measured", "settling_speed"}) {
    EXPECT_TRUE(back.contains(k)) << k;
    back.erase(k);
  }
  EXPECT_EQ(back, j);
}

TEST(RunRecord, AKeyOfTheWrongTypeIsRefusedByName) {
  EXPECT_EQ(refusal({{"steps", 10}}), "status");
  EXPECT_EQ(refusal({{"status", "finished"}}), "status");
  EXPECT_EQ(refusal({{"status", "done"}, {"steps", "many"}}), "steps");
  EXPECT_EQ(refusal({{"status", "done"}, {"steps", 1.5}}), "steps");
  EXPECT_EQ(refusal({{"status", "done"}, {"seconds", "1"}}), "seconds");
  EXPECT_EQ(refusal({{"status", "done"}, {"gravity_used", {0, 1}}}), "gravity_used");
  EXPECT_EQ(refusal({{"status", "done"}, {"code", {{"commit", 7}}}}), "code.commit");
  EXPECT_EQ(refusal({{"status", "done"}, {"classification", "steady"}}), "classification");
  EXPECT_EQ(refusal({{"status", "done"}, {"re_target", 100}, {"re_on_target", "yes"}}),
            "re_on_target");
  EXPECT_EQ(refusal(json::array()), "");
  EXPECT_EQ(refusal({{"status", "done"}, {"re_measured", nullptr}}), "(accepted)");
}

TEST(RunRecord, ALabelNoTableKnowsReadsAsNotDecidedAndIsWrittenBackAsItWas) {
  const json j = {{"status", "done"}, {"pattern", 42}, {"contact_regime", "glued"}};
  auto r = run::run_record_from_json(j);
  EXPECT_FALSE(r.labels.pattern.classified());
  EXPECT_FALSE(r.labels.contact);
  json back = run::to_json(r);
  EXPECT_EQ(back["pattern"], 42);
  EXPECT_EQ(back["contact_regime"], "glued");
  // New labels replace it.
  r.labels = run::RunLabels::of_classification({{"pattern", 4}, {"contact_regime", "none"}});
  back = run::to_json(r);
  EXPECT_EQ(back["pattern"], 4);
  EXPECT_EQ(back["contact_regime"], "none");
}

// What a diverged run may store: a mass drift and a gravity that were not finite, written null.
TEST(RunRecord, ValuesThatWereNotFiniteReadAsAbsentAndAreWrittenBackNull) {
  const json j = {{"status", "diverged"},
                  {"message", "step 9: the fluid's speed"},
                  {"resumed_from", nullptr},
                  {"re_measured", nullptr},
                  {"settling_speed", nullptr},
                  {"mass_drift", nullptr},
                  {"seconds", nullptr},
                  {"gravity_used", {nullptr, nullptr, nullptr}},
                  {"gravity_window_mean", {0, nullptr, 0}}};
  run::RunRecord r;
  ASSERT_NO_THROW(r = run::run_record_from_json(j));
  EXPECT_FALSE(r.mass_drift);
  EXPECT_FALSE(r.gravity_used);
  EXPECT_FALSE(r.label_gravity());
  EXPECT_EQ(run::to_json(r), j);
}

// Keys that come alone, or that a newer build added inside a known one, are not lost; nor is a
// record without labels given any.
TEST(RunRecord, PartsOfKnownKeysAreKept) {
  for (const json& j :
       {json{{"status", "done"}, {"re_tolerance", 0.05}},
        json{{"status", "done"}, {"code", {{"commit", "abc"}, {"compiler", "gcc 12"}}}},
        json{{"status", "done"}, {"code", {{"commit", ""}}}}, json{{"status", "failed"}}}) {
    json back = run::to_json(run::run_record_from_json(j));
    for (const char* k : {"message", "resumed_from", "re_measured", "settling_speed"})
      back.erase(k);
    if (j.contains("re_tolerance")) back.erase("re_on_target");  // null with the target's block
    EXPECT_EQ(back, j);
  }
}

TEST(RunRecord, NewLabelsChangeTheLabelsAndNothingElse) {
  const json j = fixture();
  auto r = run::run_record_from_json(j);
  json c = j["classification"];
  c["pattern"] = 1;
  c["pattern_name"] = "steady Y";
  c["contact_regime"] = "enduring";
  c["classifier_version"] = 99;
  c["features"] = {{"new", true}};
  r.labels = run::RunLabels::of_classification(c);
  EXPECT_EQ(r.labels.classifier_version(), 99);
  json after = run::to_json(r);
  EXPECT_EQ(after["pattern"], 1);
  EXPECT_EQ(after["contact_regime"], "enduring");
  EXPECT_EQ(after["features"], json({{"new", true}}));
  EXPECT_FALSE(after["classification"].contains("features"));
  json before = j;
  for (const char* k : {"pattern", "pattern_name", "contact_regime", "features", "classification"})
    before.erase(k), after.erase(k);
  EXPECT_EQ(after, before);
}

TEST(RunRecord, ReadFromADirectoryNothingWhenThereIsNoneAndTheFileNamedWhenItIsNotARecord) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-run-record";
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_FALSE(run::read_run_record(dir));
  const auto r = run::run_record_from_json(fixture());
  run::write_run_record(dir, r);
  EXPECT_EQ(run::read_run_record(dir), r);
  std::ofstream(dir / "result.json") << "{\"status\": \"done\", \"steps\": ";
  try {
    run::read_run_record(dir);
    ADD_FAILURE() << "a cut record was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("result.json"), std::string::npos) << e.what();
  }
}
