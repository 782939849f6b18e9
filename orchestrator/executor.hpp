// Where jobs run. The daemon hands each job's command line to an executor and later collects
// how it ended; `local` (this file's LocalExecutor) runs them as child processes on this
// machine's cores, and a cluster executor (Slurm, issue 10) can take its place without the
// daemon changing.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace settler::orchestrator {

struct Launch {
  std::int64_t job = 0;
  std::filesystem::path dir;      // the job's directory; the log goes to dir/log.txt
  std::vector<std::string> argv;  // argv[0] is the program: no shell is ever involved
  int threads = 1;
};

// Thrown by start() when the executor cannot take jobs just now (a cluster controller that does
// not answer): the job goes back to the queue without counting as a failure.
struct ExecutorUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Exit {
  std::int64_t job = 0;
  int exit_code = -1;  // -1 when ended by a signal
  int signal = 0;
  int restarts = 0;  // times the scheduler requeued it (node failure) before this end
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::int64_t start(const Launch& l) = 0;  // returns the worker's id (a pid here)
  virtual std::vector<Exit> reap() = 0;             // workers that ended since the last call
  virtual void drain(std::int64_t job) = 0;         // ask to checkpoint and stop (SIGTERM)
  // End a cancelled job's worker now: no checkpoint is wanted (default: drain).
  virtual void stop_now(std::int64_t job) { drain(job); }
  virtual std::size_t running() const = 0;
  virtual int busy_cores() const = 0;
  // Whether workers outlive the daemon (a cluster's jobs do; local children drain with it), and
  // taking one back after a restart: the job's stored worker id is the handle.
  virtual bool adopts() const { return false; }
  virtual void adopt(std::int64_t /*job*/, std::int64_t /*handle*/, int /*threads*/) {}
  // Why the workers' states cannot be seen just now (a cluster controller down), or "".
  virtual std::string trouble() const { return ""; }
};

// Child processes, each in its own process group at a lower CPU priority (nice) than the
// daemon, so the daemon and its API stay responsive; each receives SIGTERM if the daemon dies
// (PR_SET_PDEATHSIG), so a kill -9 of the daemon leaves no orphan running: the worker
// checkpoints and exits, and the next daemon resumes it.
class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(int nice = 10) : nice_(nice) {}
  std::int64_t start(const Launch& l) override;  // throws std::runtime_error if it cannot
  std::vector<Exit> reap() override;
  void drain(std::int64_t job) override;
  void stop_now(std::int64_t job) override;  // SIGKILL
  std::size_t running() const override { return workers_.size(); }
  int busy_cores() const override;

 private:
  struct Worker {
    pid_t pid;
    int threads;
  };
  int nice_;
  std::map<std::int64_t, Worker> workers_;
};

}  // namespace settler::orchestrator
