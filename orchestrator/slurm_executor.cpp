// Slurm executor (see slurm_executor.hpp).
#include "slurm_executor.hpp"
#include "io/run_directory.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

extern char** environ;

namespace settler::orchestrator {

namespace fs = std::filesystem;

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string shell_quote(const std::string& x) {
  std::string q(1, '\'');
  for (char c : x) {
    if (c == '\'')
      q.append("'\\''");
    else
      q.push_back(c);
  }
  q.push_back('\'');
  return q;
}

void validate_sbatch_option(const std::string& opt) {
  static const std::regex allowed(
      R"(--(mem|qos|constraint|gres|reservation|nice)=[A-Za-z0-9_.,:+-]+|--exclusive)");
  if (!std::regex_match(opt, allowed))
    throw std::invalid_argument(
        "slurm: sbatch option '" + opt +
        "' is not allowed (allowed: --mem=, --qos=, --constraint=, --gres=, --reservation=, "
        "--nice=, --exclusive; values of letters, digits and _.,:+-)");
}

void validate(const SlurmOptions& o) {
  static const std::regex word(R"([A-Za-z0-9_.-]*)");
  if (!std::regex_match(o.partition, word))
    throw std::invalid_argument("slurm: partition '" + o.partition + "' (letters, digits, _.-)");
  if (!std::regex_match(o.account, word))
    throw std::invalid_argument("slurm: account '" + o.account + "' (letters, digits, _.-)");
  if (o.time_limit_minutes < 0) throw std::invalid_argument("slurm: time limit must be >= 0");
  for (const auto& e : o.extra) validate_sbatch_option(e);
}

Captured run_program(const std::vector<std::string>& args) {
  // Close-on-exec: only the dup2'd copies reach the program, so the pipe ends when it and
  // whatever it leaves running in the background (daemons) stop writing to stdout.
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 2);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[1]);
  Captured c;
  if (rc != 0) {
    ::close(pipefd[0]);
    throw std::runtime_error(fmt::format("cannot run {}: {}", args[0], std::strerror(rc)));
  }
  char buf[4096];
  for (ssize_t n; (n = ::read(pipefd[0], buf, sizeof buf)) > 0;) c.out.append(buf, std::size_t(n));
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  c.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

SlurmExecutor::SlurmExecutor(SlurmOptions o) : o_(std::move(o)) {
  validate(o_);
}

std::string SlurmExecutor::batch_script(const Launch& l) const {
  std::string s = fmt::format(
      "#!/bin/bash\n# settler job {0}: written by settler serve (slurm executor); every argument "
      "single-quoted.\n#SBATCH --job-name=settler-{0}\n#SBATCH --cpus-per-task={1}\n",
      l.job, l.threads);
  s += "#SBATCH --ntasks=1\n#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  // Paths stay out of the #SBATCH lines (sbatch parses quotes there; a path may hold any
  // character): --chdir and --output go on sbatch's own argv.
  if (!o_.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o_.partition);
  if (!o_.account.empty()) s += fmt::format("#SBATCH --account={}\n", o_.account);
  if (o_.time_limit_minutes > 0) s += fmt::format("#SBATCH --time={}\n", o_.time_limit_minutes);
  for (const auto& e : o_.extra) s += fmt::format("#SBATCH {}\n", e);
  s += fmt::format("cd {} || exit 2\n", shell_quote(l.dir.string()));
  // A requeued attempt (node failure) continues from the checkpoint, on any node.
  s += fmt::format("resume=()\n[ -f {} ] && resume=(--resume)\nexec",
                   shell_quote(io::RunDirectory{l.dir}.checkpoint().string()));
  for (const auto& a : l.argv)
    if (a != "--resume") s += fmt::format(" {}", shell_quote(a));
  s += " \"${resume[@]}\"\n";
  return s;
}

std::int64_t SlurmExecutor::start(const Launch& l) {
  const fs::path script = l.dir / "job.sbatch";
  {
    std::ofstream out(script);
    out << batch_script(l);
    if (!out) throw std::runtime_error("cannot write " + script.string());
  }
  // The output path is in the script; the working directory is the job's.
  const auto c = run_program({"sbatch", "--parsable", "--chdir=" + l.dir.string(),
                              "--output=" + (l.dir / "log.txt").string(), script.string()});
  if (c.code != 0) {
    std::string why = c.out;
    while (!why.empty() && std::isspace(static_cast<unsigned char>(why.back()))) why.pop_back();
    // The controller not answering is passing trouble; anything else (a refused option, an
    // unknown partition) is the job's.
    if (c.out.find("Unable to contact") != std::string::npos ||
        c.out.find("Socket timed out") != std::string::npos) {
      trouble_ = "slurm controller unreachable: " + c.out.substr(0, c.out.find('\n'));
      last_poll_ = now_seconds();  // the next probe is reap's, one poll interval on
      throw ExecutorUnavailable(why);
    }
    throw std::runtime_error(why);
  }
  std::int64_t id = 0;
  try {
    id = std::stoll(c.out.substr(0, c.out.find_first_of(";\n")));
  } catch (const std::exception&) {
    throw std::runtime_error("sbatch printed no job id: " + c.out);
  }
  jobs_[l.job] = {id, l.threads};
  return id;
}

void SlurmExecutor::adopt(std::int64_t job, std::int64_t handle, int threads) {
  jobs_[job] = {handle, threads};
}

// A whole key's value: "ExitCode" must not match inside "DerivedExitCode", which comes first
// in the completion log's lines.
std::string slurm_field(const std::string& line, const std::string& key) {
  for (auto at = line.find(key + "="); at != std::string::npos; at = line.find(key + "=", at + 1)) {
    if (at != 0 && line[at - 1] != ' ') continue;
    const auto from = at + key.size() + 1;
    const auto end = line.find_first_of(" \n", from);
    return line.substr(from, end == std::string::npos ? std::string::npos : end - from);
  }
  return "";
}

namespace {

// The last line of the completion log for a job id (for jobs aged out of the controller).
std::string completion_line(const std::string& log, std::int64_t id) {
  std::ifstream in(log);
  std::string line, last;
  int attempts = 0;
  const std::string key = fmt::format("JobId={} ", id);
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) last = line, ++attempts;
  // One line per attempt: the ones before the last were requeues.
  if (attempts > 0 && slurm_field(last, "Restarts").empty())
    last += fmt::format(" Restarts={}", attempts - 1);
  return last;
}

// How a finished job's line (scontrol or the completion log) maps to an executor's Exit.
Exit exit_of(std::int64_t job, const std::string& line) {
  Exit e;
  e.job = job;
  const std::string state = slurm_field(line, "JobState");
  const std::string code = slurm_field(line, "ExitCode");  // "rc:signal"
  const auto colon = code.find(':');
  const int rc = code.empty() ? -1 : std::atoi(code.substr(0, colon).c_str());
  const int sig = colon == std::string::npos ? 0 : std::atoi(code.substr(colon + 1).c_str());
  e.restarts = std::atoi(slurm_field(line, "Restarts").c_str());
  if (state == "COMPLETED" || (state == "FAILED" && sig == 0)) {
    e.exit_code = rc;
  } else if (state == "CANCELLED" || state == "TIMEOUT" || state == "PREEMPTED" ||
             state == "OUT_OF_MEMORY" || state == "NODE_FAIL" || state == "DEADLINE" || sig != 0) {
    e.signal = sig != 0 ? sig : 9;  // ended from outside the program
  } else {
    e.exit_code = rc >= 0 ? rc : 2;
  }
  return e;
}

}  // namespace

std::vector<Exit> SlurmExecutor::reap() {
  std::vector<Exit> out;
  const double now = now_seconds();
  // With nothing in flight there is nothing to follow, unless the controller was unreachable:
  // then the listing is the probe that tells the daemon it may submit again.
  if ((jobs_.empty() && trouble_.empty()) || now - last_poll_ < o_.poll_seconds) return out;
  last_poll_ = now;
  // One listing of every job the controller knows, whatever the number in flight.
  const auto c = run_program({"scontrol", "-o", "show", "job"});
  if (c.code != 0) {
    // Unreachable (down, restarting): nothing can be concluded, least of all from the log,
    // which holds earlier attempts' lines (a requeue's NODE_FAIL). Ask again next time.
    trouble_ = "slurm controller unreachable: " + c.out.substr(0, c.out.find('\n'));
    return out;
  }
  trouble_.clear();
  std::map<std::int64_t, std::string> known;
  std::istringstream lines(c.out);
  for (std::string line; std::getline(lines, line);)
    if (const std::string id = slurm_field(line, "JobId"); !id.empty())
      known[std::atoll(id.c_str())] = line;
  static const std::set<std::string> live{"PENDING",   "RUNNING",      "CONFIGURING", "COMPLETING",
                                          "REQUEUED",  "REQUEUE_HOLD", "RESIZING",    "SUSPENDED",
                                          "STAGE_OUT", "SIGNALING",    "REQUEUE_FED"};
  for (auto it = jobs_.begin(); it != jobs_.end();) {
    auto& j = it->second;
    std::string line;
    if (const auto k = known.find(j.slurm_id); k != known.end()) {
      line = k->second;
      j.unknown_since = -1;
    } else if (!o_.completion_log.empty()) {
      line = completion_line(o_.completion_log, j.slurm_id);  // aged out of the controller
    }
    if (line.empty()) {
      // Known neither to the controller nor to the log: the log may lag, so wait, but not
      // forever (a purged job, a controller that lost its state): then it is lost and the
      // daemon retries it from its checkpoint.
      if (j.unknown_since < 0) j.unknown_since = now;
      if (now - j.unknown_since < o_.lost_after_seconds) {
        ++it;
        continue;
      }
      Exit e;
      e.job = it->first;
      e.signal = 9;
      out.push_back(e);
      it = jobs_.erase(it);
      continue;
    }
    const std::string state = slurm_field(line, "JobState");
    if (live.count(state) || state.empty()) {
      ++it;
      continue;
    }
    out.push_back(exit_of(it->first, line));
    it = jobs_.erase(it);
  }
  return out;
}

void SlurmExecutor::drain(std::int64_t job) {
  if (const auto it = jobs_.find(job); it != jobs_.end())
    run_program({"scancel", "--batch", "--signal=TERM", std::to_string(it->second.slurm_id)});
}

int SlurmExecutor::busy_cores() const {
  int n = 0;
  for (const auto& [_, j] : jobs_) n += j.threads;
  return n;
}

}  // namespace settler::orchestrator
