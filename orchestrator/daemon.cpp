// The daemon's loop (see daemon.hpp).
#include "daemon.hpp"
#include "common/build_info.hpp"
#include "io/run_directory.hpp"

#include "compare.hpp"

#include "io/atomic_file.hpp"
#include "run/run_status.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "report.hpp"
#include "scene/scene.hpp"
#include "scene/two_disk.hpp"
#include "sqlite.hpp"

namespace settler::orchestrator {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

volatile std::sig_atomic_t stop_flag = 0;

constexpr std::size_t kLockFileBytes = 4096;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// What an error message says when the disk, not the job, is at fault.
bool mentions_storage_error(const std::string& m) {
  for (const char* s : {"No space left", "disk is full", "Read-only file system",
                        "Input/output error", "disk I/O error", "readonly database",
                        "attempt to write a readonly", "MiB a job needs for its checkpoint"})
    if (m.find(s) != std::string::npos) return true;
  return false;
}

void on_signal(int) {
  stop_flag = 1;
}

int local_minute() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  return tm.tm_hour * 60 + tm.tm_min;
}

// The record a worker left in `dir`, if it left a readable one; why not, into `why`.
std::optional<run::RunRecord> record_in(const fs::path& dir, std::string& why) {
  try {
    return run::read_run_record(dir);
  } catch (const std::invalid_argument& e) {
    why = e.what();
    return std::nullopt;
  }
}

// The last lines of a worker's log: what a failed job's message shows.
// The end of a job's log from byte `from` on (the start of this attempt's lines).
std::string log_tail(const fs::path& log, std::uintmax_t from = 0, std::size_t max_chars = 600) {
  std::ifstream in(log, std::ios::binary);
  if (!in) return "";
  in.seekg(std::streamoff(from));
  std::string all((std::istreambuf_iterator<char>(in)), {});
  // Progress lines use carriage returns; keep what is after the last one on each line.
  std::string clean;
  for (char c : all) {
    if (c == '\r') {
      const auto nl = clean.rfind('\n');
      clean.erase(nl == std::string::npos ? 0 : nl + 1);
    } else {
      clean += c;
    }
  }
  while (!clean.empty() && (clean.back() == '\n' || clean.back() == ' ')) clean.pop_back();
  return clean.size() > max_chars ? "..." + clean.substr(clean.size() - max_chars) : clean;
}

bool process_alive(std::int64_t pid) {
  return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM);
}

// Is pid a worker of this job directory (and not a recycled pid of something else)?
bool is_worker_of(std::int64_t pid, const fs::path& dir) {
  std::ifstream in(fmt::format("/proc/{}/cmdline", pid), std::ios::binary);
  std::string cmd((std::istreambuf_iterator<char>(in)), {});
  return cmd.find(dir.string()) != std::string::npos;
}

}  // namespace

fs::path job_directory(const fs::path& state, const std::string& key) {
  return state / "jobs" / key;
}

void prepare_state_directory(const fs::path& state) {
  std::error_code ec;
  if (fs::exists(state, ec) && !fs::is_directory(state, ec))
    throw std::runtime_error(state.string() + ": exists and is not a directory");
  fs::create_directories(state / "jobs", ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("{}: cannot create the state directory: {}", state.string(), ec.message()));
  const fs::path probe = state / ".write-test";
  {
    std::ofstream f(probe);
    f << "settler";
    if (!f)
      throw std::runtime_error(fmt::format(
          "{}: the state directory is not writable (permissions or a read-only file system)",
          state.string()));
  }
  fs::remove(probe, ec);
}

Daemon::Daemon(DaemonOptions o) : o_(std::move(o)) {
  if (o_.cores <= 0) o_.cores = int(std::max(1u, std::thread::hardware_concurrency()));
  if (!o_.minute_of_day) o_.minute_of_day = local_minute;
  prepare_state_directory(o_.state);
  const fs::path lock = o_.state / "daemon.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw std::runtime_error(fmt::format("{}: {}", lock.string(), std::strerror(errno)));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    std::ifstream in(lock);
    std::string pid;
    std::getline(in, pid);
    ::close(lock_fd_);
    throw std::runtime_error(
        fmt::format("{}: another settler serve (pid {}) is using this state directory",
                    o_.state.string(), pid.empty() ? "?" : pid));
  }
  if (::ftruncate(lock_fd_, 0) != 0 || ::posix_fallocate(lock_fd_, 0, kLockFileBytes) != 0) {
    // The lock holds either way; the pid is only for the message above.
  }
  write_lock_file();
  store_ = std::make_unique<Store>(o_.state / "settler.db");
  if (const std::string problem = store_->integrity_problem(); !problem.empty())
    throw std::runtime_error(fmt::format(
        "{}: the store is damaged (SQLite quick_check: {}); settler serve does not run on it; {}",
        (o_.state / "settler.db").string(), problem, kRecoverStore));
  if (o_.executor == "local")
    executor_ = std::make_unique<LocalExecutor>(o_.nice);
  else if (o_.executor == "slurm")
    executor_ = std::make_unique<SlurmExecutor>(o_.slurm);
  else
    throw std::invalid_argument("executor: '" + o_.executor + "' (local or slurm)");
}

Daemon::~Daemon() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void Daemon::request_stop() {
  stop_flag = 1;
}

void Daemon::install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

void Daemon::log(const std::string& line) const {
  if (!o_.log) return;
  std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", std::localtime(&now));
  std::fprintf(stderr, "%s %s\n", stamp, line.c_str());
}

void Daemon::recover() {
  // Jobs the last daemon left running: its workers got SIGTERM when it died and drain; wait for
  // any still going, then ingest what finished and requeue the rest.
  for (const auto& j : store_->jobs("", JobState::running)) {
    const fs::path dir = job_directory(o_.state, j.key);
    if (executor_->adopts() && j.pid) {
      // A cluster job outlives the daemon: follow it again instead of submitting it twice.
      executor_->adopt(j.id, *j.pid, j.threads);
      resumed_[j.id] = false;
      log(fmt::format("job {}: re-attached to worker {}", j.id, *j.pid));
      continue;
    }
    if (j.pid && process_alive(*j.pid) && is_worker_of(*j.pid, dir)) {
      log(fmt::format("job {}: waiting for worker {} of the last daemon to drain", j.id, *j.pid));
      ::kill(pid_t(*j.pid), SIGTERM);
      for (int i = 0; i < 1200 && process_alive(*j.pid); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (process_alive(*j.pid)) ::kill(pid_t(*j.pid), SIGKILL);
    }
    std::string unreadable;
    const auto r = record_in(dir, unreadable);
    if (!unreadable.empty()) log(fmt::format("job {}: {}", j.id, unreadable));
    const auto status = r ? std::optional(r->status) : std::nullopt;
    Outcome o;
    if (status == run::RunStatus::done || status == run::RunStatus::diverged) {
      o.kind = status == run::RunStatus::done ? AttemptEnd::done : AttemptEnd::diverged;
      o.result = r;
      o.message = r->message;
    } else {
      o.kind = AttemptEnd::lost;
      o.message = "the daemon stopped while it ran; resumes from its checkpoint";
    }
    store_->finish(j.id, o);
    log(fmt::format("job {}: recovered as {}", j.id,
                    o.kind == AttemptEnd::lost ? name_of(JobState::queued) : name_of(o.kind)));
  }
}

void Daemon::start(const JobRow& j) {
  const fs::path dir = job_directory(o_.state, j.key);
  fs::create_directories(dir);
  const fs::path scene_path = io::RunDirectory{dir}.scene();
  try {
    if (!fs::exists(scene_path)) {
      const auto spec = job_from_params(j.params);
      const auto s = scene::two_disk_scene(spec.scene_parameters(j.checkpoint_every));
      io::write_atomically(scene_path, scene::to_json(s).dump(2) + "\n");
    }
    const bool resume = fs::exists(io::RunDirectory{dir}.checkpoint());
    std::vector<std::string> argv{o_.settler_binary.string(),
                                  "run",
                                  scene_path.string(),
                                  "--out",
                                  dir.string(),
                                  "--threads",
                                  std::to_string(j.threads),
                                  "--quiet",
                                  "--progress-file",
                                  io::RunDirectory{dir}.progress().string()};
    if (resume) argv.push_back("--resume");
    std::error_code ec;
    const auto log_size = fs::file_size(dir / "log.txt", ec);
    log_start_[j.id] = ec ? 0 : log_size;
    const auto pid = executor_->start({j.id, dir, argv, j.threads});
    resumed_[j.id] = resume;
    store_->set_worker(j.id, pid, resume);
    log(fmt::format("job {} (I* {}, Re {}, theta0 {}, d2 {}): attempt {}{}, pid {}", j.id, j.istar,
                    j.re, j.theta0, j.d2, j.attempts, resume ? " resumed" : "", pid));
  } catch (const ExecutorUnavailable& e) {
    Outcome o;
    o.kind = AttemptEnd::interrupted;  // back to the queue, no failure counted
    o.message = std::string("not submitted: ") + e.what();
    store_->finish(j.id, o);
    log(fmt::format("job {}: {}; queued again", j.id, o.message));
  } catch (const std::exception& e) {
    Outcome o;
    o.kind = AttemptEnd::failed;
    o.message = std::string("could not start: ") + e.what();
    if (storage_low() || mentions_storage_error(o.message)) {
      o.kind = AttemptEnd::interrupted;
      set_storage_problem(o.message);
    }
    store_->finish(j.id, o);
    log(fmt::format("job {}: {}", j.id, o.message));
  }
}

void Daemon::ingest(const Exit& e) {
  const auto j = store_->job(e.job);
  if (!j) return;
  const fs::path dir = job_directory(o_.state, j->key);
  std::string unreadable;  // why the worker's record cannot be read
  const auto r = record_in(dir, unreadable);
  Outcome o;
  o.exit_code = e.exit_code;
  o.signal = e.signal;
  if (e.signal != 0) {
    o.kind = AttemptEnd::killed;
    o.message =
        fmt::format("the worker was killed by signal {} ({})", e.signal, strsignal(e.signal));
  } else if (e.exit_code == run::kExitDone && r && r->status == run::RunStatus::done) {
    o.kind = AttemptEnd::done;
    o.result = r;
  } else if (e.exit_code == run::kExitDiverged && r && r->status == run::RunStatus::diverged) {
    o.kind = AttemptEnd::diverged;
    o.result = r;
    o.message = r->message;
  } else if (e.exit_code == run::kExitInterrupted) {
    o.kind = AttemptEnd::interrupted;
    o.message = "drained: checkpointed and stopped";
  } else {
    o.kind = AttemptEnd::failed;
    o.message = fmt::format(
        "exit {}: {}{}", e.exit_code,
        unreadable.empty() ? "" : "the worker's record is unreadable (" + unreadable + "); ",
        log_tail(dir / "log.txt", log_start_[e.job]));
    // A resume that failed may have met a damaged checkpoint: the retry starts afresh.
    if (resumed_[e.job] && fs::exists(io::RunDirectory{dir}.checkpoint()))
      fs::rename(io::RunDirectory{dir}.checkpoint(), io::RunDirectory{dir}.refused_checkpoint());
  }
  const bool low_at_exit = exit_storage_low_.count(e.job) && exit_storage_low_[e.job];
  if (o.kind == AttemptEnd::failed &&
      (low_at_exit || storage_low() || mentions_storage_error(o.message))) {
    // Not the job's fault: back to the queue without a failure, to resume when space returns.
    o.kind = AttemptEnd::interrupted;
    set_storage_problem(o.message);
    o.message = "storage: " + o.message + "; queued again, no failure counted";
  }
  if (e.restarts > 0)
    o.message += fmt::format(
        "{}requeued by the scheduler {} time(s) (node failure); resumed from "
        "its checkpoint",
        o.message.empty() ? "" : "; ", e.restarts);
  store_->finish(e.job, o);  // may throw (a full disk): the caller keeps e to record it later
  resumed_.erase(e.job);
  log_start_.erase(e.job);
  exit_storage_low_.erase(e.job);
  const auto after = store_->job(e.job);
  std::string labels;
  if (o.result)
    labels = fmt::format(": pattern {}, contact {}", o.result->labels.pattern.text(),
                         analysis::text_of(o.result->labels.contact));
  log(fmt::format("job {}: {} -> {}{}{}", e.job, name_of(o.kind),
                  after ? name_of(after->state) : "?", labels,
                  o.kind == AttemptEnd::failed ? " (" + o.message.substr(0, 200) + ")" : ""));
}

// One pass of the loop behind a boundary: a full disk, a read-only file system or an I/O error
// anywhere in it (SQLite's "database or disk is full", a job directory that cannot be made)
// stops the claiming of new jobs, is reported, and is retried every storage_retry_seconds; the
// daemon itself keeps running and takes up its work again when writes succeed.
void Daemon::tick() {
  const auto now = std::chrono::steady_clock::now();
  if (!health().storage_problem.empty() && now < next_retry_) {
    reap();  // (judged at once: a worker that ends while there is no room ended for want of it)
    return;
  }
  try {
    tick_once();
    if (!health().storage_problem.empty() && !storage_low()) {
      log("storage: writes succeed again; claiming jobs");
      {
        std::lock_guard l(health_m_);
        health_ = {};
      }
      write_lock_file();
    }
  } catch (const std::exception& e) {
    set_storage_problem(e.what());
  }
  if (!health().storage_problem.empty())
    next_retry_ = now + std::chrono::milliseconds(long(o_.storage_retry_seconds * 1000));
}

void Daemon::set_storage_problem(const std::string& problem) {
  {
    std::lock_guard l(health_m_);
    if (health_.storage_problem.empty()) {
      health_.since = utc_now();
      std::fprintf(stderr, "storage: %s; not claiming new jobs, retrying every %g s\n",
                   problem.c_str(), o_.storage_retry_seconds);
    }
    health_.storage_problem = problem;
    health_.claiming = false;
  }
  write_lock_file();
}

std::string Daemon::low_storage_text() const {
  struct statvfs v {};
  const double free_mib =
      ::statvfs(o_.state.c_str(), &v) == 0 ? double(v.f_bavail) * double(v.f_frsize) / 1048576 : 0;
  return fmt::format("{:.1f} MiB free in {}, under the {:.0f} MiB a job needs for its checkpoint",
                     free_mib, o_.state.string(), double(o_.min_free_bytes) / 1048576);
}

bool Daemon::storage_low() const {
  struct statvfs v {};
  if (::statvfs(o_.state.c_str(), &v) != 0) return false;
  return std::uint64_t(v.f_bavail) * v.f_frsize < o_.min_free_bytes;
}

DaemonHealth Daemon::health() const {
  std::lock_guard l(health_m_);
  return health_;
}

// daemon.lock: the pid, then the storage problem if there is one. The file was given its blocks
// at start (posix_fallocate), so these writes need no new space on a full disk.
void Daemon::write_lock_file() {
  std::string text = std::to_string(::getpid()) + "\ncores: " + std::to_string(o_.cores) + "\n";
  if (o_.max_memory_bytes > 0) text += fmt::format("memory: {:.0f}\n", o_.max_memory_bytes);
  {
    std::lock_guard l(health_m_);
    if (!health_.storage_problem.empty())
      text += "storage: " + health_.storage_problem.substr(0, 3000) + "\n";
  }
  text.resize(kLockFileBytes, '\n');
  if (::pwrite(lock_fd_, text.data(), text.size(), 0) < 0) {
    // Best effort: the HTTP health endpoint reports the same from memory.
  }
}

// The workers that ended, kept to be recorded, each judged now for whether the disk had room.
void Daemon::reap() {
  for (const auto& e : executor_->reap()) {
    exit_storage_low_[e.job] = storage_low() || mentions_storage_error(health().storage_problem);
    unrecorded_.push_back(e);
  }
}

void Daemon::tick_once() {
  // The last daemon's jobs first: recovering writes to the store, which a full disk refuses
  // (a start after a kill -9 on a full disk exited with rc 2, issue 38); then it is retried
  // here, behind the storage boundary, until it succeeds.
  if (!recovered_) {
    recover();
    recovered_ = true;
  }
  // Exits the store could not take before go first, in order.
  while (!unrecorded_.empty()) {
    ingest(unrecorded_.front());
    unrecorded_.erase(unrecorded_.begin());
  }
  reap();
  while (!unrecorded_.empty()) {
    ingest(unrecorded_.front());
    unrecorded_.erase(unrecorded_.begin());
  }
  if (const std::string t = executor_->trouble(); t != trouble_) {
    log(t.empty() ? "executor: answering again" : "executor: " + t);
    trouble_ = t;
  }
  const int minute = o_.minute_of_day();
  std::set<std::int64_t> running;
  for (const auto& j : store_->jobs("", JobState::running)) {
    running.insert(j.id);
    if (!j.cancel_requested || told_to_stop_.count(j.id)) continue;
    log(fmt::format("job {}: cancelled; stopping its worker", j.id));
    executor_->stop_now(j.id);  // no checkpoint: the job is cancelled, whatever its worker says
    told_to_stop_.insert(j.id);
  }
  for (auto id : store_->out_of_window(minute)) {
    if (told_to_stop_.count(id) || told_to_drain_.count(id)) continue;
    log(fmt::format("job {}: outside its campaign's window; draining", id));
    executor_->drain(id);
    told_to_drain_.insert(id);
  }
  // A job that is no longer running may be told again when it runs again.
  std::erase_if(told_to_stop_, [&](std::int64_t id) { return !running.count(id); });
  std::erase_if(told_to_drain_, [&](std::int64_t id) { return !running.count(id); });
  // Too little room for a job's checkpoint: said (in the log once, and in /health) instead of
  // leaving the queue waiting in silence.
  if (storage_low()) throw std::runtime_error(low_storage_text());
  while (!stop_flag && executor_->trouble().empty() && health().storage_problem.empty()) {
    const int free = o_.cores - executor_->busy_cores();
    if (free <= 0) break;
    if (o_.max_jobs > 0 && int(executor_->running()) >= o_.max_jobs) break;
    const auto j = store_->claim(free, minute);
    if (!j) break;
    start(*j);
    busy_ = true;
  }
  if (busy_ && executor_->running() == 0) {
    // Everything runnable has run: show the diagram as it stands, and how it agrees with the
    // paper (settler diagram --compare paper).
    busy_ = false;
    log("queue idle: every runnable job has finished\n" + diagram_text(*store_) +
        "\nagreement with the paper (settler diagram --compare paper):\n" +
        comparison_text(compare_with_reference(paper_reference(), store_->results()), true));
  }
}

std::string provenance_warning(std::string_view commit) {
  if (rebuildable_commit(commit)) return {};
  return fmt::format(
      "warning: this binary was built from {} ({}): no commit rebuilds the results it stores, "
      "and each row says so (rebuildable: false)",
      commit == "unknown" ? "outside a git checkout" : "a tree with uncommitted changes", commit);
}

int Daemon::run() {
  log(fmt::format("settler serve: state {}, {} cores", o_.state.string(), o_.cores));
  if (const std::string w = provenance_warning(build_commit()); !w.empty()) log(w);
  const auto pause = std::chrono::milliseconds(int(o_.poll_seconds * 1000));
  while (!stop_flag) {
    tick();
    std::this_thread::sleep_for(pause);
  }
  if (executor_->adopts()) {
    // A cluster's jobs run on without the daemon; the next one re-attaches to them.
    log(
        fmt::format("settler serve: stopped; {} job(s) stay with the cluster and are followed "
                    "again by the next settler serve",
                    executor_->running()));
    stop_flag = 0;
    return 0;
  }
  // Drain: every worker checkpoints and stops; their jobs return to the queue.
  log(fmt::format("settler serve: stopping; draining {} worker(s)", executor_->running()));
  for (const auto& j : store_->jobs("", JobState::running)) executor_->drain(j.id);
  // Exits kept from a storage problem go first, then the drained workers' as they come.
  bool first = true;
  while (first || executor_->running() > 0) {
    if (!first) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    first = false;
    reap();
    for (const auto& e : unrecorded_) {
      try {
        ingest(e);
      } catch (const std::exception& x) {  // the next start's recovery records it
        log(fmt::format("job {}: not recorded ({}); the next settler serve will", e.job, x.what()));
      }
    }
    unrecorded_.clear();
  }
  log("settler serve: stopped");
  stop_flag = 0;
  return 0;
}

}  // namespace settler::orchestrator
