// `settler serve`'s core: owns the state directory (database, job directories, a lock so only
// one daemon uses it), fills the cores with jobs from the queue, ingests what they leave, and
// resumes after any stop.
//
//   STATE/settler.db        the store (store.hpp)
//   STATE/jobs/<key>/       scene.json, log.txt, progress.json, checkpoint.h5, trajectory.h5,
//                           observables.csv, result.json (settler run's files)
//   STATE/daemon.lock       held (flock) while a daemon runs; holds its pid
//
// SIGTERM / SIGINT drain: every worker checkpoints and stops, its job goes back to the queue,
// then the daemon exits. After a kill -9 of the daemon its workers get SIGTERM and drain; the
// next start waits for any still draining, ingests finished results and requeues the rest,
// which resume from their checkpoints. A campaign's nightly window pauses its jobs outside it
// (drained, requeued) and starts them again inside it. A cluster's jobs (slurm) are not drained
// when the daemon stops: they run on, and the next daemon re-attaches to them.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "executor.hpp"
#include "slurm_executor.hpp"
#include "store.hpp"

namespace settler::orchestrator {

struct DaemonOptions {
  std::filesystem::path state;
  std::filesystem::path settler_binary;  // the worker program (settler run)
  int cores = 0;                         // 0: all of this machine's
  int max_jobs = 0;                      // cap on jobs in flight (0: only cores limit them)
  double max_memory_bytes = 0;           // for jobs, at submit (0: this machine's memory)
  double poll_seconds = 0.2;
  int nice = 10;
  bool log = true;                     // a line on stderr per state change
  std::function<int()> minute_of_day;  // local time; replaceable for tests
  std::string executor = "local";      // local | slurm
  SlurmOptions slurm;                  // for the slurm executor
  // Below this much free space in the state directory no new job is claimed (a job needs room
  // for its checkpoint), and a worker that fails is taken to have failed for want of space.
  std::uint64_t min_free_bytes = 64ull << 20;
  double storage_retry_seconds = 5;  // how often a daemon in storage trouble tries again
};

// What a running daemon reports about itself (GET /api/v1/health, settler status).
struct DaemonHealth {
  std::string storage_problem;  // "" when the state directory takes writes
  std::string since;            // when the problem was first seen (UTC)
  bool claiming = true;         // new jobs are being started
};

// Ensures the state directory exists and is writable; throws std::runtime_error saying what
// is wrong (a file in the way, no permission, a read-only file system).
void prepare_state_directory(const std::filesystem::path& state);

class Daemon {
 public:
  explicit Daemon(DaemonOptions o);  // takes the lock and opens the store; throws if it cannot
  ~Daemon();

  int run();  // until request_stop(); returns the exit code
  static void request_stop();
  static void install_signal_handlers();

  Store& store() { return *store_; }
  DaemonHealth health() const;  // thread-safe

 private:
  void recover();
  void tick();
  void tick_once();
  void set_storage_problem(const std::string& problem);
  void reap();
  bool storage_low() const;
  std::string low_storage_text() const;
  void write_lock_file();
  void start(const JobRow& j);
  void ingest(const Exit& e);
  void log(const std::string& line) const;

  DaemonOptions o_;
  int lock_fd_ = -1;
  std::unique_ptr<Store> store_;
  std::unique_ptr<Executor> executor_;
  std::map<std::int64_t, bool> resumed_;  // running job -> started from a checkpoint
  // Running jobs already told to stop (cancelled) or to drain (out of their window): each is
  // told once, not at every pass (a cancelled campaign's job logged 222 lines in 45 s).
  std::set<std::int64_t> told_to_stop_, told_to_drain_;
  bool busy_ = false;             // jobs ran since the queue was last idle
  bool recovered_ = false;        // the last daemon's running jobs are settled (recover())
  std::string trouble_;           // the executor's last reported trouble
  std::vector<Exit> unrecorded_;  // reaped, not yet stored (the store refused a write)
  std::map<std::int64_t, std::uintmax_t> log_start_;  // job -> its log's size at the start
  std::map<std::int64_t, bool> exit_storage_low_;     // job -> space was short when it exited
  mutable std::mutex health_m_;
  DaemonHealth health_;
  std::chrono::steady_clock::time_point next_retry_{};
};

// The job directory of a key under a state directory.
std::filesystem::path job_directory(const std::filesystem::path& state, const std::string& key);

// What the daemon says at start when its binary was built from a dirty tree or outside a
// checkout (empty for a clean commit): the rows it stores cannot be rebuilt (issue 40).
std::string provenance_warning(std::string_view commit);

}  // namespace settler::orchestrator
