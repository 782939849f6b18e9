// The durable queue (see store.hpp).
#include "store.hpp"
#include "analysis/classifier.hpp"
#include "common/build_info.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "common/field_error.hpp"
#include "migrations.hpp"
#include "resolution.hpp"

namespace settler::orchestrator {

using nlohmann::json;

namespace {

// The label columns of a result, from its record's labels (a label the tables do not know
// reads as not decided: run/run_record.hpp), so that one row can never make the whole table
// unreadable.
struct StoredLabels {
  std::optional<std::int64_t> pattern;
  std::string contact_regime;
  std::optional<double> pattern_confidence, contact_confidence;
};

StoredLabels stored_labels(const run::RunLabels& labels) {
  StoredLabels l;
  if (labels.pattern.classified()) l.pattern = labels.pattern.number();
  l.contact_regime = analysis::text_of(labels.contact);
  l.pattern_confidence = labels.pattern_confidence();
  l.contact_confidence = labels.contact_confidence();
  return l;
}

constexpr const char* kJobColumns =
    "j.id, j.key, j.params, j.state, j.message, j.istar, j.re, j.theta0, j.d2, j.threads, "
    "j.priority, j.attempts, j.failures, j.max_failures, j.cancel_requested, j.pid, "
    "j.created_at, IFNULL(j.started_at, ''), IFNULL(j.finished_at, ''), j.checkpoint_every";

JobRow job_row(const Statement& s) {
  JobRow r;
  r.id = s.integer(0);
  r.key = s.text(1);
  r.params = s.text(2);
  r.state = enum_from_name<JobState>(s.text(3), "jobs.state");
  r.message = s.text(4);
  r.istar = s.real(5);
  r.re = s.real(6);
  r.theta0 = s.real(7);
  r.d2 = s.real(8);
  r.threads = int(s.integer(9));
  r.priority = int(s.integer(10));
  r.attempts = int(s.integer(11));
  r.failures = int(s.integer(12));
  r.max_failures = int(s.integer(13));
  r.cancel_requested = s.integer(14) != 0;
  if (!s.is_null(15)) r.pid = s.integer(15);
  r.created_at = s.text(16);
  r.started_at = s.text(17);
  r.finished_at = s.text(18);
  r.checkpoint_every = int(s.integer(19));
  return r;
}

// The SQL condition "campaign c may run jobs at minute ?1" (a window may span midnight).
constexpr const char* kInWindow =
    "(c.window_start IS NULL OR c.window_start = c.window_end OR "
    "(c.window_start < c.window_end AND ?1 >= c.window_start AND ?1 < c.window_end) OR "
    "(c.window_start > c.window_end AND (?1 >= c.window_start OR ?1 < c.window_end)))";

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

}  // namespace

Store::Store(const std::filesystem::path& path) : db_(path) {
  migrate(db_);
}

std::string Store::integrity_problem() {
  std::string found;
  try {
    Statement s(db_, "PRAGMA quick_check(5)");
    while (s.step()) {
      const std::string line = s.text(0);
      if (line == "ok") continue;
      found += (found.empty() ? "" : "; ") + line;
    }
  } catch (const DbError& e) {
    found = e.what();
  }
  return found;
}

void Store::event(std::int64_t job, JobState state, const std::string& detail) {
  Statement s(db_, "INSERT INTO events (job_id, state, detail) VALUES (?1, ?2, ?3)");
  s.bind(1, job).bind(2, name_of(state)).bind(3, detail).run();
}

SubmitResult Store::submit(const Sweep& sweep) {
  Transaction t(db_);
  {
    Statement taken(db_, "SELECT 1 FROM campaigns WHERE name = ?1");
    taken.bind(1, sweep.name);
    if (taken.step())
      throw FieldError("name", fmt::format("a campaign named '{}' exists already", sweep.name),
                       ErrorKind::conflict, "sweep");
  }
  Statement add(db_,
                "INSERT INTO campaigns (name, sweep, priority, window_start, window_end) "
                "VALUES (?1, ?2, ?3, ?4, ?5)");
  add.bind(1, sweep.name).bind(2, sweep.document.dump()).bind(3, sweep.priority);
  if (sweep.window)
    add.bind(4, sweep.window->start).bind(5, sweep.window->end);
  else
    add.bind_null(4).bind_null(5);
  add.run();
  SubmitResult r;
  r.campaign_id = db_.last_insert_id();
  Statement insert(db_,
                   "INSERT INTO jobs (key, params, istar, re, theta0, d2, priority, threads, "
                   "max_failures, checkpoint_every) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
                   "?10) "
                   "ON CONFLICT (params) DO NOTHING");
  Statement find(db_, "SELECT id, priority FROM jobs WHERE params = ?1");
  Statement raise(db_, "UPDATE jobs SET priority = MAX(priority, ?2) WHERE id = ?1");
  Statement link(db_, "INSERT OR IGNORE INTO campaign_jobs (campaign_id, job_id) VALUES (?1, ?2)");
  Statement queued(db_, "INSERT INTO events (job_id, state, detail) VALUES (?1, ?2, ?3)");
  for (const auto& j : sweep.jobs()) {
    const std::string params = j.params();
    insert.reset();
    insert.bind(1, j.key()).bind(2, params).bind(3, j.istar).bind(4, j.re).bind(5, j.theta0);
    insert.bind(6, j.d2).bind(7, sweep.priority).bind(8, sweep.threads).bind(9, sweep.max_failures);
    insert.bind(10, sweep.base.checkpoint_every);
    insert.run();
    const bool fresh = db_.changes() == 1;
    find.reset();
    find.bind(1, params);
    if (!find.step()) db_.fail(SQLITE_ERROR, "a job vanished during submit");
    const std::int64_t id = find.integer(0);
    if (fresh) {
      ++r.new_jobs;
      queued.reset();
      queued.bind(1, id).bind(2, name_of(JobState::queued)).bind(3, "submitted by " + sweep.name);
      queued.run();
    } else {
      ++r.existing_jobs;
      raise.reset();
      raise.bind(1, id).bind(2, sweep.priority).run();
    }
    link.reset();
    link.bind(1, r.campaign_id).bind(2, id).run();
  }
  t.commit();
  return r;
}

std::optional<JobRow> Store::claim(int free_cores, int minute) {
  Transaction t(db_);
  const std::string sql = fmt::format(
      "SELECT {} FROM jobs j WHERE j.state = {} AND j.cancel_requested = 0 AND "
      "j.threads <= ?2 AND EXISTS (SELECT 1 FROM campaign_jobs cj JOIN campaigns c ON c.id = "
      "cj.campaign_id WHERE cj.job_id = j.id AND c.state = {} AND {}) "
      "ORDER BY j.priority DESC, j.id LIMIT 1",
      kJobColumns, sql_literal(JobState::queued), sql_literal(CampaignState::active), kInWindow);
  Statement pick(db_, sql.c_str());
  pick.bind(1, minute).bind(2, free_cores);
  if (!pick.step()) return std::nullopt;
  JobRow r = job_row(pick);
  pick.reset();
  Statement run(db_, fmt::format("UPDATE jobs SET state = {}, attempts = attempts + 1, "
                                 "started_at = {}, pid = NULL, message = '' WHERE id = ?1",
                                 sql_literal(JobState::running), kNow)
                         .c_str());
  run.bind(1, r.id).run();
  Statement attempt(db_, "INSERT INTO attempts (job_id, number) VALUES (?1, ?2)");
  attempt.bind(1, r.id).bind(2, r.attempts + 1).run();
  event(r.id, JobState::running, fmt::format("attempt {}", r.attempts + 1));
  t.commit();
  r.state = JobState::running;
  r.attempts += 1;
  return r;
}

void Store::set_worker(std::int64_t job, std::int64_t pid, bool resumed) {
  Transaction t(db_);
  Statement s(db_, fmt::format("UPDATE jobs SET pid = ?2 WHERE id = ?1 AND state = {}",
                               sql_literal(JobState::running))
                       .c_str());
  s.bind(1, job).bind(2, pid).run();
  Statement a(db_,
              "UPDATE attempts SET pid = ?2, resumed = ?3 WHERE job_id = ?1 AND number = "
              "(SELECT attempts FROM jobs WHERE id = ?1)");
  a.bind(1, job).bind(2, pid).bind(3, resumed ? 1 : 0).run();
  t.commit();
}

void Store::finish(std::int64_t id, const Outcome& o) {
  Transaction t(db_);
  Statement get(db_, fmt::format("SELECT {} FROM jobs j WHERE j.id = ?1", kJobColumns).c_str());
  get.bind(1, id);
  if (!get.step()) throw std::invalid_argument(fmt::format("no job {}", id));
  const JobRow j = job_row(get);
  get.reset();
  if (j.state != JobState::running) return;  // finished already (a second report is ignored)
  Statement close(db_, fmt::format("UPDATE attempts SET finished_at = {}, exit_code = ?2, "
                                   "signal = ?3, outcome = ?4 WHERE job_id = ?1 AND number = ?5",
                                   kNow)
                           .c_str());
  close.bind(1, id).bind(2, o.exit_code).bind(3, o.signal).bind(4, name_of(o.kind));
  close.bind(5, j.attempts).run();
  JobState next = JobState::failed;
  int failures = j.failures;
  if (j.cancel_requested || o.kind == AttemptEnd::cancelled) {
    next = JobState::cancelled;
  } else if (o.kind == AttemptEnd::done) {
    next = JobState::done;
  } else if (o.kind == AttemptEnd::diverged) {
    next = JobState::diverged;
  } else if (o.kind == AttemptEnd::interrupted || o.kind == AttemptEnd::lost) {
    next = JobState::queued;  // drained or orphaned: resumes from its checkpoint, not a failure
  } else {
    failures += 1;  // failed, killed
    next = failures < j.max_failures ? JobState::queued : JobState::failed;
  }
  if ((next == JobState::done || next == JobState::diverged) && o.result) {
    const run::RunRecord& r = *o.result;
    const StoredLabels l = stored_labels(r.labels);
    Statement res(db_,
                  "INSERT INTO results (job_id, status, re_measured, pattern, contact_regime, "
                  "pattern_confidence, contact_confidence, steps, seconds, result, "
                  "classifier_version) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
    res.bind(1, id).bind(2, name_of(next)).bind(3, r.re_measured).bind(4, l.pattern);
    res.bind(5, l.contact_regime).bind(6, l.pattern_confidence).bind(7, l.contact_confidence);
    res.bind(8, r.steps).bind(9, r.seconds).bind(10, run::to_json(r).dump());
    res.bind(11, std::int64_t(r.labels.classifier_version()));
    res.run();
  }
  const bool final = next != JobState::queued;
  Statement up(db_, fmt::format("UPDATE jobs SET state = ?2, failures = ?3, message = ?4, pid = "
                                "NULL, finished_at = {} WHERE id = ?1",
                                final ? kNow : "finished_at")
                        .c_str());
  up.bind(1, id).bind(2, name_of(next)).bind(3, failures).bind(4, o.message).run();
  event(id, next,
        name_of(o.kind) == name_of(next) ? o.message : name_of(o.kind) + ": " + o.message);
  t.commit();
}

bool Store::request_cancel(std::int64_t id) {
  Transaction t(db_);
  Statement now(db_,
                fmt::format("UPDATE jobs SET state = {}, finished_at = {} "
                            "WHERE id = ?1 AND state = {}",
                            sql_literal(JobState::cancelled), kNow, sql_literal(JobState::queued))
                    .c_str());
  now.bind(1, id).run();
  bool changed = db_.changes() == 1;
  if (changed) event(id, JobState::cancelled, "cancelled while queued");
  Statement later(db_, fmt::format("UPDATE jobs SET cancel_requested = 1 WHERE id = ?1 AND "
                                   "state = {}",
                                   sql_literal(JobState::running))
                           .c_str());
  later.bind(1, id).run();
  changed = changed || db_.changes() == 1;
  t.commit();
  return changed;
}

int Store::cancel_campaign(const std::string& name) {
  std::vector<std::int64_t> ids;
  {
    Statement s(db_,
                "SELECT cj.job_id FROM campaign_jobs cj JOIN campaigns c ON c.id = "
                "cj.campaign_id WHERE c.name = ?1");
    s.bind(1, name);
    while (s.step()) ids.push_back(s.integer(0));
  }
  Transaction t(db_);
  Statement c(db_, fmt::format("UPDATE campaigns SET state = {} WHERE name = ?1",
                               sql_literal(CampaignState::cancelled))
                       .c_str());
  c.bind(1, name).run();
  if (db_.changes() == 0)
    throw FieldError("", "no campaign named '" + name + "'", ErrorKind::not_found);
  // Jobs another active campaign still wants are left alone.
  Statement shared(db_, fmt::format("SELECT 1 FROM campaign_jobs cj JOIN campaigns c ON c.id = "
                                    "cj.campaign_id WHERE cj.job_id = ?1 AND c.state = {}",
                                    sql_literal(CampaignState::active))
                            .c_str());
  Statement now(db_,
                fmt::format("UPDATE jobs SET state = {}, finished_at = {} WHERE "
                            "id = ?1 AND state = {}",
                            sql_literal(JobState::cancelled), kNow, sql_literal(JobState::queued))
                    .c_str());
  Statement later(db_, fmt::format("UPDATE jobs SET cancel_requested = 1 WHERE id = ?1 AND "
                                   "state = {}",
                                   sql_literal(JobState::running))
                           .c_str());
  int n = 0;
  for (auto id : ids) {
    shared.reset();
    shared.bind(1, id);
    if (shared.step()) continue;
    now.reset();
    now.bind(1, id).run();
    if (db_.changes() == 1) event(id, JobState::cancelled, "campaign " + name + " cancelled"), ++n;
    later.reset();
    later.bind(1, id).run();
    n += db_.changes();
  }
  t.commit();
  return n;
}

bool Store::retry(std::int64_t id) {
  Transaction t(db_);
  Statement s(db_, fmt::format("UPDATE jobs SET state = {}, failures = 0, cancel_requested = 0, "
                               "message = '', finished_at = NULL WHERE id = ?1 AND state IN ({}, "
                               "{}, {})",
                               sql_literal(JobState::queued), sql_literal(JobState::failed),
                               sql_literal(JobState::diverged), sql_literal(JobState::cancelled))
                       .c_str());
  s.bind(1, id).run();
  if (db_.changes() != 1) return false;
  Statement drop(db_, "DELETE FROM results WHERE job_id = ?1");
  drop.bind(1, id).run();
  // A retried job's campaigns must be able to run it again.
  Statement revive(db_,
                   fmt::format("UPDATE campaigns SET state = {} WHERE id IN (SELECT campaign_id "
                               "FROM campaign_jobs WHERE job_id = ?1)",
                               sql_literal(CampaignState::active))
                       .c_str());
  revive.bind(1, id).run();
  event(id, JobState::queued, "retry");
  t.commit();
  return true;
}

std::optional<JobRow> Store::job(std::int64_t id) {
  Statement s(db_, fmt::format("SELECT {} FROM jobs j WHERE j.id = ?1", kJobColumns).c_str());
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return job_row(s);
}

std::vector<JobRow> Store::jobs(const std::string& campaign, std::optional<JobState> state) {
  const std::string sql = fmt::format(
      "SELECT {} FROM jobs j WHERE (?1 = '' OR j.id IN (SELECT cj.job_id FROM campaign_jobs cj "
      "JOIN campaigns c ON c.id = cj.campaign_id WHERE c.name = ?1)) AND (?2 = '' OR j.state = "
      "?2) ORDER BY j.id",
      kJobColumns);
  Statement s(db_, sql.c_str());
  s.bind(1, campaign).bind(2, state ? name_of(*state) : std::string());
  std::vector<JobRow> out;
  while (s.step()) out.push_back(job_row(s));
  return out;
}

std::vector<CampaignRow> Store::campaigns() {
  const auto states = enum_names(JobState{}).values();
  std::string counts;
  for (const auto st : states) counts += fmt::format(", SUM(j.state = {})", sql_literal(st));
  const std::string query = fmt::format(
      "SELECT c.id, c.name, c.state, c.created_at, c.priority, c.window_start, c.window_end, "
      "COUNT(j.id){} FROM campaigns c LEFT JOIN campaign_jobs cj ON cj.campaign_id = c.id LEFT "
      "JOIN jobs j ON j.id = cj.job_id GROUP BY c.id ORDER BY c.id",
      counts);
  Statement s(db_, query.c_str());
  std::vector<CampaignRow> out;
  while (s.step()) {
    CampaignRow c;
    c.id = s.integer(0);
    c.name = s.text(1);
    c.state = s.text(2);
    c.created_at = s.text(3);
    c.priority = int(s.integer(4));
    if (!s.is_null(5)) c.window = DayWindow{int(s.integer(5)), int(s.integer(6))};
    c.jobs = int(s.integer(7));
    for (std::size_t k = 0; k < states.size(); ++k)
      c.by_state[std::size_t(states[k])] = int(s.integer(8 + int(k)));
    out.push_back(c);
  }
  return out;
}

std::vector<std::int64_t> Store::out_of_window(int minute) {
  const std::string sql = fmt::format(
      "SELECT j.id FROM jobs j WHERE j.state = {} AND NOT EXISTS (SELECT 1 FROM "
      "campaign_jobs cj JOIN campaigns c ON c.id = cj.campaign_id WHERE cj.job_id = j.id AND "
      "c.state = {} AND {})",
      sql_literal(JobState::running), sql_literal(CampaignState::active), kInWindow);
  Statement s(db_, sql.c_str());
  s.bind(1, minute);
  std::vector<std::int64_t> out;
  while (s.step()) out.push_back(s.integer(0));
  return out;
}

std::vector<ResultRow> Store::results(const std::string& campaign) {
  auto rows = result_rows(campaign, 0);
  add_resolution_checks(rows, jobs(campaign));
  return rows;
}

std::optional<ResultRow> Store::result(std::int64_t job) {
  auto rows = result_rows("", job);
  if (rows.empty()) return std::nullopt;
  return rows[0];
}

std::optional<run::RunRecord> Store::result_document(std::int64_t job) {
  Statement q(db_, "SELECT result FROM results WHERE job_id = ?1");
  q.bind(1, job);
  if (!q.step()) return std::nullopt;
  try {
    return run::run_record_from_json(json::parse(q.text(0)));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::pair<double, int> Store::mean_seconds() {
  // A resumed run's `seconds` is its last attempt's only; its cell updates over its speed are
  // the whole job's (job 13 of the paper campaign: 847 s stored for ~1.7 h).
  Statement s(db_,
              "SELECT IFNULL(AVG(CASE WHEN json_extract(result, '$.mlups') > 0 AND "
              "json_extract(result, '$.cells') > 0 AND steps > 0 THEN steps * "
              "json_extract(result, '$.cells') / (json_extract(result, '$.mlups') * 1e6) "
              "ELSE seconds END), 0), COUNT(seconds) FROM results");
  s.step();
  return {s.real(0), int(s.integer(1))};
}

std::vector<double> Store::finished_mlups_per_thread() {
  const std::string query = fmt::format(
      "SELECT json_extract(r.result, '$.mlups'), j.threads FROM results r JOIN jobs j ON j.id = "
      "r.job_id WHERE r.status = {} AND json_extract(r.result, '$.mlups') > 0",
      sql_literal(JobState::done));
  Statement q(db_, query.c_str());
  std::vector<double> out;
  while (q.step()) out.push_back(q.real(0) / double(std::max<std::int64_t>(1, q.integer(1))));
  return out;
}

std::optional<json> Store::campaign_sweep(const std::string& name) {
  Statement s(db_, "SELECT sweep FROM campaigns WHERE name = ?1");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return json::parse(s.text(0));
}

std::vector<AttemptRow> Store::attempts(std::int64_t job) {
  Statement a(db_,
              "SELECT number, IFNULL(pid, 0), resumed, started_at, IFNULL(finished_at, ''), "
              "IFNULL(exit_code, -1), IFNULL(signal, 0), IFNULL(outcome, '') FROM attempts "
              "WHERE job_id = ?1 ORDER BY number");
  a.bind(1, job);
  std::vector<AttemptRow> out;
  while (a.step())
    out.push_back({int(a.integer(0)), a.integer(1), a.integer(2) != 0, a.text(3), a.text(4),
                   a.text(7), int(a.integer(5)), int(a.integer(6))});
  return out;
}

std::vector<EventRow> Store::events_after(std::int64_t id, int limit) {
  Statement q(db_,
              "SELECT id, job_id, at, state, detail FROM events WHERE id > ?1 ORDER BY id "
              "LIMIT ?2");
  q.bind(1, id).bind(2, limit);
  std::vector<EventRow> out;
  while (q.step()) out.push_back({q.integer(0), q.integer(1), q.text(2), q.text(3), q.text(4)});
  return out;
}

std::int64_t Store::last_event_id() {
  Statement q(db_, "SELECT IFNULL(MAX(id), 0) FROM events");
  q.step();
  return q.integer(0);
}

std::vector<ResultRow> Store::result_rows(const std::string& campaign, std::int64_t job) {
  Statement s(db_,
              "SELECT j.id, j.key, j.params, j.istar, j.re, j.theta0, j.d2, r.status, "
              "r.re_measured, r.pattern, r.contact_regime, r.pattern_confidence, "
              "r.contact_confidence, r.steps, r.seconds, json_extract(r.result, "
              "'$.re_on_target'), json_extract(r.result, '$.code.commit'), "
              "json_extract(r.result, '$.scene_hash'), r.classifier_version FROM results r "
              "JOIN jobs j ON j.id = "
              "r.job_id WHERE (?1 = '' OR j.id IN (SELECT cj.job_id FROM campaign_jobs cj JOIN "
              "campaigns c ON c.id = cj.campaign_id WHERE c.name = ?1)) AND (?2 = 0 OR j.id = ?2) "
              "ORDER BY j.id");
  s.bind(1, campaign).bind(2, job);
  std::vector<ResultRow> out;
  auto real = [&](int i) { return s.is_null(i) ? std::nullopt : std::optional<double>(s.real(i)); };
  auto text = [&](int i) {
    return s.is_null(i) ? std::nullopt : std::optional<std::string>(s.text(i));
  };
  while (s.step()) {
    ResultRow r;
    r.job = s.integer(0);
    r.key = s.text(1);
    r.params = json::parse(s.text(2));
    r.istar = s.real(3), r.re = s.real(4), r.theta0 = s.real(5), r.d2 = s.real(6);
    r.status = enum_from_name<JobState>(s.text(7), "results.status");
    r.re_measured = real(8);
    // A label stored by an older build that the tables do not know reads as not decided, so
    // that one row cannot make the table unreadable (settler reclassify relabels it).
    try {
      if (!s.is_null(9)) r.pattern = analysis::Pattern::row(int(s.integer(9)));
    } catch (const std::invalid_argument&) {
    }
    try {
      r.contact_regime = analysis::contact_from_text(s.text(10));
    } catch (const std::invalid_argument&) {
    }
    r.pattern_confidence = real(11), r.contact_confidence = real(12);
    if (!s.is_null(13)) r.steps = s.integer(13);
    r.seconds = real(14);
    // Whether the run landed within its target's tolerance (null: a result from before runs
    // said so), and the code and scene behind the row (null: from before).
    if (!s.is_null(15)) r.re_on_target = s.integer(15) != 0;
    r.commit = text(16);
    // Built from a dirty tree (or outside a checkout): no commit rebuilds it.
    if (r.commit) r.rebuildable = rebuildable_commit(*r.commit);
    r.scene_hash = text(17);
    r.classifier_version = int(s.integer(18));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::int64_t> Store::relabel(const std::vector<Relabel>& changes) {
  Transaction t(db_);
  std::vector<std::int64_t> unreadable;
  for (const auto& x : changes) {
    auto r = result_document(x.job);
    if (!r) {
      unreadable.push_back(x.job);
      continue;
    }
    r->labels = x.labels;
    const StoredLabels l = stored_labels(r->labels);
    Statement up(db_,
                 "UPDATE results SET pattern = ?2, contact_regime = ?3, pattern_confidence = ?4, "
                 "contact_confidence = ?5, result = ?6, classifier_version = ?7 WHERE job_id = ?1");
    up.bind(1, x.job).bind(2, l.pattern);
    up.bind(3, l.contact_regime).bind(4, l.pattern_confidence).bind(5, l.contact_confidence);
    up.bind(6, run::to_json(*r).dump()).bind(7, std::int64_t(r->labels.classifier_version()));
    up.run();
  }
  t.commit();
  return unreadable;
}

}  // namespace settler::orchestrator
