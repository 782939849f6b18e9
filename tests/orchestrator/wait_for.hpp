// Polling for a condition in the tests that run real processes (daemons, workers, Slurm).
#pragma once

#include <chrono>
#include <functional>
#include <thread>

namespace settler::test {

// True as soon as ok() holds, polled every 100 ms; ok() once more after the limit.
inline bool wait_for(const std::function<bool()>& ok, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return ok();
}

}  // namespace settler::test
