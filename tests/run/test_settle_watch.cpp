// Run until settled (scene/until_settled.hpp, run/settle_watch.hpp): when a run may end, on
// scripted labels (the labeller reads only the last recorded step, so a replay from a truncated
// trajectory sees what the run saw), and in a real run that goes to its cap and resumes there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "body/shape.hpp"
#include "io/trajectory.hpp"
#include "run/run.hpp"
#include "run/settle_watch.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// A two-disk scene needing `steps`, with until_settled as given (no fluid is made here).
scene::Scene watched(std::int64_t steps, scene::UntilSettled u) {
  scene::TwoDiskParameters p;
  p.deq = 4;
  p.steps = steps;
  p.until_settled = u;
  return scene::two_disk_scene(p);
}

// A trajectory with a row at every step up to `last`.
io::Trajectory rows_up_to(std::int64_t last) {
  auto shape = std::make_shared<body::Cylinder>(4.0, 1.0);
  std::vector<body::RigidBody> bodies{body::RigidBody(shape, 1.2, {}),
                                      body::RigidBody(shape, 1.2, {})};
  io::Trajectory t({"trailing", "leading"});
  for (std::int64_t k = 1; k <= last; ++k) t.record(k, double(k), bodies, {{}, {}}, nullptr);
  return t;
}

// Labels by the last step recorded: {pattern, settled} from the script's entry at or before it,
// with both labels' confidence `confidence` (the classifier's scale, 0..1).
run::SettleWatch::Labeller script(std::map<std::int64_t, std::pair<int, bool>> at,
                                  double confidence = 0.5) {
  return [at, confidence](const io::Trajectory& t) {
    const std::int64_t k = t.bodies()[0].empty() ? 0 : t.bodies()[0].back().step;
    auto it = at.upper_bound(k);
    const auto [pattern, settled] = it == at.begin() ? std::pair{0, false} : std::prev(it)->second;
    return json{{"pattern", pattern},
                {"contact_regime", "single"},
                {"settled", settled},
                {"confidence", {{"pattern", confidence}, {"contact_regime", confidence + 0.1}}}};
  };
}

// Steps until the watch lets the run end (or its last step).
std::int64_t run_watch(run::SettleWatch& w, std::int64_t from = 1) {
  io::Trajectory t = rows_up_to(from - 1);
  auto shape = std::make_shared<body::Cylinder>(4.0, 1.0);
  std::vector<body::RigidBody> bodies{body::RigidBody(shape, 1.2, {}),
                                      body::RigidBody(shape, 1.2, {})};
  for (std::int64_t k = from; k <= w.last_step(); ++k) {
    t.record(k, double(k), bodies, {{}, {}}, nullptr);
    if (w.settled_at(k, t)) return k;
  }
  return w.last_step();
}

}  // namespace

TEST(UntilSettled, OffRunsExactlyItsSteps) {
  const auto s = watched(100, {});
  run::SettleWatch w(s, 100, script({{1, {4, true}}}));
  EXPECT_EQ(w.last_step(), 100);
  EXPECT_FALSE(w.due(90));
  EXPECT_EQ(run_watch(w), 100);
  EXPECT_EQ(w.report(100, run::RunStatus::done)["ended_by"], "steps");
}

TEST(UntilSettled, ARunSettledByItsStepsEndsThereAsAFixedLengthRunWould) {
  const auto s = watched(100, {2.5, 0.1});
  run::SettleWatch w(s, 100, script({{1, {4, true}}}));
  EXPECT_EQ(w.last_step(), 250);
  EXPECT_TRUE(w.due(90));  // one check before the steps, to compare with
  EXPECT_EQ(run_watch(w), 100);
  const auto r = w.report(100, run::RunStatus::done);
  EXPECT_EQ(r["ended_by"], "settled");
  ASSERT_EQ(r["checks"].size(), 2u);
  EXPECT_EQ(r["checks"][0]["step"], 90);
  EXPECT_EQ(r["cap_steps"], 250);
}

TEST(UntilSettled, ARunGoesOnUntilTwoChecksAgreeOnSettledLabels) {
  const auto s = watched(100, {2.5, 0.1});
  // Unsettled to step 139, settled on pattern 2 from 140, on 3 from 150: ends at 160.
  run::SettleWatch w(s, 100, script({{1, {2, false}}, {140, {2, true}}, {150, {3, true}}}));
  EXPECT_EQ(run_watch(w), 160);
  EXPECT_EQ(w.report(160, run::RunStatus::done)["ended_by"], "settled");
}

TEST(UntilSettled, LabelsThatNeverSettleRunToTheCapAndSaySo) {
  const auto s = watched(100, {2.5, 0.1});
  std::map<std::int64_t, std::pair<int, bool>> flip;
  for (std::int64_t k = 0; k <= 250; k += 10) flip[k] = {k % 20 ? 2 : 3, true};  // alternating
  run::SettleWatch w(s, 100, script(flip));
  EXPECT_EQ(run_watch(w), 250);
  const auto r = w.report(250, run::RunStatus::done);
  EXPECT_EQ(r["ended_by"], "cap");
  EXPECT_EQ(r["checks"].size(), 17u);  // 90, 100, ..., 250
  EXPECT_EQ(w.report(120, run::RunStatus::interrupted)["ended_by"], "interrupted");
}

TEST(UntilSettled, AResumedWatchReplaysItsChecksAndEndsWhereTheUninterruptedOneDid) {
  const auto s = watched(100, {2.5, 0.1});
  const auto labels = script({{1, {2, false}}, {170, {5, true}}});
  run::SettleWatch straight(s, 100, labels);
  const std::int64_t end = run_watch(straight);
  ASSERT_EQ(end, 180);
  run::SettleWatch resumed(s, 100, labels);
  resumed.replay(rows_up_to(175), 175);  // checkpoint at 175: checks 90..170 replayed
  EXPECT_EQ(run_watch(resumed, 176), end);
  EXPECT_EQ(resumed.report(end, run::RunStatus::done), straight.report(end, run::RunStatus::done));
}

// Review of issue 16: a run stopped at a check step drains before that check's end test; its
// resume must apply it, not run on past where the uninterrupted run ended.
TEST(UntilSettled, AResumeAtTheCheckThatEndsTheRunEndsThere) {
  const auto s = watched(100, {2.5, 0.1});
  const auto labels = script({{1, {2, false}}, {170, {5, true}}});
  run::SettleWatch straight(s, 100, labels);
  ASSERT_EQ(run_watch(straight), 180);
  run::SettleWatch resumed(s, 100, labels);
  EXPECT_TRUE(resumed.replay(rows_up_to(180), 180));
  EXPECT_EQ(resumed.report(180, run::RunStatus::done), straight.report(180, run::RunStatus::done));
  run::SettleWatch earlier(s, 100, labels);
  EXPECT_FALSE(earlier.replay(rows_up_to(175), 175));  // not a check step: the run goes on
}

TEST(UntilSettled, AWatchOfAScenesThatCannotBeLabelledKeepsItsLength) {
  auto s = watched(100, {2.5, 0.1});
  s.bodies.pop_back();
  run::SettleWatch w(s, 100);
  EXPECT_EQ(w.last_step(), 100);
  const auto r = w.report(100, run::RunStatus::done);
  EXPECT_EQ(r["ended_by"], "steps");
  EXPECT_NE(r["watch"].get<std::string>().find("two free disks"), std::string::npos) << r;
}

// Early ends (issue 16): with least 0.5 the checks start at 40 (one before 50, on the grid
// through steps); confident settled labels at 40 and 50 end the run at 50.
TEST(UntilSettled, ConfidentSettledLabelsEndARunEarly) {
  const auto s = watched(100, {2.5, 0.1, 0.5, 0.6});
  run::SettleWatch w(s, 100, script({{1, {4, true}}}, 0.8));
  EXPECT_TRUE(w.due(40));
  EXPECT_FALSE(w.due(30));
  EXPECT_EQ(run_watch(w), 50);
  const auto r = w.report(50, run::RunStatus::done);
  EXPECT_EQ(r["ended_by"], "settled early");
  EXPECT_EQ(r["least_steps"], 50);
  EXPECT_EQ(r["steps_requested"], 100);
  EXPECT_DOUBLE_EQ(r["checks"][1]["confidence"].get<double>(), 0.8);  // the smaller label's
}

TEST(UntilSettled, LabelsBelowTheConfidenceRunTheirStepsAndEndThereAsSettled) {
  const auto s = watched(100, {2.5, 0.1, 0.5, 0.6});
  run::SettleWatch w(s, 100, script({{1, {4, true}}}, 0.55));
  EXPECT_EQ(run_watch(w), 100);  // past steps the confidence is not asked for
  EXPECT_EQ(w.report(100, run::RunStatus::done)["ended_by"], "settled");
}

TEST(UntilSettled, AnEarlyEndNeedsTwoAgreeingChecksAtOrPastTheLeastSteps) {
  const auto s = watched(100, {2.5, 0.1, 0.5, 0.6});
  // Settled on 2 at 40, on 3 from 50: the two checks disagree at 50, agree at 60.
  run::SettleWatch a(s, 100, script({{1, {2, true}}, {50, {3, true}}}, 0.9));
  EXPECT_EQ(run_watch(a), 60);
  // Unsettled until 70: the first agreeing pair is 70, 80.
  run::SettleWatch b(s, 100, script({{1, {3, false}}, {70, {3, true}}}, 0.9));
  EXPECT_EQ(run_watch(b), 80);
  // Confident but never settled: to the cap.
  run::SettleWatch c(s, 100, script({{1, {3, false}}}, 0.9));
  EXPECT_EQ(run_watch(c), 250);
  EXPECT_EQ(c.report(250, run::RunStatus::done)["ended_by"], "cap");
}

TEST(UntilSettled, LeastStepsAreClampedToTwoChecksAndTheGridGoesThroughSteps) {
  EXPECT_EQ(scene::least_steps({2.5, 0.1, 0.2, 0.6}, 100), 20);
  EXPECT_EQ(scene::least_steps({2.5, 0.3, 0.2, 0.6}, 100), 60);  // two checks of 30
  EXPECT_EQ(scene::least_steps({0, 0.1, 0.2, 0.6}, 100), 100);   // off: exactly steps
  const auto s = watched(95, {2.5, 0.1, 0.5, 0.6});              // every 10 (9.5 rounded)
  run::SettleWatch w(s, 95, script({{1, {4, true}}}, 0.8));
  EXPECT_TRUE(w.due(95));
  EXPECT_TRUE(w.due(45));
  EXPECT_FALSE(w.due(50));
  EXPECT_EQ(run_watch(w), 55);  // checks 45, 55: the first at or past 48
  // Checks of 30 with the least at 60: 40, 70, 100 (the grid through steps, not 30, 60, 90).
  const auto t = watched(100, {2.5, 0.3, 0.2, 0.6});
  run::SettleWatch v(t, 100, script({{1, {4, true}}}, 0.1));
  EXPECT_TRUE(v.due(40));
  EXPECT_TRUE(v.due(100));
  EXPECT_FALSE(v.due(90));
  EXPECT_EQ(run_watch(v), 100);  // unconfident: settled at its steps, as with least 1
  // check_every above a half: the least is the steps, never more.
  EXPECT_EQ(scene::least_steps({2.5, 0.8, 0.5, 0.6}, 100), 100);
}

namespace {

// A real two-disk run of 40 steps in a 20 x 40 x 20 box (d_eq 4): too small to settle.
scene::Scene tiny_real_pair(scene::UntilSettled u) {
  scene::TwoDiskParameters p;
  p.deq = 4;
  p.steps = 40;
  p.trajectory_every = 1;
  p.checkpoint_every = 1000;
  p.until_settled = u;
  auto s = scene::two_disk_scene(p);
  s.shape = {20, 40, 20};
  for (auto& b : s.bodies) b.initial.position = body::Vec3(10, b.initial.position.y() - 100, 10);
  return s;
}

}  // namespace

// A real run: tiny, so its labels never settle; it goes to its cap, records the checks, and a
// run stopped past its steps resumes to the same end, bit for bit.
TEST(UntilSettled, ARealRunPastItsStepsResumesToTheSameEnd) {
  auto s = tiny_real_pair({2, 0.25});
  const fs::path root = fs::temp_directory_path() / "settler-test-until-settled";
  fs::remove_all(root);
  run::RunOptions o;
  o.progress = false;
  o.out = root / "straight";
  const auto a = run::run_scene(s, o);
  ASSERT_EQ(a.status, run::RunStatus::done) << a.message;
  EXPECT_EQ(a.steps, 80);
  EXPECT_EQ((*a.record.until_settled)["ended_by"], "cap");
  EXPECT_EQ((*a.record.until_settled)["checks"].size(), 6u);  // 30, 40, ..., 80
  EXPECT_EQ(a.record.steps_requested, 40);
  // Stopped at step 60, past its steps (checkpointed there, as a signal does): resumed, it
  // replays its checks from the trajectory and ends where the uninterrupted run did.
  o.out = root / "resumed";
  o.stop_at = 60;
  const auto b1 = run::run_scene(s, o);
  ASSERT_EQ(b1.status, run::RunStatus::interrupted) << b1.message;
  o.stop_at = 0;
  o.resume = true;
  const auto b2 = run::run_scene(s, o);
  ASSERT_EQ(b2.status, run::RunStatus::done) << b2.message;
  EXPECT_EQ(b2.record.resumed_from, 60);
  EXPECT_EQ(b2.steps, a.steps);
  EXPECT_EQ((*b2.record.until_settled)["checks"], (*a.record.until_settled)["checks"]);
  const auto ta = io::Trajectory::read(root / "straight" / "trajectory.h5");
  const auto tb = io::Trajectory::read(o.out / "trajectory.h5");
  ASSERT_EQ(ta.bodies()[1].size(), tb.bodies()[1].size());
  EXPECT_EQ(ta.bodies()[1].back().pose.position, tb.bodies()[1].back().pose.position);
}

// The same tiny real run allowed to end early: its labels are not settled, so it does not; the
// checks start earlier (from 10: one before 20 on the grid through 40) and, because checks only
// read, its trajectory is the one of the run without early ends, to the bit.
TEST(UntilSettled, ARealRunAllowedToEndEarlyOnlyChecksEarlier) {
  auto s = tiny_real_pair({2, 0.25, 0.5, 0.0});
  const fs::path root = fs::temp_directory_path() / "settler-test-early-end";
  fs::remove_all(root);
  run::RunOptions o;
  o.progress = false;
  o.out = root / "early";
  const auto a = run::run_scene(s, o);
  ASSERT_EQ(a.status, run::RunStatus::done) << a.message;
  const auto& u = (*a.record.until_settled);
  EXPECT_EQ(u["least_steps"], 20);
  EXPECT_EQ(u["checks"][0]["step"], 10);
  ASSERT_FALSE(u["checks"][0]["settled"].get<bool>()) << "a deq 4 run settled: pick another";
  EXPECT_EQ(u["ended_by"], "cap");
  s.until_settled.least = 1;
  o.out = root / "fixed";
  const auto b = run::run_scene(s, o);
  ASSERT_EQ(b.status, run::RunStatus::done) << b.message;
  EXPECT_EQ(b.steps, a.steps);
  const auto ta = io::Trajectory::read(root / "early" / "trajectory.h5");
  const auto tb = io::Trajectory::read(root / "fixed" / "trajectory.h5");
  ASSERT_EQ(ta.bodies()[1].size(), tb.bodies()[1].size());
  EXPECT_EQ(ta.bodies()[1].back().pose.position, tb.bodies()[1].back().pose.position);
}
