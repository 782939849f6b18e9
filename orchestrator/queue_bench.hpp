// A benchmark of the queue itself (no simulation): a sweep of N points submitted, then claimed
// and completed one job at a time as the daemon does, each completion storing a result of the
// size a real run writes, against a real database file. Prints seconds and jobs per second for
// each phase (`settler bench queue`; figures in docs/PERFORMANCE.md).
#pragma once

#include <filesystem>
#include <string>

namespace settler::orchestrator {

struct QueueBenchOptions {
  int jobs = 10000;
  std::filesystem::path dir;  // where the database goes (default: a temporary directory)
};

struct QueueBenchReport {
  int jobs = 0;
  double validate_seconds = 0;  // reading the sweep and building every point's scene
  double submit_seconds = 0;    // storing campaign, jobs, links and events (one transaction)
  double claim_seconds = 0, finish_seconds = 0, status_seconds = 0, export_seconds = 0;
  double result_bytes = 0, database_bytes = 0;
  std::string to_text() const;
  std::string to_json() const;
};

QueueBenchReport run_queue_bench(const QueueBenchOptions& o);

}  // namespace settler::orchestrator
