// Local child-process workers (see executor.hpp).
#include "executor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::orchestrator {

std::int64_t LocalExecutor::start(const Launch& l) {
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  std::vector<char*> argv;
  for (const auto& a : l.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log = (l.dir / "log.txt").string();
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(fmt::format("cannot open {}: {}", log, std::strerror(errno)));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(4);  // the daemon died before the line above
    ::setpgid(0, 0);
    ::setpriority(PRIO_PROCESS, 0, nice_);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    ::execv(argv[0], argv.data());
    const char msg[] = "settler serve: cannot execute the worker binary\n";
    [[maybe_unused]] auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(fd);
  workers_[l.job] = {pid, l.threads};
  return pid;
}

std::vector<Exit> LocalExecutor::reap() {
  std::vector<Exit> out;
  for (auto it = workers_.begin(); it != workers_.end();) {
    int status = 0;
    const pid_t r = ::waitpid(it->second.pid, &status, WNOHANG);
    if (r == it->second.pid) {
      Exit e;
      e.job = it->first;
      if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
      out.push_back(e);
      it = workers_.erase(it);
    } else if (r < 0 && errno == ECHILD) {
      out.push_back({it->first, -1, 0});  // not ours any more: report it as lost
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

void LocalExecutor::drain(std::int64_t job) {
  if (auto it = workers_.find(job); it != workers_.end()) ::kill(it->second.pid, SIGTERM);
}

void LocalExecutor::stop_now(std::int64_t job) {
  if (auto it = workers_.find(job); it != workers_.end()) ::kill(it->second.pid, SIGKILL);
}

int LocalExecutor::busy_cores() const {
  int n = 0;
  for (const auto& [_, w] : workers_) n += w.threads;
  return n;
}

}  // namespace settler::orchestrator
