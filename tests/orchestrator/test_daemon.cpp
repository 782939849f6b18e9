// The daemon with real processes and a real database file: the `settler` binary as daemon and
// as workers. kill -9 of the daemon in the middle of a campaign, then a restart, ends with every
// job done exactly once; kill -9 of a worker makes its job resume from its checkpoint; SIGTERM
// drains; a campaign's window pauses and resumes its jobs; cancel stops a running job; a
// diverging job is stored as diverged and the daemon goes on.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "analysis/classifier.hpp"
#include "daemon.hpp"
#include "store.hpp"
#include "wait_for.hpp"

using namespace settler::orchestrator;
namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

extern char** environ;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "settler-test-daemon" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Jobs of the smallest paper set-up (d_eq 4, 212 k cells): `steps` take about steps / 900 s
// on one core here.
fs::path write_sweep(const fs::path& dir, const std::string& name, json re, int steps,
                     int checkpoint_every, json extra = json::object()) {
  json d = {{"settler_sweep", 1},
            {"name", name},
            {"istar", {2.86e-2}},
            {"re", re},
            {"fidelity", {{"deq", 4}}},
            // Jobs of a fixed length (a tiny run would never settle and go on to its cap).
            {"until_settled", {{"cap", 0}}},
            {"run",
             {{"steps", steps}, {"checkpoint_every", checkpoint_every}, {"trajectory_every", 20}}}};
  d.update(extra);
  const fs::path p = dir / (name + ".json");
  std::ofstream(p) << d.dump();
  return p;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  static const std::string bin = SETTLER_BINARY;
  argv.push_back(const_cast<char*>(bin.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  posix_spawn(&pid, bin.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int run_settler(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = spawn(args, log);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using settler::test::wait_for;

int count(Store& s, const std::string& sql) {
  Statement st(s.db_for_tests(), sql.c_str());
  return st.step() ? int(st.integer(0)) : -1;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

int exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(Daemon, KillNineOfTheDaemonMidCampaignThenARestartRunsEveryJobExactlyOnce) {
  const auto dir = scratch("kill-daemon");
  const auto state = dir / "state";
  const auto sweep = write_sweep(dir, "six", {20, 30, 40, 50, 60, 70}, 2000, 400);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0)
      << file_text(dir / "cli.log");
  pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "2", "--port", "0"}, dir / "serve.log");
  {
    Store store(state / "settler.db");
    // In the middle: one job done, others running with a checkpoint.
    ASSERT_TRUE(wait_for(
        [&] {
          return count(store, "SELECT COUNT(*) FROM jobs WHERE state = 'done'") >= 1 &&
                 count(store, "SELECT COUNT(*) FROM jobs WHERE state = 'running'") >= 1;
        },
        120s))
        << file_text(dir / "serve.log");
    std::this_thread::sleep_for(1s);
  }
  ::kill(daemon, SIGKILL);
  exit_code(daemon);
  // Its workers drain on their own (SIGTERM from the dying parent): none keeps running.
  daemon =
      spawn({"serve", "--state", state.string(), "--cores", "2", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for(
      [&] { return count(store, "SELECT COUNT(*) FROM jobs WHERE state = 'done'") == 6; }, 240s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0);
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM results"), 6);
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM results WHERE status = 'done'"), 6);
  // Exactly once: one 'done' event per job, and every result is a full run.
  EXPECT_EQ(count(store, "SELECT COUNT(DISTINCT job_id) FROM events WHERE state = 'done'"), 6);
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM events WHERE state = 'done'"), 6);
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM results WHERE steps = 2000"), 6);
  // The jobs cut off by the kill went on from their checkpoints.
  EXPECT_GE(count(store, "SELECT COUNT(*) FROM attempts WHERE resumed = 1"), 1)
      << file_text(dir / "serve.log");
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM jobs WHERE failures > 0"), 0);
}

TEST(Daemon, KillNineOfAWorkerResumesItsJobFromTheCheckpoint) {
  const auto dir = scratch("kill-worker");
  const auto state = dir / "state";
  const auto sweep = write_sweep(dir, "one", {40}, 3000, 300);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  std::int64_t worker = 0;
  ASSERT_TRUE(wait_for(
      [&] {
        const auto j = store.job(1);
        if (!j || !j->pid || !fs::exists(state / "jobs" / j->key / "checkpoint.h5")) return false;
        worker = *j->pid;
        return true;
      },
      120s))
      << file_text(dir / "serve.log");
  ::kill(pid_t(worker), SIGKILL);
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::done; }, 180s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGTERM);
  exit_code(daemon);
  const auto j = *store.job(1);
  EXPECT_EQ(j.attempts, 2);
  EXPECT_EQ(j.failures, 1);
  EXPECT_EQ(count(store, "SELECT resumed FROM attempts WHERE number = 2"), 1);
  EXPECT_EQ(count(store, "SELECT signal FROM attempts WHERE number = 1"), SIGKILL);
  const json result = json::parse(file_text(state / "jobs" / j.key / "result.json"));
  EXPECT_TRUE(result["resumed_from"].is_number()) << result.dump();
  EXPECT_EQ(result["steps"], 3000);
}

TEST(Daemon, SigtermDrainsTheWorkersAndRequeuesTheirJobs) {
  const auto dir = scratch("drain");
  const auto state = dir / "state";
  const auto sweep = write_sweep(dir, "long", {40}, 100000, 500);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for(
      [&] {
        const auto j = store.job(1);
        return j && j->pid && fs::exists(state / "jobs" / j->key / "progress.json");
      },
      60s));
  // A second daemon on the same state directory is refused while the first runs.
  EXPECT_EQ(run_settler({"serve", "--state", state.string(), "--port", "0"}, dir / "second.log"),
            2);
  EXPECT_NE(file_text(dir / "second.log").find("another settler serve"), std::string::npos);
  // status shows the running job with its progress.
  ASSERT_EQ(run_settler({"status", "--state", state.string()}, dir / "status.log"), 0);
  EXPECT_NE(file_text(dir / "status.log").find("/100000"), std::string::npos)
      << file_text(dir / "status.log");
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0) << file_text(dir / "serve.log");
  const auto j = *store.job(1);
  EXPECT_EQ(j.state, settler::orchestrator::JobState::queued);
  EXPECT_EQ(j.failures, 0);
  EXPECT_TRUE(fs::exists(state / "jobs" / j.key / "checkpoint.h5"));
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM attempts WHERE outcome = 'interrupted'"), 1);
}

TEST(Daemon, ACampaignWindowPausesItsJobsOutsideAndResumesThemInside) {
  const auto dir = scratch("window");
  const auto state = dir / "state";
  std::atomic<int> minute{23 * 60};
  DaemonOptions o;
  o.state = state;
  o.settler_binary = SETTLER_BINARY;
  o.cores = 1;
  o.log = false;
  o.minute_of_day = [&] { return minute.load(); };
  Daemon daemon(o);
  json d = json::parse(file_text(write_sweep(
      dir, "night", {40}, 4000, 300, {{"window", {{"start", "22:00"}, {"end", "06:00"}}}})));
  daemon.store().submit(sweep_from_json(d));
  std::thread loop([&] { daemon.run(); });
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for(
      [&] {
        const auto j = store.job(1);
        return j && j->pid && fs::exists(state / "jobs" / j->key / "checkpoint.h5");
      },
      60s));
  minute = 8 * 60;  // morning: outside the window
  ASSERT_TRUE(wait_for(
      [&] { return store.job(1)->state == settler::orchestrator::JobState::queued; }, 60s));
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(store.job(1)->state, settler::orchestrator::JobState::queued);  // and not started again
  minute = 22 * 60 + 30;
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::done; }, 120s));
  Daemon::request_stop();
  loop.join();
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM attempts WHERE outcome = 'interrupted'"), 1);
  EXPECT_EQ(count(store, "SELECT resumed FROM attempts WHERE number = 2"), 1);
}

// Issue 38, 7: cancelling the campaign of a running job took ~45 s and logged "outside its
// campaign's window; draining" 222 times: the worker was sent SIGTERM at every pass and wrote a
// checkpoint first (of a big lattice: the 45 s). A cancelled job's worker is stopped at once
// (SIGKILL: no checkpoint for a job nobody resumes), and said so once.
TEST(Daemon, CancellingACampaignEndsItsRunningJobWithinSecondsAndSaysSoOnce) {
  const auto dir = scratch("cancel-campaign");
  const auto state = dir / "state";
  // No periodic checkpoint within the test: one written at the cancel is the drain's.
  const auto slow = write_sweep(dir, "slow", {50}, 100000, 90000);
  ASSERT_EQ(run_settler({"submit", slow.string(), "--state", state.string()}, dir / "cli.log"), 0);
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "2", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for([&] { return store.job(1)->pid.has_value(); }, 60s));
  std::this_thread::sleep_for(1s);  // the worker is stepping
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(
      run_settler({"cancel", "--campaign", "slow", "--state", state.string()}, dir / "cli.log"), 0)
      << file_text(dir / "cli.log");
  ASSERT_TRUE(wait_for(
      [&] { return store.job(1)->state == settler::orchestrator::JobState::cancelled; }, 60s))
      << file_text(dir / "serve.log");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ::kill(daemon, SIGTERM);
  exit_code(daemon);
  EXPECT_LT(seconds, 5.0);
  const std::string log = file_text(dir / "serve.log");
  const auto count = [&](const std::string& phrase) {
    std::size_t n = 0;
    for (std::size_t at = 0; (at = log.find(phrase, at)) != std::string::npos; at += phrase.size())
      ++n;
    return n;
  };
  const std::size_t lines =
      count("job 1: outside its campaign's window") + count("job 1: cancelled; stopping");
  EXPECT_EQ(lines, 1u) << log;
  // Stopped, not drained: no checkpoint was written for a job nobody will resume.
  EXPECT_FALSE(fs::exists(job_directory(state, store.job(1)->key) / "checkpoint.h5"));
}

TEST(Daemon, CancelStopsARunningJobAndExportListsTheResults) {
  const auto dir = scratch("cancel");
  const auto state = dir / "state";
  const auto sweep = write_sweep(dir, "mix", {30, 40}, 300, 100);
  const auto slow = write_sweep(dir, "slow", {50}, 100000, 1000, {{"priority", 10}});
  ASSERT_EQ(run_settler({"submit", slow.string(), "--state", state.string()}, dir / "cli.log"), 0);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "2", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for([&] { return store.job(1)->pid.has_value(); }, 60s));
  ASSERT_EQ(run_settler({"cancel", "1", "--state", state.string()}, dir / "cli.log"), 0);
  ASSERT_TRUE(wait_for(
      [&] {
        return store.job(1)->state == settler::orchestrator::JobState::cancelled &&
               store.job(2)->state == settler::orchestrator::JobState::done &&
               store.job(3)->state == settler::orchestrator::JobState::done;
      },
      120s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGTERM);
  exit_code(daemon);
  // Refused actions exit 2 and say why.
  EXPECT_EQ(run_settler({"cancel", "2", "--state", state.string()}, dir / "refused.log"), 2);
  EXPECT_NE(file_text(dir / "refused.log").find("job 2 is done"), std::string::npos);
  EXPECT_EQ(run_settler({"retry", "1", "--state", state.string()}, dir / "cli.log"), 0);
  EXPECT_EQ(store.job(1)->state, settler::orchestrator::JobState::queued);
  ASSERT_EQ(run_settler({"export", "--state", state.string(), "--out", (dir / "r.csv").string()},
                        dir / "cli.log"),
            0);
  const std::string csv = file_text(dir / "r.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;  // header + two results
  EXPECT_NE(csv.find("contact_regime"), std::string::npos);
  // The text diagram: the retried job is queued ('.'), the two finished ones carry a contact
  // regime letter.
  ASSERT_EQ(run_settler({"diagram", "--state", state.string()}, dir / "diagram.log"), 0);
  const std::string grid = file_text(dir / "diagram.log");
  EXPECT_NE(grid.find("I* \\ Re"), std::string::npos) << grid;
  EXPECT_NE(grid.find("     ."), std::string::npos) << grid;
  // The daemon printed it when its queue ran dry, and the agreement with the paper (issue 17:
  // what the README's main job ends with).
  const std::string log = file_text(dir / "serve.log");
  EXPECT_NE(log.find("queue idle"), std::string::npos);
  EXPECT_NE(log.find("agreement with the paper"), std::string::npos) << log;
  EXPECT_NE(log.find("contact regimes:"), std::string::npos) << log;
}

TEST(Daemon, ADivergingJobIsRecordedAsDivergedAndTheDaemonGoesOn) {
  // The hard-case suite's coaxial release (AR 0.1, Re 255, theta0 0, d_eq 8) diverges at step
  // 2480 (docs/ACCURACY.md); the sweep validation only warns about it, so it is queued.
  const auto dir = scratch("diverging");
  const auto state = dir / "state";
  json coaxial = {{"settler_sweep", 1},
                  {"name", "coaxial"},
                  {"istar", {5.97e-3}},
                  {"re", {255}},
                  {"theta0", {0}},
                  // The documented case exactly: no perturbation (a tilt breaks the coaxial
                  // symmetry whose loss diverges), gravity as the builder sets it, no tank.
                  {"perturbation", {{"tilt", 0}}},
                  {"re_control", false},
                  {"tank_bottom", false},
                  {"fidelity", {{"preset", "standard"}}},
                  {"run", {{"steps", 3000}, {"checkpoint_every", 1000}, {"trajectory_every", 20}}}};
  std::ofstream(dir / "coaxial.json") << coaxial.dump();
  const auto after = write_sweep(dir, "after", {30}, 200, 100);
  for (const auto& s : {dir / "coaxial.json", after})
    ASSERT_EQ(run_settler({"submit", s.string(), "--state", state.string()}, dir / "cli.log"), 0)
        << file_text(dir / "cli.log");
  pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  const bool ended = wait_for(
      [&] {
        return count(store, "SELECT COUNT(*) FROM jobs WHERE state IN ('done', 'diverged')") == 2;
      },
      240s);
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0) << file_text(dir / "serve.log");
  ASSERT_TRUE(ended) << file_text(dir / "serve.log");
  const auto j = store.job(1);
  EXPECT_EQ(j->state, settler::orchestrator::JobState::diverged);
  EXPECT_NE(j->message.find("fluid: "), std::string::npos) << j->message;
  EXPECT_EQ(store.job(2)->state, settler::orchestrator::JobState::done);  // the next job ran on
  // The stored result says where and what, and holds nothing non-finite.
  Statement q(store.db_for_tests(), "SELECT result FROM results WHERE job_id = 1");
  ASSERT_TRUE(q.step());
  const std::string text = q.text(0);
  const json r = json::parse(text);
  EXPECT_TRUE(r["diverged_at"]["step"].is_number()) << text;
  EXPECT_EQ(r["diverged_at"]["part"], "fluid");
  EXPECT_TRUE(r["stability"]["max_fluid_speed"].is_number());
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(count(store, "SELECT COUNT(*) FROM jobs WHERE failures > 0"), 0);
}

// Issue 20: the daemon exited when the disk filled during a job ("database or disk is full"
// while recording the worker's failure). The state directory here is a small tmpfs filled up
// mid-job: the daemon stays up, reports the problem (settler status, GET /api/v1/health),
// claims nothing, and when space returns resumes the job from its checkpoint, with no failure
// counted.
TEST(Daemon, AFullDiskDuringAJobLeavesTheDaemonUpAndItRecoversWhenSpaceReturns) {
  // (Per process: a second run of the suite beside this one must not find this tmpfs mounted.)
  const auto dir = scratch("disk-full-" + std::to_string(::getpid()));
  const auto state = dir / "state";
  fs::create_directories(state);
  if (std::system(("mount -t tmpfs -o size=120m tmpfs '" + state.string() + "'").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  struct Unmount {
    fs::path p;
    ~Unmount() {
      if (std::system(("umount -l '" + p.string() + "'").c_str()) != 0) {
      }
    }
  } unmount{state};
  const auto sweep = write_sweep(dir, "full", {40}, 20000, 2000);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0)
      << file_text(dir / "cli.log");
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for(
      [&] {
        const auto j = store.job(1);
        return j && j->state == settler::orchestrator::JobState::running &&
               fs::exists(state / "jobs" / j->key / "checkpoint.h5");
      },
      120s))
      << file_text(dir / "serve.log");
  // Fill the disk (dd stops at ENOSPC).
  const fs::path filler = state / "filler";
  if (std::system(
          ("dd if=/dev/zero of='" + filler.string() + "' bs=1M count=400 2>/dev/null").c_str()) !=
      0) {
  }
  ASSERT_TRUE(wait_for(
      [&] {
        run_settler({"status", "--state", state.string()}, dir / "status.log");
        return file_text(dir / "status.log").find("storage: ") != std::string::npos;
      },
      90s))
      << file_text(dir / "serve.log");
  EXPECT_EQ(::kill(daemon, 0), 0) << "the daemon exited";
  // The HTTP health check says so too.
  const std::string log = file_text(dir / "serve.log");
  const auto at = log.find("http://127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << log;
  const int port = std::stoi(log.substr(at + 17));
  const std::string health_cmd = "curl -s http://127.0.0.1:" + std::to_string(port) +
                                 "/api/v1/health > '" + (dir / "health.json").string() + "'";
  ASSERT_EQ(std::system(health_cmd.c_str()), 0);
  const json health = json::parse(file_text(dir / "health.json"));
  EXPECT_EQ(health["ok"], false) << health.dump();
  EXPECT_TRUE(health["storage"].is_object()) << health.dump();
  EXPECT_EQ(health["claiming_jobs"], false);
  // (The daemon says so as soon as the room is gone: the worker meets the full disk only at its
  // next checkpoint, and its exit is recorded once there is room.)
  const auto worker = store.job(1)->pid;
  ASSERT_TRUE(worker);
  ASSERT_TRUE(wait_for(
      [&] {
        const std::string stat = file_text("/proc/" + std::to_string(*worker) + "/stat");
        const auto close = stat.rfind(')');
        return stat.empty() || (close != std::string::npos && stat.substr(close + 2, 1) == "Z");
      },
      90s))
      << file_text(dir / "serve.log");
  // Space returns: the job resumes and finishes, no failure counted.
  fs::remove(filler);
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::done; }, 240s))
      << file_text(dir / "serve.log");
  EXPECT_EQ(store.job(1)->failures, 0);
  EXPECT_NE(file_text(dir / "serve.log").find("writes succeed again"), std::string::npos);
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0);
  const json result = json::parse(file_text(state / "jobs" / store.job(1)->key / "result.json"));
  EXPECT_EQ(result["steps"], 20000);
  EXPECT_TRUE(result["resumed_from"].is_number()) << result.dump();
}

// Issue 20: with the daemon on one core the submit estimate said "2 at once" (it divided by
// this machine's cores); it now divides by the running daemon's --cores.
TEST(Daemon, TheEstimateUsesTheRunningDaemonsCores) {
  const auto dir = scratch("estimate-cores");
  const auto state = dir / "state";
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  ASSERT_TRUE(wait_for(
      [&] { return file_text(dir / "serve.log").find("cores") != std::string::npos; }, 30s));
  const auto sweep = write_sweep(dir, "two", {20, 30}, 100, 50,
                                 {{"window", {{"start", "00:00"}, {"end", "00:01"}}}});
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0)
      << file_text(dir / "cli.log");
  EXPECT_NE(file_text(dir / "cli.log").find(", 1 at once"), std::string::npos)
      << file_text(dir / "cli.log");
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0);
}

// Issue 20: a failed job's message mixed in the previous attempt's last log line (the tail of
// the whole log.txt, which every attempt appends to). A job whose scene cannot be read fails
// twice; its message holds the error once.
TEST(Daemon, AFailedJobsMessageIsItsLastAttemptsOwn) {
  const auto dir = scratch("failed-message");
  const auto state = dir / "state";
  const auto sweep = write_sweep(dir, "broken", {40}, 100, 50, {{"max_failures", 2}});
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  std::string key;
  {
    Store store(state / "settler.db");
    key = store.job(1)->key;
  }
  fs::create_directories(state / "jobs" / key);
  std::ofstream(state / "jobs" / key / "scene.json") << "{\"settler_scene\": 1, oops";
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::failed; }, 60s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGTERM);
  exit_code(daemon);
  const auto j = *store.job(1);
  EXPECT_EQ(j.attempts, 2);
  std::size_t n = 0;
  for (std::size_t at = 0; (at = j.message.find("not valid JSON", at)) != std::string::npos; ++at)
    ++n;
  EXPECT_EQ(n, 1u) << j.message;
  const std::string log = file_text(state / "jobs" / key / "log.txt");
  EXPECT_GE(std::count(log.begin(), log.end(), '\n'), 2);  // both attempts wrote there
}

namespace {

// A tmpfs of `size` mounted on `dir` for this test alone, unmounted at the end.
struct SmallDisk {
  fs::path dir;
  bool mounted = false;
  SmallDisk(fs::path d, const std::string& size) : dir(std::move(d)) {
    fs::create_directories(dir);
    mounted =
        std::system(("mount -t tmpfs -o size=" + size + " tmpfs '" + dir.string() + "'").c_str()) ==
        0;
  }
  ~SmallDisk() {
    if (mounted && std::system(("umount -l '" + dir.string() + "'").c_str()) != 0) {
    }
  }
};

json health_of(const fs::path& serve_log, const fs::path& out) {
  const std::string log = file_text(serve_log);
  const auto at = log.find("http://127.0.0.1:");
  if (at == std::string::npos) return json();
  const std::string cmd =
      "curl -s http://127.0.0.1:" + std::to_string(std::stoi(log.substr(at + 17))) +
      "/api/v1/health > '" + out.string() + "'";
  if (std::system(cmd.c_str()) != 0) return json();
  return json::parse(file_text(out), nullptr, false);
}

}  // namespace

// Issue 38, 8: `settler serve` started after a kill -9 on a full disk exited with rc 2 (settling
// the last daemon's running job wrote to a store that had no room). It starts now, says why in
// its log and /health, and settles the job once space returns.
TEST(Daemon, AStartOnAFullDiskAfterAKillWaitsForSpaceAndSaysWhy) {
  const auto dir = scratch("full-restart-" + std::to_string(::getpid()));
  SmallDisk disk(dir / "state", "120m");
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const auto state = disk.dir;
  const auto sweep = write_sweep(dir, "full", {40}, 20000, 2000);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(wait_for(
      [&] {
        const auto j = store.job(1);
        return j && j->state == settler::orchestrator::JobState::running &&
               fs::exists(state / "jobs" / j->key / "checkpoint.h5");
      },
      120s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGKILL);
  exit_code(daemon);
  const fs::path filler = state / "filler";
  if (std::system(
          ("dd if=/dev/zero of='" + filler.string() + "' bs=1M count=400 2>/dev/null").c_str()) !=
      0) {
  }
  daemon = spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"},
                 dir / "serve2.log");
  json health;
  ASSERT_TRUE(wait_for(
      [&] {
        health = health_of(dir / "serve2.log", dir / "health.json");
        return health.is_object() && health.value("ok", true) == false;
      },
      60s))
      << file_text(dir / "serve2.log");
  EXPECT_EQ(::kill(daemon, 0), 0) << "the daemon exited: " << file_text(dir / "serve2.log");
  EXPECT_EQ(health["claiming_jobs"], false) << health.dump();
  EXPECT_NE(file_text(dir / "serve2.log").find("storage: "), std::string::npos);
  fs::remove(filler);
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::done; }, 240s))
      << file_text(dir / "serve2.log");
  EXPECT_EQ(store.job(1)->failures, 0);
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0);
}

// Issue 38, 8: below 64 MiB free, jobs stayed queued forever while /health said ok and the log
// was silent. Both say why now, and the queue moves once there is room.
TEST(Daemon, TooLittleRoomForAJobIsSaidAndTheQueueMovesOnceThereIsRoom) {
  const auto dir = scratch("low-room-" + std::to_string(::getpid()));
  SmallDisk disk(dir / "state", "32m");
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const auto state = disk.dir;
  const auto sweep = write_sweep(dir, "low", {40}, 200, 100);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "1", "--port", "0"}, dir / "serve.log");
  json health;
  ASSERT_TRUE(wait_for(
      [&] {
        health = health_of(dir / "serve.log", dir / "health.json");
        return health.is_object() && health.value("ok", true) == false;
      },
      60s))
      << file_text(dir / "serve.log");
  EXPECT_NE(health.dump().find("MiB free"), std::string::npos) << health.dump();
  EXPECT_NE(file_text(dir / "serve.log").find("under the 64 MiB a job needs"), std::string::npos)
      << file_text(dir / "serve.log");
  Store store(state / "settler.db");
  EXPECT_EQ(store.job(1)->state, settler::orchestrator::JobState::queued);
  ASSERT_EQ(std::system(("mount -o remount,size=200m '" + state.string() + "'").c_str()), 0);
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::done; }, 120s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0);
}

// Issue 39, 2: a classifier change is an edit in engine/analysis/ and one verb, not a rerun of
// the campaign. A store whose labels come from an older classifier (here made so: version 0 and
// other labels written over a finished run's) is relabelled from the runs' trajectories; the
// version is stored; nothing else of the row or the job changes; a second pass finds nothing.
TEST(Reclassify, RelabelsTheResultsOfAnOlderClassifierAndNothingElse) {
  const auto dir = scratch("reclassify");
  const auto state = dir / "state";
  const auto sweep = write_sweep(dir, "relabel", {40}, 6000, 2000);
  ASSERT_EQ(run_settler({"submit", sweep.string(), "--state", state.string()}, dir / "cli.log"), 0);
  const pid_t daemon =
      spawn({"serve", "--state", state.string(), "--cores", "2", "--port", "0"}, dir / "serve.log");
  Store store(state / "settler.db");
  ASSERT_TRUE(
      wait_for([&] { return store.job(1)->state == settler::orchestrator::JobState::done; }, 120s))
      << file_text(dir / "serve.log");
  ::kill(daemon, SIGTERM);
  EXPECT_EQ(exit_code(daemon), 0);
  const json fresh = to_json(store.results())[0];
  EXPECT_EQ(fresh["classifier_version"], settler::analysis::kClassifierVersion);
  const auto row = [&](const char* sql) {
    Statement st(store.db_for_tests(), sql);
    st.step();
    return std::string(st.text(0));
  };
  const std::string untouched_sql =
      "SELECT status || '|' || re_measured || '|' || steps || '|' || seconds || '|' || "
      "ingested_at || '|' || json_extract(result, '$.re_on_target') || '|' || "
      "json_extract(result, '$.scene_hash') FROM results";
  const std::string untouched = row(untouched_sql.c_str());
  const std::string job_before =
      row("SELECT state || '|' || attempts || '|' || failures || '|' || finished_at FROM jobs");
  Statement(store.db_for_tests(),
            "UPDATE results SET classifier_version = 0, pattern = 7, contact_regime = 'enduring', "
            "pattern_confidence = 0.99, result = json_set(result, '$.pattern', 7, "
            "'$.contact_regime', 'enduring', '$.classification.classifier_version', 0)")
      .run();
  ASSERT_EQ(run_settler({"reclassify", "--state", state.string()}, dir / "relabel.log"), 0)
      << file_text(dir / "relabel.log");
  const std::string out = file_text(dir / "relabel.log");
  EXPECT_NE(out.find("reclassified 1 of 1"), std::string::npos) << out;
  EXPECT_NE(out.find("1 label(s) moved"), std::string::npos) << out;
  EXPECT_NE(out.find("pattern 7 (0.99), enduring ->"), std::string::npos) << out;
  const json now = to_json(store.results())[0];
  for (const char* k : {"pattern", "contact_regime", "pattern_confidence", "contact_confidence",
                        "classifier_version", "re_measured", "steps", "key"})
    EXPECT_EQ(now[k], fresh[k]) << k;
  EXPECT_EQ(row(untouched_sql.c_str()), untouched);
  EXPECT_EQ(row("SELECT state || '|' || attempts || '|' || failures || '|' || finished_at FROM "
                "jobs"),
            job_before);
  EXPECT_EQ(row("SELECT json_extract(result, '$.classification.classifier_version') FROM results"),
            std::to_string(settler::analysis::kClassifierVersion));
  EXPECT_EQ(row("SELECT json_extract(result, '$.pattern') = pattern FROM results"), "1");
  // Nothing is older now: a second pass relabels nothing (--all would take them all again).
  ASSERT_EQ(run_settler({"reclassify", "--state", state.string()}, dir / "again.log"), 0);
  EXPECT_NE(file_text(dir / "again.log").find("reclassified 0 of 0"), std::string::npos)
      << file_text(dir / "again.log");
  ASSERT_EQ(run_settler({"reclassify", "--state", state.string(), "--all"}, dir / "all.log"), 0);
  EXPECT_NE(file_text(dir / "all.log").find("reclassified 1 of 1"), std::string::npos);
  EXPECT_NE(file_text(dir / "all.log").find("0 label(s) moved"), std::string::npos);
}
