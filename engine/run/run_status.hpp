// How a run ended, and the exit code of `settler run` that says so: one table for the worker
// (cli/verb_run.cpp), which exits with it, and the daemon (orchestrator/daemon.cpp), which reads
// the exit of its workers. result.json's "status" is the name.
#pragma once

#include <optional>
#include <ostream>

#include "common/enum_names.hpp"

namespace settler::run {

enum class RunStatus { done, diverged, failed, interrupted };

inline const EnumNames<RunStatus>& enum_names(RunStatus) {
  static const EnumNames<RunStatus> t{{RunStatus::done, "done"},
                                      {RunStatus::diverged, "diverged"},
                                      {RunStatus::failed, "failed"},
                                      {RunStatus::interrupted, "interrupted"}};
  return t;
}

inline std::ostream& operator<<(std::ostream& o, RunStatus s) {
  return o << name_of(s);
}

// done 0; refused input or a failure 2 (as any error of the CLI); diverged 3 (recorded, not an
// error of the service); interrupted 4 (checkpointed and stopped: resumable).
constexpr int kExitDone = 0, kExitFailed = 2, kExitDiverged = 3, kExitInterrupted = 4;

constexpr int exit_code(RunStatus s) {
  switch (s) {
    case RunStatus::done:
      return kExitDone;
    case RunStatus::diverged:
      return kExitDiverged;
    case RunStatus::interrupted:
      return kExitInterrupted;
    case RunStatus::failed:
      return kExitFailed;
  }
  return kExitFailed;
}

}  // namespace settler::run
