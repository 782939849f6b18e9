// The durable queue against a real SQLite file: migrations from empty and from each earlier
// version, sweep validation naming the field, job identity and de-duplication, the state
// machine of claim and finish (results stored exactly once, capped retries, cancel, windows),
// and the failure paths: a newer database, a corrupted file, a read-only state directory and
// a full disk each give a clear error and leave no partial rows.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/build_info.hpp"
#include "daemon.hpp"
#include "estimate.hpp"
#include "migrations.hpp"
#include "refine.hpp"
#include "report.hpp"
#include "scene/two_disk_knobs.hpp"
#include "store.hpp"

using namespace settler::orchestrator;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "settler-test-store" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

json tiny_sweep(const std::string& name, json re = {30, 60}) {
  return {{"settler_sweep", 1},
          {"name", name},
          {"istar", {2.86e-2}},
          {"re", re},
          {"fidelity", {{"deq", 4}}},
          {"run", {{"steps", 300}, {"checkpoint_every", 100}, {"trajectory_every", 10}}}};
}

std::string error_of(const json& doc) {
  try {
    sweep_from_json(doc);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

int count(Db& db, const char* sql) {
  Statement s(db, sql);
  return s.step() ? int(s.integer(0)) : -1;
}

Outcome done_with(json result) {
  Outcome o;
  o.kind = settler::orchestrator::AttemptEnd::done;
  o.exit_code = 0;
  o.result = settler::run::run_record_from_json(result);
  return o;
}

}  // namespace

TEST(Migrations, FromEmptyToTheLatest) {
  const auto dir = scratch("empty");
  Db db(dir / "a.db");
  EXPECT_EQ(schema_version(db), 0);
  EXPECT_EQ(migrate(db), latest_schema_version());
  EXPECT_EQ(schema_version(db), latest_schema_version());
  EXPECT_GE(latest_schema_version(), 2);
  for (const char* t : {"campaigns", "jobs", "campaign_jobs", "attempts", "results", "events"}) {
    Statement s(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1");
    s.bind(1, t);
    EXPECT_TRUE(s.step()) << t;
  }
  EXPECT_EQ(migrate(db), 0);  // nothing left to do
  // WAL mode with foreign keys on.
  Statement mode(db, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.text(0), "wal");
  EXPECT_THROW(db.exec("INSERT INTO campaign_jobs VALUES (41, 42)"), DbError);
}

TEST(Migrations, FromEachEarlierVersionKeepingTheData) {
  for (int from = 1; from < latest_schema_version(); ++from) {
    const auto dir = scratch("from" + std::to_string(from));
    {
      Db db(dir / "a.db");
      migrate(db, from);
      ASSERT_EQ(schema_version(db), from);
      db.exec(
          "INSERT INTO campaigns (name, sweep) VALUES ('old', '{}'); INSERT INTO jobs (key, "
          "params, istar, re, theta0, d2) VALUES ('k', '{}', 0.1, 100, 60, 2.82); INSERT INTO "
          "campaign_jobs VALUES (1, 1);");
    }
    Store store(dir / "a.db");  // migrates the rest on open
    EXPECT_EQ(schema_version(store.db_for_tests()), latest_schema_version());
    ASSERT_EQ(store.campaigns().size(), 1u);
    EXPECT_EQ(store.campaigns()[0].name, "old");
    ASSERT_TRUE(store.job(1));
    EXPECT_EQ(store.job(1)->state, settler::orchestrator::JobState::queued);
  }
}

TEST(Migrations, ADatabaseFromANewerSettlerIsRefused) {
  const auto dir = scratch("newer");
  {
    Db db(dir / "a.db");
    db.exec("PRAGMA user_version = 999");
  }
  try {
    Store s(dir / "a.db");
    FAIL();
  } catch (const DbError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST(Sweep, EveryErrorNamesTheField) {
  auto with = [](const char* k, json v) {
    json d = tiny_sweep("x");
    d[k] = v;
    return d;
  };
  EXPECT_NE(error_of(json::array()).find("JSON object"), std::string::npos);
  EXPECT_NE(error_of(with("settler_sweep", 2)).find("sweep.settler_sweep"), std::string::npos);
  json no_name = tiny_sweep("x");
  no_name.erase("name");
  EXPECT_NE(error_of(no_name).find("sweep.name"), std::string::npos);
  EXPECT_NE(error_of(with("colour", 1)).find("sweep.colour: unknown field"), std::string::npos);
  EXPECT_NE(error_of(with("re", {30, 1e6})).find("sweep.re[1]"), std::string::npos);
  EXPECT_NE(error_of(with("re", {30, 30})).find("twice"), std::string::npos);
  EXPECT_NE(error_of(with("re", json::array())).find("empty"), std::string::npos);
  EXPECT_NE(error_of(with("istar", {{"from", 0.01}, {"to", 0.1}})).find("count"),
            std::string::npos);
  EXPECT_NE(error_of(with("window", {{"start", "25:00"}, {"end", "06:00"}})).find("window.start"),
            std::string::npos);
  EXPECT_NE(error_of(with("threads", 0)).find("sweep.threads"), std::string::npos);
  EXPECT_NE(error_of(with("fidelity", {{"precision", "half16"}})).find("fidelity.precision"),
            std::string::npos);
  EXPECT_NE(error_of(with("points", {{0.03, 50}})).find("not both"), std::string::npos);
  // A point the scene builder refuses: named, with the knob to turn.
  const std::string e = error_of(with("re", {30, 3000}));
  EXPECT_NE(e.find("1 of 2 points"), std::string::npos) << e;
  EXPECT_NE(e.find("re 3000"), std::string::npos) << e;
  EXPECT_NE(e.find("d_eq"), std::string::npos) << e;
  // The size limit.
  SweepLimits small;
  small.max_jobs = 3;
  json big = tiny_sweep("big", {{"from", 20}, {"to", 80}, {"count", 4}});
  try {
    sweep_from_json(big, small);
    FAIL();
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("4 points, more than the limit of 3"), std::string::npos);
  }
}

TEST(Sweep, RangesAndIdentity) {
  json d = tiny_sweep("r", {{"from", 10}, {"to", 1000}, {"count", 3}, {"scale", "log"}});
  d["fidelity"] = {{"deq", 16}};
  const auto s = sweep_from_json(d);
  ASSERT_EQ(s.re.size(), 3u);
  EXPECT_DOUBLE_EQ(s.re[1], 100);
  const auto jobs = s.jobs();
  ASSERT_EQ(jobs.size(), 3u);
  // The same point written differently is the same job; another fidelity is another job.
  JobSpec a = jobs[0], b = a;
  b.re = 10.000000000001;
  EXPECT_EQ(a.params(), b.params());
  EXPECT_EQ(a.key(), b.key());
  b.deq = 8;
  EXPECT_NE(a.key(), b.key());
  EXPECT_EQ(job_from_params(a.params()).params(), a.params());
  EXPECT_EQ(a.key().size(), 16u);
  // Issue 20: theta0 -0.0 and 0 made two jobs with different keys.
  b = a;
  a.theta0 = 0.0;
  b.theta0 = -0.0;
  EXPECT_EQ(a.key(), b.key());
  json z = tiny_sweep("z", {50});
  z["theta0"] = {0.0, -0.0};
  EXPECT_THROW(sweep_from_json(z), std::invalid_argument);  // the same point twice
}

// Issue 17: the Reynolds controller and the tank bottom are part of a job's identity (they change
// its physics), present in its params only when on, so a job stored before them keeps its key.
TEST(Sweep, ReynoldsControlIsPartOfTheIdentityAndOldJobsKeepTheirs) {
  const auto on = sweep_from_json(tiny_sweep("c", {50})).jobs().at(0);
  EXPECT_TRUE(on.re_control);
  EXPECT_TRUE(on.tank_bottom);
  EXPECT_TRUE(on.scene_parameters(0).re_control);
  json d = tiny_sweep("c", {50});
  d["re_control"] = false;
  const auto off = sweep_from_json(d).jobs().at(0);
  EXPECT_FALSE(off.re_control);
  EXPECT_NE(on.key(), off.key());
  EXPECT_EQ(json::parse(off.params()).count("re_control"), 0u);
  // A job as stored before issue 17 (its params as 702ef51 wrote them): read back with neither
  // control, tank bottom nor perturbation, and written again to the same text, so the same key.
  const std::string legacy =
      R"({"collision":"mrt","d2":2.82,"deq":4.0,"istar":0.0286,"precision":"float","re":50.0,)"
      R"("steps":300,"theta0":60.0,"trajectory_every":10,"u_ref":0.04})";
  const auto back = job_from_params(legacy);
  EXPECT_FALSE(back.re_control);
  EXPECT_FALSE(back.tank_bottom);
  EXPECT_FALSE(back.perturbation.any());
  EXPECT_EQ(back.params(), legacy);
  EXPECT_FALSE(back.scene_parameters(0).re_control);
  EXPECT_EQ(job_from_params(on.params()).key(), on.key());
}

// Issue 17: the release perturbation (default tilt 0.5 deg, seed 1) is part of the identity;
// a stored job without one had none.
TEST(Sweep, ThePerturbationIsPartOfTheIdentityAndReadsBack) {
  const auto base = sweep_from_json(tiny_sweep("p", {50})).jobs().at(0);
  EXPECT_DOUBLE_EQ(base.perturbation.tilt, 0.5);
  EXPECT_EQ(base.perturbation.seed, 1);
  EXPECT_DOUBLE_EQ(base.scene_parameters(0).perturbation.tilt, 0.5);
  json d = tiny_sweep("p", {50});
  d["perturbation"] = {{"tilt", 0.5}, {"seed", 2}};
  const auto other = sweep_from_json(d).jobs().at(0);
  EXPECT_NE(base.key(), other.key());
  EXPECT_EQ(job_from_params(other.params()).perturbation.seed, 2);
  EXPECT_EQ(job_from_params(other.params()).key(), other.key());
  d["perturbation"] = {{"tilt", 0}};
  const auto none = sweep_from_json(d).jobs().at(0);
  EXPECT_EQ(json::parse(none.params()).count("perturbation"), 0u);
  EXPECT_FALSE(job_from_params(none.params()).perturbation.any());
  d["perturbation"] = {{"tilt", 11}};
  try {
    sweep_from_json(d);
    ADD_FAILURE() << "a tilt of 11 degrees was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.perturbation.tilt"), std::string::npos) << e.what();
  }
}

// The bodies' interpolation is a sweep key (the thin pair at Re 255 runs at d_eq 16 only with
// the linear rule): it reaches the job's scene and its identity, and the default, the paper's
// quadratic rule, leaves a job's params, and so every stored key, as they were.
TEST(Sweep, TheInterpolationIsPartOfTheIdentityAndReachesTheScene) {
  const auto base = sweep_from_json(tiny_sweep("i", {50})).jobs().at(0);
  EXPECT_EQ(json::parse(base.params()).count("interpolation"), 0u);
  EXPECT_EQ(base.scene_parameters(0).fidelity.interpolation,
            settler::coupling::Interpolation::quadratic);
  json d = tiny_sweep("i", {50});
  d["fidelity"]["interpolation"] = "linear";
  const auto lin = sweep_from_json(d).jobs().at(0);
  EXPECT_NE(base.key(), lin.key());
  EXPECT_EQ(json::parse(lin.params()).at("interpolation"), "linear");
  const auto back = job_from_params(lin.params());
  EXPECT_EQ(back.key(), lin.key());
  const auto scene = settler::scene::two_disk_scene(back.scene_parameters(0));
  EXPECT_EQ(scene.fidelity.interpolation, settler::coupling::Interpolation::linear);
  // The verify fidelity inherits it unless it names its own.
  d["verify"] = {{"deq", 6}};
  const auto two = sweep_from_json(d).jobs();
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].fidelity.interpolation, settler::coupling::Interpolation::linear);
  d["verify"] = {{"deq", 6}, {"interpolation", "quadratic"}};
  EXPECT_EQ(sweep_from_json(d).jobs()[1].fidelity.interpolation,
            settler::coupling::Interpolation::quadratic);
  // A preset sets the paper's rule, as it sets collision and precision; a key beside it wins.
  d["verify"] = {{"preset", "finer"}};
  EXPECT_EQ(sweep_from_json(d).jobs()[1].fidelity.interpolation,
            settler::coupling::Interpolation::quadratic);
  d["verify"] = {{"preset", "finer"}, {"interpolation", "linear"}};
  EXPECT_EQ(sweep_from_json(d).jobs()[1].fidelity.interpolation,
            settler::coupling::Interpolation::linear);
  d["fidelity"]["interpolation"] = "cubic";
  try {
    sweep_from_json(d);
    ADD_FAILURE() << "interpolation cubic was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.fidelity.interpolation"), std::string::npos)
        << e.what();
  }
}

// Early ends (issue 16): least and confidence reach the job (the daemon rebuilds each job from
// its stored parameters) and its identity; a sweep without them keeps its old keys.
TEST(Sweep, EarlyEndsArePartOfTheIdentityAndReachTheJob) {
  const auto base = sweep_from_json(tiny_sweep("e", {50})).jobs().at(0);
  EXPECT_EQ(json::parse(base.params())["until_settled"].count("least"), 0u);
  json d = tiny_sweep("e", {50});
  d["until_settled"] = {{"cap", 2.5}, {"least", 0.5}, {"confidence", 0.7}};
  const auto early = sweep_from_json(d).jobs().at(0);
  EXPECT_NE(base.key(), early.key());
  const auto back = job_from_params(early.params());
  EXPECT_DOUBLE_EQ(back.until_settled.least, 0.5);
  EXPECT_DOUBLE_EQ(back.until_settled.confidence, 0.7);
  EXPECT_DOUBLE_EQ(back.scene_parameters(0).until_settled.least, 0.5);
  EXPECT_EQ(back.key(), early.key());
  d["until_settled"] = {{"cap", 2.5}, {"least", 0.1}};
  try {
    sweep_from_json(d);
    ADD_FAILURE() << "least 0.1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("until_settled.least"), std::string::npos) << e.what();
  }
}

// Issue 20: run.steps 1.5 ran as 1 step although the schema says integer.
TEST(Sweep, IntegersAreIntegersNeverTruncated) {
  for (const char* field : {"steps", "checkpoint_every", "trajectory_every"}) {
    json d = tiny_sweep("i", {50});
    d["run"] = {{field, 1.5}};
    try {
      sweep_from_json(d);
      ADD_FAILURE() << field << " 1.5 was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("sweep.run.") + field), std::string::npos)
          << e.what();
    }
    d["run"] = {{field, 200.0}};  // an integral value written as a float is that integer
    EXPECT_NO_THROW(sweep_from_json(d)) << field;
  }
  json d = tiny_sweep("i", {50});
  d["threads"] = 2.5;
  EXPECT_THROW(sweep_from_json(d), std::invalid_argument);
}

TEST(Store, ASecondCampaignSharesThePointsItHasInCommon) {
  const auto dir = scratch("dedupe");
  Store store(dir / "s.db");
  const auto a = store.submit(sweep_from_json(tiny_sweep("a", {30, 60})));
  EXPECT_EQ(a.new_jobs, 2);
  EXPECT_EQ(a.existing_jobs, 0);
  json d = tiny_sweep("b", {60, 90});
  d["priority"] = 5;
  const auto b = store.submit(sweep_from_json(d));
  EXPECT_EQ(b.new_jobs, 1);
  EXPECT_EQ(b.existing_jobs, 1);
  EXPECT_EQ(store.jobs().size(), 3u);
  EXPECT_EQ(store.jobs("a").size(), 2u);
  EXPECT_EQ(store.jobs("b").size(), 2u);
  // The shared job takes the higher priority and is claimed first.
  const auto first = store.claim(2, 0);
  ASSERT_TRUE(first);
  EXPECT_DOUBLE_EQ(first->re, 60);
  // The same name twice is refused, and nothing of the second attempt is stored.
  EXPECT_THROW(store.submit(sweep_from_json(tiny_sweep("a", {120}))), std::invalid_argument);
  EXPECT_EQ(store.jobs().size(), 3u);
  EXPECT_EQ(count(store.db_for_tests(), "SELECT COUNT(*) FROM campaigns"), 2);
}

TEST(Store, AResultIsStoredExactlyOnce) {
  const auto dir = scratch("once");
  Store store(dir / "s.db");
  store.submit(sweep_from_json(tiny_sweep("a", {30})));
  const auto j = store.claim(1, 0);
  ASSERT_TRUE(j);
  EXPECT_EQ(j->attempts, 1);
  EXPECT_FALSE(store.claim(1, 0));  // nothing else queued
  const json result = {
      {"status", "done"},
      {"pattern", 4},
      {"contact_regime", "single"},
      {"re_measured", 31.5},
      {"steps", 300},
      {"seconds", 1.5},
      {"classification", {{"confidence", {{"pattern", 0.8}, {"contact_regime", 1.0}}}}}};
  store.finish(j->id, done_with(result));
  store.finish(j->id, done_with(result));  // a second report changes nothing
  EXPECT_EQ(store.job(j->id)->state, settler::orchestrator::JobState::done);
  EXPECT_EQ(count(store.db_for_tests(), "SELECT COUNT(*) FROM results"), 1);
  EXPECT_EQ(count(store.db_for_tests(), "SELECT COUNT(*) FROM events WHERE state = 'done'"), 1);
  const json r = to_json(store.results());
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0]["pattern"], 4);
  EXPECT_EQ(r[0]["contact_regime"], "single");
  EXPECT_DOUBLE_EQ(r[0]["pattern_confidence"].get<double>(), 0.8);
  EXPECT_TRUE(r[0]["re_on_target"].is_null());  // the result does not say
}

// Issue 17: whether a run landed on its target Re is in the result rows and the CSV export.
TEST(Store, WhetherARunLandedOnItsTargetIsInTheRowsAndTheExport) {
  const auto dir = scratch("on-target");
  Store store(dir / "s.db");
  store.submit(sweep_from_json(tiny_sweep("a", {30, 60})));
  for (bool on : {true, false}) {
    const auto j = store.claim(1, 0);
    ASSERT_TRUE(j);
    store.finish(
        j->id,
        done_with({{"status", "done"},
                   {"re_measured", on ? 30.5 : 66.0},
                   {"re_target", on ? 30 : 60},
                   {"re_on_target", on},
                   {"scene_hash", on ? "00000000000000aa" : "00000000000000bb"},
                   {"code", {{"version", "0.1.0"}, {"commit", on ? "abc123" : "abc123-dirty"}}}}));
  }
  const auto rows = store.results();
  const json r = to_json(rows);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0]["re_on_target"], true);
  EXPECT_EQ(r[1]["re_on_target"], false);
  EXPECT_EQ(r[0]["commit"], "abc123");
  EXPECT_EQ(r[1]["scene_hash"], "00000000000000bb");
  // Issue 40: a row from a dirty tree says that no commit rebuilds it.
  EXPECT_EQ(r[0]["rebuildable"], true);
  EXPECT_EQ(r[1]["rebuildable"], false);
  // Each exported row names its fidelity, the code and the scene behind it.
  const std::string csv = settler::orchestrator::results_csv(rows);
  EXPECT_NE(csv.find(",re_on_target,deq,coarse_deq,resolution,commit,scene_hash,classifier_version,"
                     "rebuildable\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",true,4.0,,,abc123,00000000000000aa,0,true\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",false,4.0,,,abc123-dirty,00000000000000bb,0,false\n"), std::string::npos)
      << csv;
}

// Issue 36: a refined run's row carries d_eq at the bodies and its coarse level's beside it,
// in both exports, and reads back from either.
TEST(Store, ARefinedRowCarriesTheDeqAtTheBodiesAndTheCoarseOne) {
  using settler::orchestrator::ResultRow;
  ResultRow row;
  row.job = 7;
  row.status = settler::orchestrator::JobState::done;
  // As the store keeps a refined job's identity: the coarse level's d_eq and the levels.
  row.params = {{"deq", 16.0}, {"refine_levels", 2}};
  EXPECT_EQ(row.deq(), 32.0);
  EXPECT_EQ(row.coarse_deq(), 16.0);
  const std::string csv = settler::orchestrator::results_csv({row});
  EXPECT_NE(csv.find(",32.0,16.0,"), std::string::npos) << csv;
  // A CSV export's row has no params: its columns say the same.
  const auto back = settler::orchestrator::result_rows_from_json(
      json::array({{{"job", 7}, {"status", "done"}, {"deq", 32.0}, {"coarse_deq", 16.0}}}), "r");
  EXPECT_EQ(back.at(0).deq(), 32.0);
  EXPECT_EQ(back.at(0).coarse_deq(), 16.0);
  ResultRow uniform;
  uniform.params = {{"deq", 12.0}};
  EXPECT_FALSE(uniform.coarse_deq().has_value());
}

TEST(BuildInfo, OnlyACleanCommitIsRebuildable) {
  EXPECT_TRUE(settler::rebuildable_commit("676be9e1c2ab"));
  EXPECT_FALSE(settler::rebuildable_commit("676be9e1c2ab-dirty"));
  EXPECT_FALSE(settler::rebuildable_commit("unknown"));
  EXPECT_FALSE(settler::rebuildable_commit(""));
  EXPECT_TRUE(settler::rebuildable_commit("v0.1.0-3-g676be9e"));  // a described tag is a commit
  // The daemon says so at start, naming the commit; nothing for a clean one.
  EXPECT_EQ(settler::orchestrator::provenance_warning("676be9e1c2ab"), "");
  const std::string w = settler::orchestrator::provenance_warning("676be9e1c2ab-dirty");
  EXPECT_NE(w.find("uncommitted changes (676be9e1c2ab-dirty)"), std::string::npos) << w;
  EXPECT_NE(settler::orchestrator::provenance_warning("unknown").find("outside a git checkout"),
            std::string::npos);
}

TEST(Store, FailuresAreRetriedUpToTheCapInterruptionsAreNot) {
  const auto dir = scratch("retry");
  Store store(dir / "s.db");
  json d = tiny_sweep("a", {30});
  d["max_failures"] = 2;
  store.submit(sweep_from_json(d));
  Outcome killed;
  killed.kind = settler::orchestrator::AttemptEnd::killed;
  killed.signal = 9;
  Outcome drained;
  drained.kind = settler::orchestrator::AttemptEnd::interrupted;
  drained.exit_code = 4;
  auto j = store.claim(1, 0);
  store.finish(j->id, drained);
  EXPECT_EQ(store.job(j->id)->state, settler::orchestrator::JobState::queued);
  EXPECT_EQ(store.job(j->id)->failures, 0);
  j = store.claim(1, 0);
  store.finish(j->id, killed);
  EXPECT_EQ(store.job(j->id)->state, settler::orchestrator::JobState::queued);
  EXPECT_EQ(store.job(j->id)->failures, 1);
  j = store.claim(1, 0);
  store.finish(j->id, killed);
  EXPECT_EQ(store.job(j->id)->state, settler::orchestrator::JobState::failed);
  EXPECT_EQ(store.job(j->id)->attempts, 3);
  EXPECT_FALSE(store.claim(1, 0));
  // retry puts it back with its failures forgotten; a done job cannot be retried.
  EXPECT_TRUE(store.retry(j->id));
  EXPECT_EQ(store.job(j->id)->state, settler::orchestrator::JobState::queued);
  j = store.claim(1, 0);
  store.finish(j->id, done_with({{"status", "done"}}));
  EXPECT_FALSE(store.retry(j->id));
  EXPECT_EQ(count(store.db_for_tests(), "SELECT COUNT(*) FROM attempts"), 4);
}

TEST(Store, CancelAQueuedJobNowARunningOneWhenItsWorkerStops) {
  const auto dir = scratch("cancel");
  Store store(dir / "s.db");
  store.submit(sweep_from_json(tiny_sweep("a", {30, 60})));
  const auto running = store.claim(1, 0);
  const auto queued = store.jobs("", settler::orchestrator::JobState::queued).at(0);
  EXPECT_TRUE(store.request_cancel(queued.id));
  EXPECT_EQ(store.job(queued.id)->state, settler::orchestrator::JobState::cancelled);
  EXPECT_TRUE(store.request_cancel(running->id));
  EXPECT_EQ(store.job(running->id)->state, settler::orchestrator::JobState::running);
  EXPECT_TRUE(store.job(running->id)->cancel_requested);
  Outcome drained;
  drained.kind = settler::orchestrator::AttemptEnd::interrupted;
  store.finish(running->id, drained);
  EXPECT_EQ(store.job(running->id)->state, settler::orchestrator::JobState::cancelled);
  EXPECT_FALSE(store.request_cancel(running->id));  // nothing left to cancel
  EXPECT_THROW(store.cancel_campaign("nope"), std::invalid_argument);
}

TEST(Store, ANightlyWindowHoldsItsJobsOutsideIt) {
  const auto dir = scratch("window");
  Store store(dir / "s.db");
  json d = tiny_sweep("night", {30});
  d["window"] = {{"start", "22:00"}, {"end", "06:00"}};
  store.submit(sweep_from_json(d));
  EXPECT_FALSE(store.claim(1, 12 * 60));  // noon: outside
  const auto j = store.claim(1, 23 * 60);
  ASSERT_TRUE(j);
  EXPECT_TRUE(store.out_of_window(3 * 60).empty());  // 03:00 is inside (across midnight)
  EXPECT_EQ(store.out_of_window(7 * 60), std::vector<std::int64_t>{j->id});
  DayWindow w{22 * 60, 6 * 60};
  EXPECT_TRUE(w.contains(0));
  EXPECT_FALSE(w.contains(6 * 60));
}

TEST(Store, ACorruptedDatabaseFileIsAClearError) {
  const auto dir = scratch("corrupt");
  {
    std::ofstream f(dir / "settler.db");
    f << std::string(8192, 'x');
  }
  try {
    Store s(dir / "settler.db");
    FAIL();
  } catch (const DbError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("settler.db"), std::string::npos) << w;
    EXPECT_NE(w.find("not a database"), std::string::npos) << w;
  }
}

TEST(Store, AReadOnlyStateDirectoryIsAClearError) {
  // A mount left behind by an earlier run that stopped half-way would make the scratch fail.
  ::umount((fs::temp_directory_path() / "settler-test-store" / "readonly" / "state").c_str());
  const auto dir = scratch("readonly");
  const fs::path ro = dir / "state";
  fs::create_directories(ro);
  bool mounted = false;
  if (::geteuid() == 0) {
    // root writes through permissions: a read-only file system is what stops it.
    mounted = ::mount("none", ro.c_str(), "tmpfs", MS_RDONLY, "size=1m") == 0;
    if (!mounted) GTEST_SKIP() << "root without mount(2): cannot make a read-only directory";
  } else {
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  }
  try {
    prepare_state_directory(ro);
    ADD_FAILURE() << "a read-only state directory was accepted";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(ro.string()), std::string::npos) << w;
    EXPECT_TRUE(w.find("not writable") != std::string::npos ||
                w.find("cannot create") != std::string::npos)
        << w;
  }
  EXPECT_THROW(Store(ro / "settler.db"), DbError);
  if (mounted) ::umount(ro.c_str());
}

TEST(Store, AFullDiskFailsTheSubmitWholeAndLeavesNoPartialRows) {
  const auto dir = scratch("full");
  {
    Store store(dir / "s.db");  // created with room to spare
  }
  // In a child limited to a small file size: a large submit must fail as one transaction.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of killing the process
    std::error_code ec;
    const auto wal = fs::file_size(dir / "s.db-wal", ec);
    const auto size = std::max<std::uintmax_t>(fs::file_size(dir / "s.db"), ec ? 0 : wal);
    rlimit lim{rlim_t(size + 64 * 1024), rlim_t(size + 64 * 1024)};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    int code = 1;
    try {
      Store store(dir / "s.db");
      store.submit(sweep_from_json(tiny_sweep("big", {{"from", 20}, {"to", 80}, {"count", 2000}})));
      std::fprintf(stderr, "child: the submit went through (limit %ju bytes)\n",
                   std::uintmax_t(lim.rlim_cur));
    } catch (const DbError& e) {
      const std::string w = e.what();
      code = (w.find("s.db") != std::string::npos &&
              (w.find("full") != std::string::npos || w.find("disk") != std::string::npos ||
               w.find("I/O") != std::string::npos))
                 ? 0
                 : 2;
      std::fprintf(stderr, "child saw: %s\n", w.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child saw another error: %s\n", e.what());
      code = 3;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the full disk was not reported as a database error";
  Store store(dir / "s.db");
  EXPECT_EQ(count(store.db_for_tests(), "SELECT COUNT(*) FROM campaigns"), 0);
  EXPECT_EQ(count(store.db_for_tests(), "SELECT COUNT(*) FROM jobs"), 0);
  // And the store still works once there is room.
  EXPECT_EQ(store.submit(sweep_from_json(tiny_sweep("small", {30}))).new_jobs, 1);
}

// A finished result row at (I*, Re), theta0 60, d2 2.82, for the refinement tests.
static json finished_row(double istar, double re) {
  return {{"istar", istar}, {"re", re}, {"theta0", 60.0}, {"d2", 2.82}, {"status", "done"}};
}

TEST(Refine, ProposesPointsBetweenNeighboursThatDisagree) {
  json results = json::array();
  auto add = [&](double i, double re, json pattern, const char* contact) {
    json r = finished_row(i, re);
    r["pattern"] = pattern;
    r["contact_regime"] = contact;
    results.push_back(r);
  };
  add(0.01, 100, 1, "enduring");
  add(0.01, 400, 2, "multiple");
  add(0.1, 100, 1, "enduring");
  add(0.1, 400, 1, "enduring");
  const auto p = propose_refinement(result_rows_from_json(results));
  // Only between (0.01, 100)-(0.01, 400) and (0.01, 400)-(0.1, 400).
  ASSERT_EQ(p.size(), 2u);
  std::set<std::pair<double, double>> got;
  for (const auto& q : p) got.insert({q.istar, q.re});
  EXPECT_TRUE(got.count({0.01, 200}));
  EXPECT_TRUE(got.count({0.03162, 400}));
  const json sweep = refinement_sweep(p, tiny_sweep("base"), "base-refine-1");
  EXPECT_EQ(sweep["points"].size(), 2u);
  EXPECT_EQ(sweep["fidelity"]["deq"], 4);
  // An unclassified pattern takes no part in the pattern panel; its contact regime still
  // bounds the contact panel, so both proposals stand.
  results[1]["pattern"] = "unclassified";
  EXPECT_EQ(propose_refinement(result_rows_from_json(results)).size(), 2u);
  results[1]["contact_regime"] = "unclassified";
  EXPECT_TRUE(propose_refinement(result_rows_from_json(results)).empty());
}

// Issue 17: the README's default campaign had contact regimes single at Re 50 and none at
// Re 120 (I* 0.0286) and no patterns; refine answered "nothing to refine".
TEST(Refine, EachPanelIsRefinedOnItsOwnLabels) {
  json results = json::array();
  for (auto [re, contact] : {std::pair{20.0, "single"}, {50.0, "single"}, {120.0, "none"}})
    results.push_back({{"istar", 2.86e-2},
                       {"re", re},
                       {"theta0", 60.0},
                       {"d2", 2.82},
                       {"status", "done"},
                       {"pattern", "unclassified"},
                       {"contact_regime", contact},
                       {"contact_confidence", 1.0}});
  const auto p = propose_refinement(result_rows_from_json(results));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].re, 77.46);
  EXPECT_NE(p[0].why.find("contact single"), std::string::npos) << p[0].why;
}

TEST(Refine, ProposalsAreRankedByHowUncertainTheFittedBoundaryIsThere) {
  // Two rows of I*: A below Re ~55, B above, and at (0.1, 1000) one A of low confidence
  // among the Bs. The boundary's two midpoints come first; the outlier's two last.
  json results = json::array();
  auto add = [&](double i, double re, int pattern, double confidence) {
    json r = finished_row(i, re);
    r["pattern"] = pattern;
    r["pattern_confidence"] = confidence;
    r["contact_regime"] = "unclassified";
    results.push_back(r);
  };
  for (double i : {0.01, 0.1})
    for (double re : {10.0, 30.0, 100.0, 300.0, 1000.0}) add(i, re, re < 55 ? 1 : 2, 0.9);
  results.back()["pattern"] = 1;
  results.back()["pattern_confidence"] = 0.3;
  const auto p = propose_refinement(result_rows_from_json(results));
  ASSERT_EQ(p.size(), 4u);
  for (int k : {0, 1}) EXPECT_DOUBLE_EQ(p[k].re, 54.77) << p[k].why;
  for (int k : {2, 3}) EXPECT_NE(p[k].re, 54.77) << p[k].why;
  // (Measured: 1.00 and 0.73 at the boundary, the outlier pulling the second; 0.12 and 0.04.)
  EXPECT_GT(p[1].uncertainty, 0.6);
  EXPECT_LT(p[2].uncertainty, 0.3);
  for (const auto& q : p) {
    EXPECT_GE(q.uncertainty, 0);
    EXPECT_LE(q.uncertainty, 1);
  }
  // Lower confidence, less pull: the outlier at full confidence makes its midpoints more
  // uncertain than at 0.3.
  results.back()["pattern_confidence"] = 1.0;
  const auto sure = propose_refinement(result_rows_from_json(results));
  double u_low = 0, u_sure = 0;
  for (const auto& q : p) u_low += q.re == 547.7 ? q.uncertainty : 0;
  for (const auto& q : sure) u_sure += q.re == 547.7 ? q.uncertainty : 0;
  EXPECT_GT(u_sure, u_low);
}

TEST(Sweep, FidelityPresetsSetTheKnobsAndKeysBesideThemWin) {
  json d = tiny_sweep("p", {30});
  d["fidelity"] = {{"preset", "fine"}};
  d.erase("run");  // the preset's own run length
  auto s = sweep_from_json(d);
  EXPECT_DOUBLE_EQ(s.base.deq, 12);
  EXPECT_EQ(s.base.fidelity.collision, settler::lattice::CollisionKind::mrt);
  // fine stores in 16 bits (ACCURACY.md: within 0.24 % of float's drag at d_eq 8-16).
  EXPECT_EQ(s.base.fidelity.precision, settler::lattice::Precision::half);
  EXPECT_DOUBLE_EQ(s.base.u_ref, 0.04);
  d["fidelity"] = {{"preset", "fine"}, {"deq", 10}, {"precision", "double"}};
  s = sweep_from_json(d);
  EXPECT_DOUBLE_EQ(s.base.deq, 10);
  EXPECT_EQ(s.base.fidelity.precision, settler::lattice::Precision::double_);
  d["fidelity"] = {{"preset", "sloppy"}};
  const std::string e = error_of(d);
  EXPECT_NE(e.find("fidelity.preset"), std::string::npos) << e;
  EXPECT_NE(e.find("survey, standard, fine, finer, paper"), std::string::npos) << e;
  // The thinnest disks cannot be surveyed at d_eq 6: refused before anything is queued.
  d = tiny_sweep("thin", {100});
  d["istar"] = {5.97e-3};
  d["fidelity"] = {{"preset", "survey"}};
  EXPECT_NE(error_of(d).find("raise d_eq"), std::string::npos) << error_of(d);
}

TEST(Estimate, APresetCostsItsCellUpdatesAtTheMeasuredSpeed) {
  const auto dir = scratch("estimate-presets");
  Store store(dir / "s.db");
  double seconds[2];
  int k = 0;
  for (const char* preset : {"survey", "standard"}) {
    json d = tiny_sweep(preset, {30, 60});
    d.erase("run");
    d["fidelity"] = {{"preset", preset}};
    const auto e = estimate(sweep_from_json(d), store, 2);
    seconds[k++] = e.seconds;
  }
  // Cells grow as d_eq^3 and the steps of a fall three domain heights long as d_eq: (8/6)^4.
  EXPECT_NEAR(seconds[1] / seconds[0], std::pow(8.0 / 6.0, 4), 0.05);
  // A preset in 16-bit storage (fine) does the same updates at kHalfSpeedup x the speed, as
  // `settler scene presets` costs it.
  json d = tiny_sweep("fine", {30});
  d.erase("run");
  d["fidelity"] = {{"preset", "fine"}};
  const auto half = estimate(sweep_from_json(d), store, 2);
  d["fidelity"] = {{"preset", "fine"}, {"precision", "float"}};
  const auto single = estimate(sweep_from_json(d), store, 2);
  EXPECT_DOUBLE_EQ(half.cell_updates, single.cell_updates);
  EXPECT_NEAR(half.seconds, single.seconds / kHalfSpeedup, 1e-9 * single.seconds);
}

TEST(Sweep, TheSchemaDocumentsExactlyTheFieldsTheReaderTakesAndTheExamplesRead) {
  std::ifstream in(SETTLER_SOURCE_DIR "/schema/sweep.schema.json");
  ASSERT_TRUE(in);
  const json schema = json::parse(in);
  for (const auto& [key, _] : schema["properties"].items()) {
    json d = tiny_sweep("s");
    d[key] = d.contains(key) ? d[key] : json(nullptr);
    EXPECT_EQ(error_of(d).find("unknown field"), std::string::npos) << key << ": " << error_of(d);
  }
  json d = tiny_sweep("s");
  d["not_in_the_schema"] = 1;
  EXPECT_NE(error_of(d).find("unknown field"), std::string::npos);
  for (const char* f : {"default-campaign.json", "night-sweep.json"}) {
    std::ifstream e(std::string(SETTLER_SOURCE_DIR "/examples/") + f);
    ASSERT_TRUE(e) << f;
    EXPECT_NO_THROW(sweep_from_json(json::parse(e))) << f;
  }
}

// Issue 37: every point of the paper's diagram is accepted, with the file's own fidelity (d_eq
// 12) and with the fine preset, the low-viscosity points (Re / d_eq above 40) through rr and the
// linear rule; refusing one would name it and its knob.
TEST(Sweep, EveryPointOfThePapersDiagramIsAcceptedWithItsOwnFidelityAndTheFinePreset) {
  for (const char* f : {"paper-diagram.json", "paper-diagram-verify.json"}) {
    std::ifstream e(std::string(SETTLER_SOURCE_DIR "/examples/") + f);
    ASSERT_TRUE(e) << f;
    json d = json::parse(e);
    EXPECT_NO_THROW(sweep_from_json(d)) << f;
    d["fidelity"] = {{"preset", "fine"}};
    try {
      const auto s = sweep_from_json(d);
      EXPECT_GE(s.jobs().size(), d["points"].size()) << f;
    } catch (const std::exception& x) {
      ADD_FAILURE() << f << " with the fine preset: " << x.what();
    }
  }
}

TEST(Sweep, TheCommittedSchemaIsTheOneTheReaderTablesGive) {
  std::ifstream in(SETTLER_SOURCE_DIR "/schema/sweep.schema.json");
  ASSERT_TRUE(in);
  EXPECT_EQ(json::parse(in), sweep_schema())
      << "run bash scripts/write-schemas.sh and commit schema/";
}

TEST(Sweep, RefusalsCarryTheirFieldAndKind) {
  // The web layer picks 400/409/413 from the kind and shows the field, never reading words.
  try {
    json d = tiny_sweep("x");
    d["fidelity"] = {{"deq", 2}};
    sweep_from_json(d);
    ADD_FAILURE() << "accepted";
  } catch (const settler::FieldError& e) {
    EXPECT_EQ(e.field(), "fidelity.deq");
    EXPECT_EQ(e.kind(), settler::ErrorKind::invalid);
    EXPECT_EQ(std::string(e.what()).rfind("sweep.fidelity.deq: ", 0), 0u) << e.what();
  }
  SweepLimits small;
  small.max_jobs = 1;
  try {
    sweep_from_json(tiny_sweep("s", {30, 60}), small);
    ADD_FAILURE() << "accepted";
  } catch (const settler::FieldError& e) {
    EXPECT_EQ(e.kind(), settler::ErrorKind::too_large);
  }
  const auto dir = scratch("kinds");
  Store store(dir / "s.db");
  store.submit(sweep_from_json(tiny_sweep("a", {30})));
  try {
    store.submit(sweep_from_json(tiny_sweep("a", {60})));
    ADD_FAILURE() << "accepted";
  } catch (const settler::FieldError& e) {
    EXPECT_EQ(e.kind(), settler::ErrorKind::conflict);
    EXPECT_EQ(e.field(), "name");
  }
}

TEST(Estimate, CellUpdatesOverTheMeasuredSpeed) {
  const auto dir = scratch("estimate");
  Store store(dir / "s.db");
  const auto sweep = sweep_from_json(tiny_sweep("a", {30, 60}));
  // No finished runs: the fallback speed; two jobs of 300 steps on the d_eq 4 box at once.
  auto e = estimate(sweep, store, 2);
  EXPECT_EQ(e.jobs, 2u);
  const double cells = 38.0 * 150 * 38;  // the paper's box at d_eq 4
  EXPECT_DOUBLE_EQ(e.cell_updates, 2 * cells * 300);
  EXPECT_DOUBLE_EQ(e.mlups_per_thread, kFallbackMlupsPerThread);
  EXPECT_EQ(e.concurrent_jobs, 2);
  EXPECT_NEAR(e.seconds, cells * 300 / (kFallbackMlupsPerThread * 1e6), 1e-9);
  // After runs finish, their speed: two results at 100 and 300 MLUPS on one thread each.
  store.submit(sweep);
  for (double mlups : {100.0, 300.0}) {
    const auto j = store.claim(2, 0);
    store.finish(j->id, done_with({{"status", "done"}, {"mlups", mlups}}));
  }
  e = estimate(sweep_from_json(tiny_sweep("b", {90})), store, 1);
  EXPECT_DOUBLE_EQ(e.mlups_per_thread, 200);
  EXPECT_NE(e.speed_source.find("2 finished"), std::string::npos);
  EXPECT_NEAR(e.seconds, cells * 300 / 200e6, 1e-9);
}

TEST(JobStates, TheNameTableHasEveryStateTheCountsHoldRoomFor) {
  const auto states = settler::orchestrator::enum_names(settler::orchestrator::JobState{}).values();
  ASSERT_EQ(states.size(), settler::orchestrator::kJobStates);
  for (std::size_t k = 0; k < states.size(); ++k) EXPECT_EQ(std::size_t(states[k]), k);
}

// Issue 17: a sweep's verify runs every point at a second, finer fidelity.
TEST(Verify, EveryPointIsQueuedAgainAtTheFinerFidelityWithItsRunLengthScaled) {
  json d = tiny_sweep("v", {30, 60});
  d["verify"] = {{"deq", 6}};
  const auto s = sweep_from_json(d);
  const auto jobs = s.jobs();
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_DOUBLE_EQ(jobs[0].deq, 4);
  EXPECT_DOUBLE_EQ(jobs[2].deq, 6);
  EXPECT_DOUBLE_EQ(jobs[2].re, jobs[0].re);
  EXPECT_EQ(jobs[2].steps, 450);  // 300 x 6 / 4: the same fall in d_eq
  EXPECT_EQ(jobs[2].trajectory_every, jobs[0].trajectory_every);
  EXPECT_NE(jobs[2].key(), jobs[0].key());
  // A preset sets what it sets; keys beside it win.
  d["verify"] = {{"preset", "fine"}, {"u_ref", 0.03}};
  const auto p = sweep_from_json(d).jobs();
  EXPECT_DOUBLE_EQ(p[2].deq, 12);
  EXPECT_DOUBLE_EQ(p[2].u_ref, 0.03);
  // Not finer: refused, naming the field.
  d["verify"] = {{"deq", 4}};
  EXPECT_NE(error_of(d).find("verify.deq"), std::string::npos) << error_of(d);
  d["verify"] = {{"bogus", 1}};
  EXPECT_NE(error_of(d).find("verify"), std::string::npos) << error_of(d);
}

TEST(Verify, ResultsSayWhetherAPointsLabelsAgreeAtBothResolutions) {
  const auto dir = scratch("verify");
  Store store(dir / "s.db");
  json d = tiny_sweep("v", {30, 60, 90});
  d["verify"] = {{"deq", 6}};
  ASSERT_EQ(store.submit(sweep_from_json(d)).new_jobs, 6);
  // Re 30: the same labels at both (stable); Re 60: the contact regime changes (unstable);
  // Re 90: only the coarse job finished (pending).
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(store.claim(8, 0));  // all running
  auto finish = [&](double re, double deq, int pattern, const char* regime) {
    for (const auto& j : store.jobs("v"))
      if (j.re == re && json::parse(j.params)["deq"] == deq) {
        store.finish(j.id, done_with({{"status", "done"},
                                      {"pattern", pattern},
                                      {"contact_regime", regime},
                                      {"re_measured", re}}));
      }
  };
  finish(30, 4, 4, "single");
  finish(30, 6, 4, "single");
  finish(60, 4, 4, "single");
  finish(60, 6, 4, "none");
  finish(90, 4, 2, "multiple");
  std::map<std::pair<double, double>, json> by;
  for (const auto& r : to_json(store.results("v"))) by[{r["re"], r["params"]["deq"]}] = r;
  ASSERT_EQ(by.size(), 5u);
  auto at = [&](double re, double deq) { return by[{re, deq}]; };
  EXPECT_EQ(at(30, 4)["resolution"]["state"], "stable");
  EXPECT_EQ(at(30, 6)["resolution"]["state"], "stable");
  EXPECT_EQ(at(60, 4)["resolution"]["state"], "unstable");
  EXPECT_EQ(at(60, 4)["resolution"]["pattern"], true);
  EXPECT_EQ(at(60, 4)["resolution"]["contact_regime"], false);
  EXPECT_EQ(at(90, 4)["resolution"]["state"], "pending");
  EXPECT_EQ(at(30, 4)["resolution"]["deq"], json({4.0, 6.0}));
  // A campaign without verify says nothing of resolution.
  store.submit(sweep_from_json(tiny_sweep("plain", {30})));
  for (const auto& r : store.results("plain")) EXPECT_FALSE(r.resolution.has_value());
  // The export says it too.
  const std::string csv = results_csv(store.results("v"));
  EXPECT_NE(csv.find(",deq,coarse_deq,resolution,"), std::string::npos);
  EXPECT_NE(csv.find(",4.0,,unstable,"), std::string::npos) << csv;
}

TEST(Status, LongCampaignNamesAreShownWholeAndRunningJobsWithTheirResolution) {
  const fs::path dir = scratch("status-names");
  Store store(dir / "settler.db");
  // One finished job of 100 s: the mean job length for the queued ones.
  store.submit(sweep_from_json(tiny_sweep("finished", {45})));
  const auto first = store.claim(1, 0);
  ASSERT_TRUE(first);
  // Resumed: its last attempt took 10 s, the whole job 1e4 steps x 1e3 cells at 0.1 MLUPS.
  store.finish(first->id, done_with({{"status", "done"},
                                     {"seconds", 10.0},
                                     {"steps", 10000},
                                     {"cells", 1000},
                                     {"mlups", 0.1}}));
  EXPECT_DOUBLE_EQ(store.mean_seconds().first, 100.0);
  // Two names that share their first 24 characters, which the table used to cut them to.
  store.submit(sweep_from_json(tiny_sweep("paper-diagram-verify-fig12", {30, 40, 50, 60})));
  store.submit(sweep_from_json(tiny_sweep("paper-diagram-verify-fig14-u06", {70})));
  const auto job = store.claim(1, 0);
  ASSERT_TRUE(job);
  // The running job's own progress file gives its remaining time (the store's mean knows
  // nothing of this job's size): 150 s.
  fs::create_directories(job_directory(dir, job->key));
  std::ofstream(job_directory(dir, job->key) / "progress.json") << json{
      {"step", 100},       {"steps", 450},  {"least_steps", 450},
      {"cap_steps", 1150}, {"mlups", 10.0}, {"eta_seconds", 150.0}}.dump();
  const json s = status(store, dir, 2);
  std::map<std::string, json> eta;
  for (const auto& c : s["campaigns"]) eta[c["campaign"]] = c["eta_seconds"];
  // Two slots: the running job holds one to 150 s; the three queued ones of 100 s take the
  // slot free first: 0-100, 100-200, 150-250.
  EXPECT_DOUBLE_EQ(eta["paper-diagram-verify-fig12"].get<double>(), 250.0);
  EXPECT_DOUBLE_EQ(eta["paper-diagram-verify-fig14-u06"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(eta["finished"].get<double>(), 0.0);
  ASSERT_EQ(s["running"].size(), 1u);
  EXPECT_EQ(s["running"][0]["deq"], 4);
  // Until settled, at most its cap: 1 050 steps left at 350 steps per 150 s.
  EXPECT_DOUBLE_EQ(s["running"][0]["eta_cap_seconds"].get<double>(), 450.0);
  const std::string table = status_table(s);
  EXPECT_NE(table.find("paper-diagram-verify-fig12 "), std::string::npos) << table;
  EXPECT_NE(table.find("paper-diagram-verify-fig14-u06 "), std::string::npos) << table;
  EXPECT_NE(table.find("d_eq"), std::string::npos) << table;
  EXPECT_NE(table.find("at most"), std::string::npos) << table;
  // The running row: job 2, I* 0.0286, Re 30, theta0, d2, then d_eq 4.
  const auto row = table.rfind("\n     2 ");
  ASSERT_NE(row, std::string::npos) << table;
  EXPECT_NE(table.substr(row).find("0.0286"), std::string::npos) << table;
  EXPECT_NE(table.substr(row).find("      4 "), std::string::npos) << table;
}

TEST(Sweep, AVerifyJobSharesTheSweepsReleaseKeysWhereverTheyAreWritten) {
  // The finer fidelity of `verify` changes the fidelity only: the release keys (Reynolds
  // control, tank bottom, perturbation, until-settled) are the sweep's, whichever order the
  // document writes them in. (The knob model's first version read verify before them, so its
  // jobs kept the defaults: another physics, another key, and no resolution pair.)
  for (const bool verify_first : {true, false}) {
    json d = tiny_sweep("v", {30});
    if (verify_first) d["verify"] = {{"deq", 6}};
    d["re_control"] = false;
    d["tank_bottom"] = false;
    d["perturbation"] = {{"tilt", 0}};
    d["until_settled"] = {{"cap", 0}};
    if (!verify_first) d["verify"] = {{"deq", 6}};
    const auto jobs = sweep_from_json(d).jobs();
    ASSERT_EQ(jobs.size(), 2u);
    for (const auto& j : jobs) {
      EXPECT_FALSE(j.re_control);
      EXPECT_FALSE(j.tank_bottom);
      EXPECT_FALSE(j.perturbation.any());
      EXPECT_FALSE(j.until_settled.on());
    }
    EXPECT_DOUBLE_EQ(jobs[1].deq, 6);
    // The same point: the identities differ in fidelity keys only.
    json a = json::parse(jobs[0].params()), b = json::parse(jobs[1].params());
    for (const auto& k : settler::scene::two_disk_fidelity_keys()) a.erase(k), b.erase(k);
    EXPECT_EQ(a, b);
  }
}

TEST(Sweep, APointAboveCellReynolds40RunsRrAndTheLinearRuleUnlessTheSweepNamesThem) {
  json d = {
      {"settler_sweep", 1},        {"name", "ops"},          {"istar", 0.137}, {"re", {30, 1000}},
      {"fidelity", {{"deq", 12}}}, {"verify", {{"deq", 16}}}};
  auto jobs = sweep_from_json(d).jobs();
  ASSERT_EQ(jobs.size(), 4u);
  for (const auto& j : jobs) {
    const bool high = j.re / j.deq > 40;
    const json id = json::parse(j.params());
    EXPECT_EQ(id.value("collision", ""), high ? "rr" : "mrt") << j.re;
    EXPECT_EQ(id.value("interpolation", "quadratic"), high ? "linear" : "quadratic") << j.re;
  }
  d["fidelity"]["collision"] = "mrt";
  for (const auto& j : sweep_from_json(d).jobs())
    EXPECT_EQ(json::parse(j.params()).value("collision", ""), "mrt") << j.re << " " << j.deq;
}
