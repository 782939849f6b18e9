// The API's routes and pages over the HTTP layer (see server.hpp, http.hpp), one function per
// resource. Handlers throw HttpError for a refusal; the layer turns it (and anything else
// thrown) into a JSON error, so no request can end the process.
#include "server.hpp"
#include "analysis/classifier.hpp"
#include "common/build_info.hpp"
#include "io/run_directory.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "campaign_report.hpp"
#include "common/field_error.hpp"
#include "compare.hpp"
#include "daemon.hpp"
#include "estimate.hpp"
#include "http.hpp"
#include "io/atomic_file.hpp"
#include "io/strict_json.hpp"
#include "job_files.hpp"
#include "motion_view.hpp"
#include "openapi.hpp"
#include "pages.hpp"
#include "report.hpp"
#include "sqlite.hpp"
#include "store.hpp"
#include "svg.hpp"
#include "sweep.hpp"

namespace settler::web {

namespace fs = std::filesystem;
using nlohmann::json;
namespace orch = settler::orchestrator;

std::string ensure_token(const fs::path& state) {
  const fs::path path = state / "api-token";
  if (std::ifstream in(path); in) {
    std::string t;
    std::getline(in, t);
    if (t.size() >= 32) return t;
  }
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 32; ++i) t += fmt::format("{:02x}", rd() & 0xff);
  io::write_atomically(path, t + "\n", fs::perms::owner_read | fs::perms::owner_write);
  return t;
}

namespace {

// One store connection per thread (SQLite connections are not shared across threads).
orch::Store& store_for(const fs::path& state) {
  thread_local std::map<std::string, std::unique_ptr<orch::Store>> stores;
  auto& s = stores[state.string()];
  if (!s) s = std::make_unique<orch::Store>(state / "settler.db");
  return *s;
}

// The store's quick_check for /health, run at most once a minute per state directory (it
// reads the whole file): "" when sound.
std::string store_problem(const fs::path& state) {
  static std::mutex m;
  static std::map<std::string, std::pair<std::chrono::steady_clock::time_point, std::string>> last;
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(m);
    const auto it = last.find(state.string());
    if (it != last.end() && now - it->second.first < std::chrono::seconds(60))
      return it->second.second;
  }
  std::string problem;
  try {
    problem = store_for(state).integrity_problem();
  } catch (const std::exception& e) {
    problem = e.what();
  }
  std::lock_guard lock(m);
  last[state.string()] = {now, problem};
  return problem;
}

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

void reply(HttpResponse& res, const json& j, int status = 200) {
  res.status = status;
  res.content_type = "application/json";
  res.body = dump(j);
}

void reply_html(HttpResponse& res, std::string html, int status = 200) {
  res.status = status;
  res.content_type = "text/html; charset=utf-8";
  res.body = std::move(html);
}

struct Context {
  fs::path state;
  std::string token;
  std::size_t max_sweep_jobs = 10000;
  std::function<json()> health;         // the server's own counts
  std::function<json()> daemon_health;  // the daemon's report, when it runs in this process
};

// Writes need the token; checked first, so a refused request touches nothing. The header must
// be exactly "Bearer <token>", compared in constant time.
void require_token(const Context& ctx, const HttpRequest& req) {
  const std::string h = req.header("Authorization");
  if (equal_in_constant_time(h, "Bearer " + ctx.token)) return;
  throw HttpError(401, h.empty() ? "this request writes: send Authorization: Bearer <token> (the "
                                   "token is in STATE/api-token)"
                                 : "the bearer token is wrong");
}

std::optional<std::int64_t> job_id(const std::string& s) {
  if (s.empty() || s.size() > 18 || s[0] == '0') return std::nullopt;
  for (char c : s)
    if (c < '0' || c > '9') return std::nullopt;
  return std::stoll(s);
}

// An optional whole-number query parameter in [lo, hi], or the 400 that names it.
std::size_t count_param(const HttpRequest& req, const std::string& name, std::size_t fallback,
                        std::size_t lo, std::size_t hi) {
  if (!req.has_param(name)) return fallback;
  const auto v = job_id(req.param(name));
  if (!v || std::size_t(*v) < lo || std::size_t(*v) > hi)
    throw HttpError(400, fmt::format("{}: a whole number in [{}, {}]", name, lo, hi), name);
  return std::size_t(*v);
}

// The job's directory if it is a real one (not a symlink, under a real jobs/); else a path that
// does not exist, so that every read finds nothing (a queued job has no directory yet).
fs::path job_dir(const Context& ctx, const orch::JobRow& j) {
  return readable_job_directory(ctx.state, j.key);
}

// The job named by the route's first group, or the 400/404 that says why not.
orch::JobRow with_job(const Context& ctx, const HttpRequest& req, int group = 1) {
  const auto id = job_id(req.matches.at(std::size_t(group)));
  if (!id)
    throw HttpError(400, "job: '" + req.matches[std::size_t(group)] + "' is not a job id", "job");
  auto j = store_for(ctx.state).job(*id);
  if (!j) throw HttpError(404, fmt::format("no job {}", *id));
  return *j;
}

json job_json(const orch::JobRow& j) {
  return {{"job", j.id},
          {"key", j.key},
          {"params", json::parse(j.params)},
          {"istar", j.istar},
          {"re", j.re},
          {"theta0", j.theta0},
          {"d2", j.d2},
          {"state", name_of(j.state)},
          {"message", j.message},
          {"threads", j.threads},
          {"priority", j.priority},
          {"attempts", j.attempts},
          {"failures", j.failures},
          {"max_failures", j.max_failures},
          {"cancel_requested", j.cancel_requested},
          {"created_at", j.created_at},
          {"started_at", j.started_at},
          {"finished_at", j.finished_at}};
}

const char* content_type(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".json") return "application/json";
  if (e == ".csv") return "text/csv";
  if (e == ".txt" || e == ".log") return "text/plain; charset=utf-8";
  if (e == ".xmf") return "application/xml";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".png") return "image/png";
  if (e == ".h5") return "application/x-hdf5";
  return "application/octet-stream";
}

// A job's own file below its directory, reached through no symbolic link and ending in a plain
// file (web/job_files.hpp), so that neither a link nor a hard link placed there exposes the token
// or the database.
std::optional<fs::path> inside(const fs::path& dir, const std::string& rel) {
  if (rel.empty() || rel[0] == '/' || rel.find('\0') != std::string::npos) return std::nullopt;
  fs::path at = dir;
  struct stat st {};
  for (const auto& part : fs::path(rel)) {
    if (part == ".." || part == "." || part.empty()) return std::nullopt;
    at /= part;
    if (::lstat(at.c_str(), &st) != 0 || S_ISLNK(st.st_mode)) return std::nullopt;
  }
  if (!plain_file(at)) return std::nullopt;
  return at;
}

// The HTTP status of a refusal, from its kind (never from its words).
int status_of(ErrorKind k) {
  switch (k) {
    case ErrorKind::invalid:
      return 400;
    case ErrorKind::conflict:
      return 409;
    case ErrorKind::not_found:
      return 404;
    case ErrorKind::too_large:
      return 413;
    case ErrorKind::unfit:
      return 422;
  }
  return 400;
}

HttpError http_error(const FieldError& e) {
  return HttpError(status_of(e.kind()), e.what(), e.field());
}

void add_service_routes(HttpServer& s, const Context& ctx) {
  s.route("GET", "/api/v1/openapi.json",
          [](const HttpRequest&, HttpResponse& res) { res.body = openapi_document(); });
  s.route("GET", "/api/v1/health", [ctx](const HttpRequest&, HttpResponse& res) {
    json h = {{"ok", true}, {"daemon", orch::daemon_pid(ctx.state)}};
    // The code answering (a daemon started from the same binary stores rows with it).
    h["build"] = {{"version", build_version()},
                  {"commit", build_commit()},
                  {"rebuildable", rebuildable_commit(build_commit())}};
    if (ctx.health) h["http"] = ctx.health();
    // A full disk or a read-only state directory: the service answers, but claims no job.
    const json d = ctx.daemon_health ? ctx.daemon_health() : json::object();
    const std::string problem = d.value("storage_problem", "");
    h["storage"] = problem.empty() ? json(nullptr)
                                   : json{{"problem", problem}, {"since", d.value("since", "")}};
    h["claiming_jobs"] = d.value("claiming", true);
    if (!problem.empty()) h["ok"] = false;
    const std::string damage = store_problem(ctx.state);
    h["store"] = {{"quick_check", damage.empty() ? "ok" : damage}};
    if (!damage.empty()) h["ok"] = false;
    reply(res, h);
  });
}

void add_campaign_routes(HttpServer& s, const Context& ctx) {
  s.route("POST", "/api/v1/campaigns", [ctx](const HttpRequest& req, HttpResponse& res) {
    require_token(ctx, req);
    json doc;
    try {
      doc = io::parse_strict_json(req.body);
    } catch (const io::JsonDocumentError& e) {
      throw HttpError(400, std::string("the body is not accepted: ") + e.what(), e.field);
    }
    orch::SweepLimits limits;
    limits.max_jobs = ctx.max_sweep_jobs;
    limits.memory_bytes = orch::service_memory(ctx.state);
    limits.cores = orch::service_cores(ctx.state);
    try {
      const auto sweep = orch::sweep_from_json(doc, limits);
      auto& store = store_for(ctx.state);
      const auto e = orch::estimate(sweep, store, orch::service_cores(ctx.state));
      const auto r = store.submit(sweep);
      reply(res,
            {{"campaign", sweep.name},
             {"id", r.campaign_id},
             {"new_jobs", r.new_jobs},
             {"existing_jobs", r.existing_jobs},
             {"estimate", e.to_json()}},
            201);
    } catch (const FieldError& e) {
      throw http_error(e);
    } catch (const std::invalid_argument& e) {
      throw HttpError(400, e.what());
    }
  });
  s.route("GET", "/api/v1/campaigns", [ctx](const HttpRequest&, HttpResponse& res) {
    reply(res, orch::status(store_for(ctx.state), ctx.state, orch::service_cores(ctx.state)));
  });
  s.route("GET", "/api/v1/campaigns/{name}", [ctx](const HttpRequest& req, HttpResponse& res) {
    auto& store = store_for(ctx.state);
    const std::string name = req.matches[1];
    const auto st = orch::status(store, ctx.state, orch::service_cores(ctx.state));
    for (const auto& c : st["campaigns"])
      if (c["campaign"] == name) {
        json jobs = json::array();
        for (const auto& j : store.jobs(name)) jobs.push_back(job_json(j));
        json out = c;
        out["jobs_list"] = jobs;
        return reply(res, out);
      }
    throw HttpError(404, "no campaign named '" + name + "'");
  });
  s.route("POST", "/api/v1/campaigns/{name}/cancel",
          [ctx](const HttpRequest& req, HttpResponse& res) {
            require_token(ctx, req);
            try {
              reply(res, {{name_of(orch::JobState::cancelled),
                           store_for(ctx.state).cancel_campaign(req.matches[1])}});
            } catch (const FieldError& e) {
              throw http_error(e);
            }
          });
}

void add_job_routes(HttpServer& s, const Context& ctx) {
  s.route("GET", "/api/v1/jobs", [ctx](const HttpRequest& req, HttpResponse& res) {
    const std::string st = req.param("state");
    const auto state = enum_names(orch::JobState{}).find(st);
    if (!st.empty() && !state)
      throw HttpError(
          400, fmt::format("state: '{}' is not one of {}", st, enum_names(orch::JobState{}).list()),
          "state");
    json out = json::array();
    for (const auto& j : store_for(ctx.state).jobs(req.param("campaign"), state))
      out.push_back(job_json(j));
    reply(res, out);
  });
  s.route("GET", "/api/v1/jobs/{id}", [ctx](const HttpRequest& req, HttpResponse& res) {
    const auto j = with_job(ctx, req);
    auto& store = store_for(ctx.state);
    json out = job_json(j);
    if (const auto r = store.result(j.id)) out["result"] = orch::to_json(*r);
    json attempts = json::array();
    for (const auto& a : store.attempts(j.id))
      attempts.push_back({{"number", a.number},
                          {"pid", a.pid},
                          {"resumed", a.resumed},
                          {"started_at", a.started_at},
                          {"finished_at", a.finished_at},
                          {"exit_code", a.exit_code},
                          {"signal", a.signal},
                          {"outcome", a.outcome}});
    out["attempts"] = attempts;
    reply(res, out);
  });
  for (const std::string act : {"cancel", "retry"}) {
    s.route(
        "POST", "/api/v1/jobs/{id}/" + act, [ctx, act](const HttpRequest& req, HttpResponse& res) {
          require_token(ctx, req);
          const auto j = with_job(ctx, req);
          auto& store = store_for(ctx.state);
          const bool ok = act == "cancel" ? store.request_cancel(j.id) : store.retry(j.id);
          if (!ok)
            throw HttpError(
                409, fmt::format("job {} is {}: it cannot be {}", j.id, name_of(j.state),
                                 act == "cancel" ? name_of(orch::JobState::cancelled) : "retried"));
          reply(res, job_json(*store.job(j.id)));
        });
  }
}

// A job's files, its motion (frames and snapshots) and its observables.
void add_job_file_routes(HttpServer& s, const Context& ctx) {
  s.route("GET", "/api/v1/jobs/{id}/artifacts", [ctx](const HttpRequest& req, HttpResponse& res) {
    const auto j = with_job(ctx, req);
    const fs::path dir = job_dir(ctx, j);
    json files = json::array();
    std::error_code ec;
    if (fs::is_directory(dir, ec))
      for (auto it = fs::recursive_directory_iterator(dir, ec);
           it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!plain_file(it->path()) || it->path().extension() == ".tmp") continue;
        files.push_back({{"path", fs::relative(it->path(), dir).string()},
                         {"bytes", std::int64_t(it->file_size(ec))}});
      }
    reply(res, files);
  });
  s.route("GET", "/api/v1/jobs/{id}/artifacts/{file...}",
          [ctx](const HttpRequest& req, HttpResponse& res) {
            const auto j = with_job(ctx, req);
            const std::string rel = req.matches[2];
            const auto file = inside(job_dir(ctx, j), rel);
            if (!file) throw HttpError(404, fmt::format("job {} has no artifact '{}'", j.id, rel));
            // Opened without following a link and without blocking (a FIFO put there would
            // hold the thread), then checked again on the descriptor itself; streamed from it,
            // so a checkpoint of gigabytes costs the daemon no memory (issue 38: 16 GETs of a
            // 22 MB file had taken it from 14 to 480 MB).
            const auto open = open_plain_file(*file);
            if (!open) throw HttpError(404, fmt::format("job {} has no artifact '{}'", j.id, rel));
            std::tie(res.file_fd, res.file_bytes) = *open;
            res.content_type = content_type(*file);
          });
  // The motion as the job page draws it: frames for the animation, and the snapshot figure.
  s.route("GET", "/api/v1/jobs/{id}/motion", [ctx](const HttpRequest& req, HttpResponse& res) {
    const auto j = with_job(ctx, req);
    const std::size_t frames = count_param(req, "frames", 120, 2, 400);
    std::vector<std::string> names;
    const auto m = job_motion(job_dir(ctx, j), frames, &names);
    if (!m) throw HttpError(404, fmt::format("job {} has no trajectory yet", j.id));
    reply(res, motion_json(*m, names));
  });
  s.route("GET", "/api/v1/jobs/{id}/motion.svg", [ctx](const HttpRequest& req, HttpResponse& res) {
    const auto j = with_job(ctx, req);
    const std::size_t n = count_param(req, "snapshots", 12, 2, 40);
    std::vector<std::string> names;
    const auto m = job_motion(job_dir(ctx, j), n, &names);
    if (!m) throw HttpError(404, fmt::format("job {} has no trajectory yet", j.id));
    res.content_type = "image/svg+xml";
    res.body = motion_svg(*m, names);
  });
  s.route("GET", "/api/v1/jobs/{id}/observables", [ctx](const HttpRequest& req, HttpResponse& res) {
    const auto j = with_job(ctx, req);
    const auto csv = observables_columns(io::RunDirectory{job_dir(ctx, j)}.observables());
    if (!csv) throw HttpError(404, fmt::format("job {} has no observables yet", j.id));
    reply(res, *csv);
  });
}

// The paper's diagram beneath the points, unless ?reference=none.
json reference_overlay(const HttpRequest& req) {
  const std::string r = req.param("reference");
  if (r == "none") return nullptr;
  if (!r.empty() && r != "paper")
    throw HttpError(400, "reference: '" + r + "' (allowed: paper, none)", "reference");
  return orch::paper_reference();
}

void add_diagram_routes(HttpServer& s, const Context& ctx) {
  s.route("GET", "/api/v1/diagram", [ctx](const HttpRequest& req, HttpResponse& res) {
    reply(res, {{"campaign", req.param("campaign")},
                {"points", diagram_points(store_for(ctx.state), req.param("campaign"))}});
  });
  s.route("GET", "/api/v1/diagram.svg", [ctx](const HttpRequest& req, HttpResponse& res) {
    const std::string c = req.param("campaign");
    res.content_type = "image/svg+xml";
    res.body = diagram_svg(diagram_points(store_for(ctx.state), c),
                           c.empty() ? "all campaigns" : "campaign " + c, reference_overlay(req));
  });
}

// Server-sent events: job state changes from ?after= (or Last-Event-ID) on, for up to
// ?seconds= (default 300; browsers reconnect with Last-Event-ID). The HTTP layer parks the
// connection between feeds: an open stream holds no thread.
void add_event_routes(HttpServer& s, const Context& ctx) {
  s.route("GET", "/api/v1/events", [ctx](const HttpRequest& req, HttpResponse& res) {
    std::int64_t after = 0;
    const std::string from =
        req.has_header("Last-Event-ID") ? req.header("Last-Event-ID") : req.param("after");
    if (!from.empty()) {
      const auto v = job_id(from);
      if (!v && from != "0") throw HttpError(400, "after: not an event id", "after");
      after = v.value_or(0);
    }
    double seconds = 300;
    if (req.has_param("seconds")) {
      const std::string t = req.param("seconds");
      char* end = nullptr;
      seconds = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size())
        throw HttpError(400, "seconds: not a number", "seconds");
      if (!(seconds >= 0 && seconds <= 3600))
        throw HttpError(400, "seconds: in [0, 3600]", "seconds");
    }
    auto last = std::make_shared<std::int64_t>(after);
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(long(seconds * 1000));
    const fs::path state = ctx.state;
    res.content_type = "text/event-stream";
    res.headers.push_back({"Cache-Control", "no-cache"});
    res.stream = [state, last, end]() {
      std::string out;
      for (const auto& e : store_for(state).events_after(*last, 500)) {
        *last = e.id;
        out += fmt::format("id: {}\nevent: job\ndata: {}\n\n", e.id,
                           dump({{"id", e.id},
                                 {"at", e.at},
                                 {"job", e.job},
                                 {"state", e.state},
                                 {"detail", e.detail}}));
      }
      if (out.empty()) out = ": keep-alive\n\n";
      return StreamChunk{out, std::chrono::steady_clock::now() < end};
    };
  });
}

void add_page_routes(HttpServer& s, const Context& ctx) {
  s.route("GET", "/", [ctx](const HttpRequest& req, HttpResponse& res) {
    const std::string c = req.param("campaign");
    auto& store = store_for(ctx.state);
    reply_html(res, diagram_page(diagram_svg(diagram_points(store, c),
                                             c.empty() ? "all campaigns" : "campaign " + c,
                                             reference_overlay(req)),
                                 store.campaigns(), c, long(store.last_event_id())));
  });
  s.route("GET", "/jobs/{id}", [ctx](const HttpRequest& req, HttpResponse& res) {
    const auto id = job_id(req.matches[1]);
    auto& store = store_for(ctx.state);
    const auto j = id ? store.job(*id) : std::nullopt;
    if (!j) return reply_html(res, not_found_page("no job " + req.matches[1]), 404);
    reply_html(res, job_page(*j, store.result(*id), store.result_document(*id), job_dir(ctx, *j)));
  });
  s.route("GET", "/campaigns/{name}", [ctx](const HttpRequest& req, HttpResponse& res) {
    auto& store = store_for(ctx.state);
    const std::string name = req.matches[1];
    const auto st = orch::status(store, ctx.state, orch::service_cores(ctx.state));
    for (const auto& c : st["campaigns"])
      if (c["campaign"] == name) return reply_html(res, campaign_page(c, store.jobs(name)));
    reply_html(res, not_found_page("no campaign " + name), 404);
  });
  // The report to send (web/campaign_report.hpp): what `settler report --campaign NAME` writes.
  s.route("GET", "/campaigns/{name}/report", [ctx](const HttpRequest& req, HttpResponse& res) {
    auto& store = store_for(ctx.state);
    try {
      reply_html(res, campaign_report(store, ctx.state, req.matches[1]));
    } catch (const std::invalid_argument& e) {
      reply_html(res, not_found_page(e.what()), 404);
    }
  });
}

}  // namespace

WebServer::WebServer(WebOptions o) : o_(std::move(o)) {
  orch::prepare_state_directory(o_.state);
  token_ = ensure_token(o_.state);
  { orch::Store migrate_once(o_.state / "settler.db"); }
  HttpLimits limits = o_.limits;
  limits.max_body_bytes = o_.max_body_bytes;
  http_ = std::make_unique<HttpServer>(limits);
  routes();
}

WebServer::~WebServer() {
  stop();
}

void WebServer::start() {
  http_->start(o_.host, o_.port);
  port_ = http_->port();
}

void WebServer::stop() {
  if (http_) http_->stop();
}

void WebServer::routes() {
  Context ctx{o_.state, token_, o_.max_sweep_jobs, {}, o_.daemon_health};
  HttpServer* http = http_.get();
  ctx.health = [http] {
    const auto c = http->counts();
    return json{{"connections", c.connections},
                {"waiting_for_head", c.waiting},
                {"streams", c.streams},
                {"closed_for_slow_heads", c.closed_for_slow_heads},
                {"closed_for_room", c.closed_for_room},
                {"refused_heads", c.refused_heads}};
  };
  // Every write needs the token, decided from the head: a refused write never waits for its body.
  http_->set_head_check([ctx](const HttpRequest& req) {
    if (req.method != "GET" && req.method != "HEAD") require_token(ctx, req);
  });
  add_service_routes(*http_, ctx);
  add_campaign_routes(*http_, ctx);
  add_job_routes(*http_, ctx);
  add_job_file_routes(*http_, ctx);
  add_diagram_routes(*http_, ctx);
  add_event_routes(*http_, ctx);
  add_page_routes(*http_, ctx);
  // The store's own failures, said as what they are: a full disk is 507, a state directory that
  // takes no writes 503 (issue 38: both were 500 "database or disk is full").
  http_->set_error_mapper([state = o_.state](const std::exception& e) -> std::optional<HttpError> {
    const auto* db = dynamic_cast<const orch::DbError*>(&e);
    if (!db) return std::nullopt;
    // SQLite says SQLITE_FULL, or, when the WAL's write fails for want of space, SQLITE_IOERR.
    struct statvfs fs {};
    const bool no_room = ::statvfs(state.c_str(), &fs) == 0 &&
                         double(fs.f_bavail) * double(fs.f_frsize) < double(1 << 20);
    if (db->code() == SQLITE_FULL || (db->code() == SQLITE_IOERR && no_room))
      return HttpError(507, std::string("the state directory's disk is full: nothing was "
                                        "changed; free space and send it again (") +
                                e.what() + ")");
    if (db->code() == SQLITE_READONLY || db->code() == SQLITE_IOERR ||
        db->code() == SQLITE_CANTOPEN || db->code() == SQLITE_BUSY)
      return HttpError(503, std::string("the store cannot take this now: ") + e.what());
    return std::nullopt;
  });
}

}  // namespace settler::web
