// Queue benchmark (see queue_bench.hpp).
#include "queue_bench.hpp"
#include "analysis/classifier.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "report.hpp"
#include "run/run_status.hpp"
#include "store.hpp"

namespace settler::orchestrator {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A result.json of a real run's size: the labels, the four decisions and the features.
json sample_result(int k) {
  json bodies = json::array();
  for (const char* name : {"trailing", "leading"}) {
    json b = {{"name", name}};
    for (const char* f :
         {"theta_amplitude_deg", "phi_amplitude_deg", "slope_amplitude", "angle_drift_deg",
          "slope_drift", "peak_fraction", "cycle_fall_deq", "amplitude_change", "net_turns",
          "tilt_mean_deg", "phi_max_deg", "x_range_deq", "omega_l_over_omega_d"})
      b[f] = 0.1234567 * (k % 7 + 1);
    bodies.push_back(b);
  }
  json decisions;
  for (const char* d : {"dynamics", "motion", "contact", "orientation"})
    decisions[d] = {{"value", "periodic"},
                    {"confidence", 0.8},
                    {"why", "the leading disk's theta has 72 % of its power in one line"}};
  return {{"status", name_of(run::RunStatus::done)},
          {"steps", 22575},
          {"seconds", 112.0},
          {"re_measured", 120.7 + k % 13},
          {"pattern", 1 + k % 10},
          {"pattern_name", "Periodic swinging with intermittent disk-disk contacts"},
          {"contact_regime", name_of(analysis::ContactRegime::multiple)},
          {"classification",
           {{"confidence", {{"pattern", 0.7}, {"contact_regime", 1.0}}}, {"decisions", decisions}}},
          {"features", {{"bodies", bodies}, {"rows", 451}, {"window_rows", 226}}},
          {"effects", json::array({{{"name", "collide_stream"}, {"seconds", 53.8}},
                                   {{"name", "bounce_back+refill"}, {"seconds", 13.7}}})}};
}

}  // namespace

QueueBenchReport run_queue_bench(const QueueBenchOptions& o) {
  const fs::path dir =
      o.dir.empty() ? fs::temp_directory_path() / fmt::format("settler-bench-queue-{}", ::getpid())
                    : o.dir;
  fs::remove_all(dir);
  fs::create_directories(dir);
  QueueBenchReport r;
  r.jobs = o.jobs;
  const int side = int(std::ceil(std::sqrt(double(o.jobs))));
  const int re_count = (o.jobs + side - 1) / side;
  json doc = {{"settler_sweep", 1},
              {"name", "bench"},
              {"istar", {{"from", 5.97e-3}, {"to", 1.37e-1}, {"count", side}, {"scale", "log"}}},
              {"re", {{"from", 10}, {"to", 250}, {"count", re_count}, {"scale", "log"}}}};
  auto t = Clock::now();
  SweepLimits limits;
  limits.max_jobs = std::size_t(side) * std::size_t(re_count);
  const Sweep sweep = sweep_from_json(doc, limits);
  r.validate_seconds = since(t);
  r.jobs = int(sweep.jobs().size());
  {
    Store store(dir / "bench.db");
    t = Clock::now();
    store.submit(sweep);
    r.submit_seconds = since(t);
    std::vector<std::int64_t> claimed;
    t = Clock::now();
    while (const auto j = store.claim(1 << 20, 0)) claimed.push_back(j->id);
    r.claim_seconds = since(t);
    t = Clock::now();
    for (std::size_t k = 0; k < claimed.size(); ++k) {
      Outcome out;
      out.kind = AttemptEnd::done;
      out.exit_code = 0;
      out.result = run::run_record_from_json(sample_result(int(k)));
      if (k == 0) r.result_bytes = double(run::to_json(*out.result).dump().size());
      store.finish(claimed[k], out);
    }
    r.finish_seconds = since(t);
    t = Clock::now();
    status(store, dir, 2);
    r.status_seconds = since(t);
    t = Clock::now();
    const auto csv = results_csv(store.results());
    r.export_seconds = since(t);
    if (claimed.size() != std::size_t(r.jobs) ||
        store.jobs("", JobState::done).size() != claimed.size())
      throw std::runtime_error("bench queue: not every job was claimed and completed once");
  }
  for (const char* f : {"bench.db", "bench.db-wal"})
    if (fs::exists(dir / f)) r.database_bytes += double(fs::file_size(dir / f));
  if (o.dir.empty()) fs::remove_all(dir);
  return r;
}

std::string QueueBenchReport::to_text() const {
  auto rate = [&](double s) { return s > 0 ? jobs / s : 0.0; };
  return fmt::format(
      "queue benchmark: {} jobs, one database file (WAL), claims and completions one at a time\n"
      "  validate sweep  {:8.3f} s  {:10.0f} jobs/s   (every point's scene built and checked)\n"
      "  submit          {:8.3f} s  {:10.0f} jobs/s   (one transaction)\n"
      "  claim           {:8.3f} s  {:10.0f} jobs/s   (one transaction each)\n"
      "  complete        {:8.3f} s  {:10.0f} jobs/s   (result of {:.0f} B stored, one transaction "
      "each)\n"
      "  status          {:8.3f} s               (campaign table with ETA)\n"
      "  export CSV      {:8.3f} s\n"
      "  database        {:8.1f} MB\n",
      jobs, validate_seconds, rate(validate_seconds), submit_seconds, rate(submit_seconds),
      claim_seconds, rate(claim_seconds), finish_seconds, rate(finish_seconds), result_bytes,
      status_seconds, export_seconds, database_bytes / 1e6);
}

std::string QueueBenchReport::to_json() const {
  return json{{"jobs", jobs},
              {"validate_seconds", validate_seconds},
              {"submit_seconds", submit_seconds},
              {"claim_seconds", claim_seconds},
              {"finish_seconds", finish_seconds},
              {"status_seconds", status_seconds},
              {"export_seconds", export_seconds},
              {"result_bytes", result_bytes},
              {"database_bytes", database_bytes}}
      .dump();
}

}  // namespace settler::orchestrator
