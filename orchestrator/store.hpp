// The durable queue: campaigns, jobs, attempts and results in one SQLite file (schema in
// schema/migrations). Every change of more than one row is one transaction, so a crash, a full
// disk or a refused request leaves no partial rows; all SQL is prepared statements.
//
// Job states and attempt ends: job_state.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "job_state.hpp"
#include "result_row.hpp"
#include "run/run_record.hpp"
#include "sqlite.hpp"
#include "sweep.hpp"

namespace settler::orchestrator {

struct JobRow {
  std::int64_t id = 0;
  std::string key, params, message;
  JobState state = JobState::queued;
  double istar = 0, re = 0, theta0 = 0, d2 = 0;
  int threads = 1, priority = 0, attempts = 0, failures = 0, max_failures = 3;
  int checkpoint_every = 2000;
  bool cancel_requested = false;
  std::optional<std::int64_t> pid;
  std::string created_at, started_at, finished_at;
};

struct CampaignRow {
  std::int64_t id = 0;
  std::string name, state, created_at;
  int priority = 0;
  std::optional<DayWindow> window;
  int jobs = 0;
  std::array<int, kJobStates> by_state{};  // jobs in each JobState, in the table's order
  int count(JobState s) const { return by_state[std::size_t(s)]; }
};

struct AttemptRow {
  int number = 0;
  std::int64_t pid = 0;
  bool resumed = false;
  std::string started_at, finished_at, outcome;  // outcome: an AttemptEnd's name, '' if open
  int exit_code = -1, signal = 0;
};

struct EventRow {
  std::int64_t id = 0, job = 0;
  std::string at, state, detail;  // state: a JobState's name
};

struct SubmitResult {
  std::int64_t campaign_id = 0;
  int new_jobs = 0, existing_jobs = 0;  // existing: already queued, running or finished
};

// How an attempt ended, as the worker pool saw it.
struct Outcome {
  AttemptEnd kind = AttemptEnd::failed;
  int exit_code = -1, signal = 0;
  std::string message;
  std::optional<run::RunRecord> result;  // result.json, for done and diverged
};

class Store {
 public:
  explicit Store(const std::filesystem::path& db_path);  // opens and migrates
  // SQLite's quick_check of the whole file: "" when it is sound, else what it found (at most
  // a few lines). A damaged store answered every read with 500 while /health said ok (issue 38).
  std::string integrity_problem();

  // A campaign and its jobs; points that exist already are linked, not run again. A campaign
  // name already taken is refused (std::invalid_argument naming sweep.name).
  SubmitResult submit(const Sweep& sweep);

  // The next queued job that fits in free_cores, of an active campaign inside its window at
  // minute_of_day (local time), highest priority first: marked running, its attempt opened.
  std::optional<JobRow> claim(int free_cores, int minute_of_day);
  void set_worker(std::int64_t job, std::int64_t pid, bool resumed);

  // Closes the running attempt and moves the job on; stores the result at most once.
  void finish(std::int64_t job, const Outcome& outcome);

  // User actions. Return false when the job is not in a state they apply to.
  bool request_cancel(std::int64_t job);  // queued: cancelled now; running: on the worker's exit
  int cancel_campaign(const std::string& name);
  bool retry(std::int64_t job);  // failed, diverged or cancelled -> queued, failures reset

  std::optional<JobRow> job(std::int64_t id);
  std::vector<JobRow> jobs(const std::string& campaign = "",
                           std::optional<JobState> state = std::nullopt);
  std::vector<CampaignRow> campaigns();
  // Running jobs whose campaigns are all outside their windows at minute_of_day.
  std::vector<std::int64_t> out_of_window(int minute_of_day);

  // Results with their parameters and labels (for export, refine and the diagram).
  std::vector<ResultRow> results(const std::string& campaign = "");
  std::optional<ResultRow> result(std::int64_t job);  // one row of results(), if stored
  // The whole result.json as stored (relabelled by settler reclassify where it was), if stored.
  // A document that is not a record (another program's edit) reads as none.
  std::optional<run::RunRecord> result_document(std::int64_t job);
  // New labels for stored results, all in one transaction (settler reclassify): each result's
  // pattern, contact regime, confidences, classification and features, and its
  // classifier_version, from `labels` (of what run::classify_directory gives); nothing
  // else of the row changes.
  struct Relabel {
    std::int64_t job;
    run::RunLabels labels;
  };
  // Returns the jobs left as they were: their stored record cannot be read.
  std::vector<std::int64_t> relabel(const std::vector<Relabel>& changes);
  // Mean wall seconds of the stored results and how many there are (for ETAs): a result's cell
  // updates over its speed where it has both, so a resumed run counts whole, else its seconds.
  std::pair<double, int> mean_seconds();
  // MLUPS per thread of each finished run that reported its speed (for estimates).
  std::vector<double> finished_mlups_per_thread();
  // The sweep document a campaign was submitted with, if there is such a campaign.
  std::optional<nlohmann::json> campaign_sweep(const std::string& name);

  // A job's attempts, oldest first, and the event log from an id on (for the API's stream).
  std::vector<AttemptRow> attempts(std::int64_t job);
  std::vector<EventRow> events_after(std::int64_t id, int limit);
  std::int64_t last_event_id();

  // The database itself, for tests only (everything else goes through the methods above, so
  // a migration touches this file alone; scripts/check-layers.sh checks nothing else calls it).
  Db& db_for_tests() { return db_; }

 private:
  void event(std::int64_t job, JobState state, const std::string& detail);
  std::vector<ResultRow> result_rows(const std::string& campaign, std::int64_t job);  // 0: all
  Db db_;
};

}  // namespace settler::orchestrator
