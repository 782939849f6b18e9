// The Slurm executor against a real one-node Slurm cluster (munge, slurmctld, slurmd on
// loopback, started here by tests/orchestrator/slurm_cluster.sh and stopped afterwards): a
// small sweep completes through Slurm with trajectories identical to the local executor's;
// cancel ends a running job as cancelled; a daemon restart mid-campaign re-attaches and
// submits nothing twice; a hostile state path (quotes, $(), a newline) reaches no shell.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "daemon.hpp"
#include "io/trajectory.hpp"
#include "slurm_executor.hpp"
#include "store.hpp"
#include "wait_for.hpp"

using namespace settler::orchestrator;
namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

struct Cluster {
  fs::path dir;
  bool up = false;
  Cluster() {
    dir = fs::temp_directory_path() / "settler-test-slurm" / "cluster";
    const auto c = run_program({"bash", SETTLER_SLURM_CLUSTER, "start", dir.string()});
    up = c.code == 0;
    if (up) ::setenv("SLURM_CONF", (dir / "slurm.conf").c_str(), 1);
    log = c.out;
  }
  ~Cluster() { run_program({"bash", SETTLER_SLURM_CLUSTER, "stop", dir.string()}); }
  std::string log;
};

Cluster& cluster() {
  static Cluster c;
  return c;
}

json sweep(const std::string& name, json re, int steps) {
  return {{"settler_sweep", 1},
          {"name", name},
          {"istar", {2.86e-2}},
          {"re", re},
          {"fidelity", {{"deq", 4}}},
          {"until_settled", {{"cap", 0}}},  // a fixed length
          {"run", {{"steps", steps}, {"checkpoint_every", 200}, {"trajectory_every", 20}}}};
}

using settler::test::wait_for;

DaemonOptions options(const fs::path& state, const std::string& executor) {
  DaemonOptions o;
  o.state = state;
  o.settler_binary = SETTLER_BINARY;
  o.cores = 2;
  o.log = false;
  o.executor = executor;
  o.slurm.completion_log = (cluster().dir / "log" / "jobcomp.txt").string();
  o.slurm.poll_seconds = 0.3;
  return o;
}

// A fresh state directory for one test.
fs::path fresh_state(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "settler-test-slurm" / name;
  fs::remove_all(p);
  return p;
}

// A slurm daemon on a fresh state directory, serving in a thread from construction (after
// queueing `first`) until stop() or the end of the scope.
struct Serving {
  Serving(const std::string& name, const Sweep& first)
      : state(fresh_state(name)), d(options(state, "slurm")) {
    d.store().submit(first);
    loop = std::thread([this] { d.run(); });
  }
  ~Serving() { stop(); }
  void stop() {
    if (!loop.joinable()) return;
    Daemon::request_stop();
    loop.join();
  }
  fs::path state;
  Daemon d;
  std::thread loop;
};

// Runs a daemon in a thread until `done` holds, then stops it.
void serve_until(DaemonOptions o, const std::function<bool(Store&)>& done,
                 const std::function<void(Daemon&)>& first = nullptr) {
  Daemon d(o);
  if (first) first(d);
  std::thread loop([&] { d.run(); });
  Store s(o.state / "settler.db");
  const bool ok = wait_for([&] { return done(s); }, 240s);
  Daemon::request_stop();
  loop.join();
  ASSERT_TRUE(ok) << "the campaign did not finish";
}

int count(Store& s, const std::string& sql) {
  Statement st(s.db_for_tests(), sql.c_str());
  return st.step() ? int(st.integer(0)) : -1;
}

}  // namespace

TEST(SlurmExecutor, ScriptsQuoteEveryArgumentAndOptionsAreAllowListed) {
  EXPECT_EQ(shell_quote("a'b"), "'a'\\''b'");
  EXPECT_NO_THROW(validate_sbatch_option("--mem=4G"));
  EXPECT_NO_THROW(validate_sbatch_option("--exclusive"));
  for (const char* bad : {"--wrap=rm -rf /", "--mem=4G;ls", "--output=/etc/passwd", "--qos=$(x)"})
    EXPECT_THROW(validate_sbatch_option(bad), std::invalid_argument) << bad;
  // The completion log writes DerivedExitCode before ExitCode: each key is matched whole.
  const std::string comp = "JobId=12 JobState=FAILED DerivedExitCode=0:0 ExitCode=3:0 ";
  EXPECT_EQ(slurm_field(comp, "ExitCode"), "3:0");
  EXPECT_EQ(slurm_field(comp, "JobId"), "12");
  EXPECT_EQ(slurm_field(comp, "Restarts"), "");
  SlurmOptions o;
  o.partition = "debug; rm";
  EXPECT_THROW(validate(o), std::invalid_argument);
  SlurmExecutor e({});
  Launch l;
  l.job = 7;
  l.dir = "/tmp/it's $(here)\nnow";
  l.argv = {"/bin/settler", "run", "x y", "--resume"};
  const std::string s = e.batch_script(l);
  EXPECT_NE(s.find("'/tmp/it'\\''s $(here)\nnow'"), std::string::npos) << s;
  EXPECT_NE(s.find("exec '/bin/settler' 'run' 'x y' \"${resume[@]}\""), std::string::npos) << s;
}

TEST(SlurmExecutor, ASweepThroughSlurmMatchesTheLocalExecutorBitForBit) {
  ASSERT_TRUE(cluster().up) << cluster().log;
  const fs::path root = fs::temp_directory_path() / "settler-test-slurm" / "same";
  fs::remove_all(root);
  for (const char* kind : {"local", "slurm"}) {
    auto o = options(root / kind, kind);
    serve_until(
        o, [](Store& s) { return s.jobs("", settler::orchestrator::JobState::done).size() == 2; },
        [](Daemon& d) {
          d.store().submit(sweep_from_json(sweep("pair", {30, 60}, 400)));
        });
  }
  Store local(root / "local" / "settler.db"), slurm(root / "slurm" / "settler.db");
  for (std::int64_t id : {1, 2}) {
    const auto a = settler::io::Trajectory::read(job_directory(root / "local", local.job(id)->key) /
                                                 "trajectory.h5");
    const auto b = settler::io::Trajectory::read(job_directory(root / "slurm", slurm.job(id)->key) /
                                                 "trajectory.h5");
    ASSERT_EQ(a.bodies()[0].size(), b.bodies()[0].size());
    for (std::size_t k = 0; k < 2; ++k)
      for (std::size_t i = 0; i < a.bodies()[k].size(); ++i) {
        EXPECT_EQ(a.bodies()[k][i].pose.position, b.bodies()[k][i].pose.position);
        EXPECT_EQ(a.bodies()[k][i].hydro.force, b.bodies()[k][i].hydro.force);
      }
  }
  // The job really went through Slurm: its batch script and a Slurm job id.
  EXPECT_TRUE(fs::exists(job_directory(root / "slurm", slurm.job(1)->key) / "job.sbatch"));
}

TEST(SlurmExecutor, CancelEndsARunningJobAsCancelled) {
  ASSERT_TRUE(cluster().up) << cluster().log;
  Serving serving("cancel", sweep_from_json(sweep("long", {40}, 200000)));
  const fs::path state = serving.state;
  Store s(state / "settler.db");
  ASSERT_TRUE(wait_for(
      [&] {
        const auto j = s.job(1);
        return j->pid && fs::exists(job_directory(state, j->key) / "progress.json");
      },
      120s));
  s.request_cancel(1);
  const bool ok =
      wait_for([&] { return s.job(1)->state == settler::orchestrator::JobState::cancelled; }, 120s);
  serving.stop();
  ASSERT_TRUE(ok) << s.job(1)->state;
  EXPECT_TRUE(fs::exists(job_directory(state, s.job(1)->key) / "checkpoint.h5"));  // drained
}

TEST(SlurmExecutor, ADaemonKilledMidCampaignIsReattachedAndSubmitsNothingTwice) {
  ASSERT_TRUE(cluster().up) << cluster().log;
  // A hostile state path: quotes, $() and a newline; no shell may interpret it.
  const fs::path base = fs::temp_directory_path() / "settler-test-slurm";
  const fs::path state = base / "it's $(touch pwned)\nx";
  fs::remove_all(base / "pwned");
  fs::remove_all(state);
  prepare_state_directory(state);
  {
    Store s(state / "settler.db");
    s.submit(sweep_from_json(sweep("restart", {30, 50}, 3000)));
  }
  const std::vector<std::string> serve{"serve",
                                       "--state",
                                       state.string(),
                                       "--cores",
                                       "2",
                                       "--port",
                                       "0",
                                       "--executor",
                                       "slurm",
                                       "--slurm-poll",
                                       "0.3",
                                       "--slurm-completion-log",
                                       (cluster().dir / "log" / "jobcomp.txt").string()};
  auto spawn = [&] {
    std::vector<std::string> args{SETTLER_BINARY};
    args.insert(args.end(), serve.begin(), serve.end());
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      const int fd = ::open((base / "serve.log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      ::dup2(fd, 1), ::dup2(fd, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    return pid;
  };
  pid_t daemon = spawn();
  Store s(state / "settler.db");
  ASSERT_TRUE(wait_for([&] { return s.job(1)->pid && s.job(2)->pid; }, 60s));
  ::kill(daemon, SIGKILL);  // no drain: the Slurm jobs keep running without it
  ::waitpid(daemon, nullptr, 0);
  daemon = spawn();
  const bool ok =
      wait_for([&] { return s.jobs("", settler::orchestrator::JobState::done).size() == 2; }, 240s);
  ::kill(daemon, SIGTERM);
  ::waitpid(daemon, nullptr, 0);
  ASSERT_TRUE(ok) << "not finished";
  // Re-attached, not resubmitted: one attempt (one sbatch) per job, one result, one 'done'.
  EXPECT_EQ(count(s, "SELECT COUNT(*) FROM attempts"), 2);
  EXPECT_EQ(count(s, "SELECT COUNT(*) FROM results"), 2);
  EXPECT_EQ(count(s, "SELECT COUNT(*) FROM events WHERE state = 'done'"), 2);
  EXPECT_FALSE(fs::exists(base / "pwned"));
  EXPECT_FALSE(fs::exists(state / "pwned"));
  for (std::int64_t id : {1, 2})
    EXPECT_TRUE(fs::exists(job_directory(state, s.job(id)->key) / "result.json"));
}

TEST(SlurmExecutor, TheCapOnJobsInFlightHolds) {
  ASSERT_TRUE(cluster().up) << cluster().log;
  auto o = options(fresh_state("cap"), "slurm");
  o.max_jobs = 1;  // the cores (2) would allow two one-thread jobs
  int most = 0;
  serve_until(
      o,
      [&](Store& s) {
        const auto in_slurm = run_program({"squeue", "-h", "-n", "settler-1,settler-2,settler-3"});
        most = std::max(most, int(std::count(in_slurm.out.begin(), in_slurm.out.end(), '\n')));
        return s.jobs("", settler::orchestrator::JobState::done).size() == 3;
      },
      [](Daemon& d) {
        d.store().submit(sweep_from_json(sweep("cap", {30, 45, 60}, 400)));
      });
  EXPECT_EQ(most, 1);
}

namespace {

void cluster_do(const std::string& what) {
  const auto c = run_program({"bash", SETTLER_SLURM_CLUSTER, what, cluster().dir.string()});
  ASSERT_EQ(c.code, 0) << what << ": " << c.out;
}

std::string slurm_job(std::int64_t id) {
  return run_program({"scontrol", "-o", "show", "job", std::to_string(id)}).out;
}

}  // namespace

// Last: it stops and restarts the cluster's daemons.
TEST(SlurmExecutor, ANodeFailureRequeuesAndResumesAndAControllerRestartLosesNothing) {
  ASSERT_TRUE(cluster().up) << cluster().log;
  Serving serving("node-failure", sweep_from_json(sweep("node", {40}, 6000)));
  const fs::path state = serving.state;
  Store s(state / "settler.db");
  const fs::path dir = job_directory(state, s.job(1)->key);
  const bool checkpointed = wait_for([&] { return fs::exists(dir / "checkpoint.h5"); }, 120s);
  const std::int64_t slurm_id = s.job(1)->pid.value_or(0);
  // The node dies with its job: slurmd, the step daemon and the run, all SIGKILL.
  if (checkpointed) cluster_do("kill-node");
  const bool requeued = checkpointed && wait_for(
                                            [&] {
                                              const auto l = slurm_job(slurm_id);
                                              return slurm_field(l, "Restarts") == "1" &&
                                                     slurm_field(l, "JobState") == "PENDING";
                                            },
                                            120s);
  if (requeued) {
    cluster_do("start-node");
    // Slurm holds a requeued job ~120 s before it may start again; release it sooner, but not
    // before the returning node has been told to kill what is left of the first attempt: that
    // order goes to the job id, and would end a second attempt already started there.
    std::this_thread::sleep_for(3s);
    run_program({"scontrol", "update", "jobid=" + std::to_string(slurm_id), "StartTime=now"});
  }
  const bool restarted =
      requeued &&
      wait_for([&] { return slurm_field(slurm_job(slurm_id), "JobState") == "RUNNING"; }, 60s);
  // Now the controller goes away for a while (the run may finish meanwhile; slurmd keeps
  // its end until the controller is back). Its completion log holds the first attempt's
  // NODE_FAIL line: an executor that read it while the controller was unreachable would take
  // the job for dead and submit it again.
  if (restarted) {
    cluster_do("stop-controller");
    // Longer than scontrol's own ~9 s of retrying, so that the daemon's polls really fail.
    std::this_thread::sleep_for(12s);
    EXPECT_EQ(s.job(1)->state, settler::orchestrator::JobState::running);
    cluster_do("start-controller");
  }
  const bool ok =
      restarted &&
      wait_for([&] { return s.job(1)->state != settler::orchestrator::JobState::running; }, 180s);
  serving.stop();
  ASSERT_TRUE(checkpointed) << "no checkpoint was written";
  ASSERT_TRUE(requeued) << "Slurm did not requeue the job: " << slurm_job(slurm_id);
  ASSERT_TRUE(restarted) << slurm_job(slurm_id);
  ASSERT_TRUE(ok) << s.job(1)->state;
  const auto j = s.job(1);
  EXPECT_EQ(j->state, settler::orchestrator::JobState::done) << j->message;
  EXPECT_NE(j->message.find("requeued by the scheduler 1 time"), std::string::npos) << j->message;
  EXPECT_EQ(count(s, "SELECT COUNT(*) FROM attempts WHERE job_id = 1"), 1);  // nothing twice
  // The second attempt went on from the checkpoint, and the trajectory has every step once.
  std::ifstream in(dir / "result.json");
  const auto r = json::parse(in);
  ASSERT_TRUE(r["resumed_from"].is_number()) << r.dump();
  EXPECT_GE(r["resumed_from"].get<int>(), 200);
  const auto t = settler::io::Trajectory::read(dir / "trajectory.h5");
  const auto& b = t.bodies()[0];
  for (std::size_t i = 1; i < b.size(); ++i) ASSERT_GT(b[i].step, b[i - 1].step) << i;
  EXPECT_EQ(b.back().step, 6000);
}

TEST(SlurmExecutor, AJobSubmittedWhileTheControllerIsDownWaitsInTheQueue) {
  ASSERT_TRUE(cluster().up) << cluster().log;
  cluster_do("stop-controller");
  Serving serving("controller-down", sweep_from_json(sweep("late", {50}, 400)));
  Store s(serving.state / "settler.db");
  // sbatch retries ~9 s, then fails: the job goes back to the queue, counted as no failure.
  const bool refused = wait_for([&] { return s.job(1)->message.find("not submitted") == 0; }, 60s);
  cluster_do("start-controller");
  const bool ok =
      wait_for([&] { return s.job(1)->state == settler::orchestrator::JobState::done; }, 120s);
  serving.stop();
  EXPECT_TRUE(refused) << s.job(1)->state << ": " << s.job(1)->message;
  ASSERT_TRUE(ok) << s.job(1)->state << ": " << s.job(1)->message;
  EXPECT_EQ(s.job(1)->failures, 0);
}
