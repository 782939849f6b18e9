// HTTP routes (see server.hpp). httplib.h comes last: its <resolv.h> defines a macro (_res)
// that breaks Eigen headers included after it, and the orchestrator's headers bring Eigen in.
#include "server.hpp"

#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "daemon.hpp"
#include "estimate.hpp"
#include "openapi.hpp"
#include "pages.hpp"
#include "report.hpp"
#include "store.hpp"
#include "svg.hpp"
#include "sweep.hpp"
// (last, see above)
#include <httplib.h>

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
  const fs::path tmp = path.string() + ".tmp";
  {
    const mode_t old = ::umask(077);
    std::ofstream out(tmp);
    ::umask(old);
    out << t << "\n";
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write the API token");
  }
  fs::permissions(tmp, fs::perms::owner_read | fs::perms::owner_write);
  fs::rename(tmp, path);
  return t;
}

namespace {

// One store connection per request thread (SQLite connections are not shared across threads).
orch::Store& store_for(const fs::path& state) {
  thread_local std::map<std::string, std::unique_ptr<orch::Store>> stores;
  auto& s = stores[state.string()];
  if (!s) s = std::make_unique<orch::Store>(state / "settler.db");
  return *s;
}

void send_json(httplib::Response& res, const json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

// {"error": message, "field": the sweep field it names, if any}
void send_error(httplib::Response& res, int status, const std::string& message) {
  json j = {{"error", message}};
  const auto colon = message.find(':');
  if (message.rfind("sweep.", 0) == 0 && colon != std::string::npos)
    j["field"] = message.substr(6, colon - 6);
  send_json(res, j, status);
}

std::optional<std::int64_t> job_id(const std::string& s) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used == s.size() && v > 0) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

json job_json(const orch::JobRow& j) {
  return {{"job", j.id},
          {"key", j.key},
          {"params", json::parse(j.params)},
          {"istar", j.istar},
          {"re", j.re},
          {"theta0", j.theta0},
          {"d2", j.d2},
          {"state", j.state},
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

// Jobs with their results: the diagram's points.
json diagram_points(orch::Store& store, const std::string& campaign) {
  std::map<std::int64_t, json> results;
  for (auto& r : store.results(campaign)) results[r["job"].get<std::int64_t>()] = r;
  json points = json::array();
  for (const auto& j : store.jobs(campaign)) {
    json p = {{"job", j.id},
              {"istar", j.istar},
              {"re", j.re},
              {"theta0", j.theta0},
              {"d2", j.d2},
              {"state", j.state},
              {"re_measured", nullptr},
              {"pattern", "unclassified"},
              {"contact_regime", "unclassified"}};
    if (const auto it = results.find(j.id); it != results.end()) {
      for (const char* k :
           {"re_measured", "pattern", "contact_regime", "pattern_confidence", "contact_confidence"})
        p[k] = it->second[k];
    }
    points.push_back(p);
  }
  return points;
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

// A path under a job's directory, or nothing if it leaves it (.., absolute, links outside).
std::optional<fs::path> inside(const fs::path& dir, const std::string& rel) {
  if (rel.empty() || rel[0] == '/' || rel.find('\0') != std::string::npos) return std::nullopt;
  for (const auto& part : fs::path(rel))
    if (part == "..") return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(dir, ec);
  if (ec) return std::nullopt;
  const fs::path full = fs::canonical(dir / rel, ec);
  if (ec) return std::nullopt;
  const std::string b = base.string() + "/", f = full.string();
  if (f.compare(0, b.size(), b) != 0) return std::nullopt;
  if (!fs::is_regular_file(full, ec)) return std::nullopt;
  return full;
}

}  // namespace

WebServer::WebServer(WebOptions o) : o_(std::move(o)), http_(std::make_unique<httplib::Server>()) {
  orch::prepare_state_directory(o_.state);
  token_ = ensure_token(o_.state);
  { orch::Store migrate_once(o_.state / "settler.db"); }
  const int threads = o_.threads;
  http_->new_task_queue = [threads] { return new httplib::ThreadPool(std::size_t(threads)); };
  http_->set_payload_max_length(o_.max_body_bytes);
  http_->set_keep_alive_max_count(1000);
  // Headers and body go out in separate writes: without TCP_NODELAY, Nagle's algorithm holds
  // the body until the client's delayed ACK, 40 ms a request (measured: 44 ms, 225 req/s).
  http_->set_tcp_nodelay(true);
  routes();
}

WebServer::~WebServer() {
  stop();
}

void WebServer::start() {
  port_ = o_.port == 0 ? http_->bind_to_any_port(o_.host)
                       : (http_->bind_to_port(o_.host, o_.port) ? o_.port : -1);
  if (port_ <= 0)
    throw std::runtime_error(
        fmt::format("cannot listen on {}:{} (in use? another --port)", o_.host, o_.port));
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  // Serving before start() returns: a stop() that came earlier would be lost and join hang.
  for (int i = 0; i < 5000 && !http_->is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void WebServer::stop() {
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
}

void WebServer::routes() {
  auto& s = *http_;
  const fs::path state = o_.state;
  const std::string token = token_;
  const std::size_t max_jobs = o_.max_sweep_jobs;
  // Writes need the token; checked first, so a refused request touches nothing.
  auto authorised = [token](const httplib::Request& req, httplib::Response& res) {
    const std::string h = req.get_header_value("Authorization");
    if (h == "Bearer " + token) return true;
    res.set_header("WWW-Authenticate", "Bearer");
    send_error(res, 401,
               h.empty() ? "this request writes: send Authorization: Bearer <token> (the token is "
                           "in STATE/api-token)"
                         : "the bearer token is wrong");
    return false;
  };
  s.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          send_error(res, 500, std::string("internal error: ") + e.what());
        } catch (...) {
          send_error(res, 500, "internal error");
        }
      });
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413)
      send_error(res, 413, "the request body is larger than the server accepts");
    else if (res.status == 404)
      send_error(res, 404, "no such resource: " + req.path);
    else
      send_error(res, res.status, "request refused");
  });

  s.Get("/api/v1/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(openapi_document(), "application/json");
  });
  s.Get("/api/v1/health", [state](const httplib::Request&, httplib::Response& res) {
    send_json(res, {{"ok", true}, {"daemon", orch::daemon_pid(state)}});
  });

  // Campaigns.
  s.Post("/api/v1/campaigns", [=](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    json doc;
    try {
      doc = json::parse(req.body);
    } catch (const json::parse_error& e) {
      return send_error(res, 400, std::string("the body is not valid JSON: ") + e.what());
    }
    orch::SweepLimits limits;
    limits.max_jobs = max_jobs;
    try {
      const auto sweep = orch::sweep_from_json(doc, limits);
      auto& store = store_for(state);
      const auto e = orch::estimate(sweep, store, int(std::thread::hardware_concurrency()));
      const auto r = store.submit(sweep);
      send_json(res,
                {{"campaign", sweep.name},
                 {"id", r.campaign_id},
                 {"new_jobs", r.new_jobs},
                 {"existing_jobs", r.existing_jobs},
                 {"estimate", e.to_json()}},
                201);
    } catch (const orch::SweepTooLarge& e) {
      send_error(res, 413, e.what());
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      send_error(res, m.find("exists already") != std::string::npos ? 409 : 400, m);
    }
  });
  s.Get("/api/v1/campaigns", [=](const httplib::Request&, httplib::Response& res) {
    send_json(res, orch::status(store_for(state), state, int(std::thread::hardware_concurrency())));
  });
  s.Get(R"(/api/v1/campaigns/([^/]+))", [=](const httplib::Request& req, httplib::Response& res) {
    auto& store = store_for(state);
    const std::string name = req.matches[1];
    const auto st = orch::status(store, state, int(std::thread::hardware_concurrency()));
    for (const auto& c : st["campaigns"])
      if (c["campaign"] == name) {
        json jobs = json::array();
        for (const auto& j : store.jobs(name)) jobs.push_back(job_json(j));
        json out = c;
        out["jobs_list"] = jobs;
        return send_json(res, out);
      }
    send_error(res, 404, "no campaign named '" + name + "'");
  });
  s.Post(R"(/api/v1/campaigns/([^/]+)/cancel)",
         [=](const httplib::Request& req, httplib::Response& res) {
           if (!authorised(req, res)) return;
           try {
             send_json(res, {{"cancelled", store_for(state).cancel_campaign(req.matches[1])}});
           } catch (const std::invalid_argument& e) {
             send_error(res, 404, e.what());
           }
         });

  // Jobs.
  s.Get("/api/v1/jobs", [=](const httplib::Request& req, httplib::Response& res) {
    const std::string st = req.get_param_value("state");
    static const std::set<std::string> states{"",         "queued", "running",  "done",
                                              "diverged", "failed", "cancelled"};
    if (!states.count(st))
      return send_error(res, 400,
                        "state: '" + st +
                            "' is not one of queued, running, done, "
                            "diverged, failed, cancelled");
    json out = json::array();
    for (const auto& j : store_for(state).jobs(req.get_param_value("campaign"), st))
      out.push_back(job_json(j));
    send_json(res, out);
  });
  s.Get(R"(/api/v1/jobs/([^/]+))", [=](const httplib::Request& req, httplib::Response& res) {
    const auto id = job_id(req.matches[1]);
    if (!id)
      return send_error(res, 400, "job: '" + std::string(req.matches[1]) + "' is not a job id");
    auto& store = store_for(state);
    const auto j = store.job(*id);
    if (!j) return send_error(res, 404, fmt::format("no job {}", *id));
    json out = job_json(*j);
    if (const auto r = store.result(*id)) out["result"] = *r;
    orch::Statement a(
        store.db(),
        "SELECT number, IFNULL(pid, 0), resumed, started_at, IFNULL(finished_at, ''), "
        "IFNULL(exit_code, -1), IFNULL(signal, 0), IFNULL(outcome, '') FROM attempts "
        "WHERE job_id = ?1 ORDER BY number");
    a.bind(1, *id);
    json attempts = json::array();
    while (a.step())
      attempts.push_back({{"number", a.integer(0)},
                          {"pid", a.integer(1)},
                          {"resumed", a.integer(2) != 0},
                          {"started_at", a.text(3)},
                          {"finished_at", a.text(4)},
                          {"exit_code", a.integer(5)},
                          {"signal", a.integer(6)},
                          {"outcome", a.text(7)}});
    out["attempts"] = attempts;
    send_json(res, out);
  });
  for (const char* action : {"cancel", "retry"}) {
    const std::string act = action;
    s.Post(fmt::format(R"(/api/v1/jobs/([^/]+)/{})", act),
           [=](const httplib::Request& req, httplib::Response& res) {
             if (!authorised(req, res)) return;
             const auto id = job_id(req.matches[1]);
             if (!id) return send_error(res, 400, "job: not a job id");
             auto& store = store_for(state);
             const auto j = store.job(*id);
             if (!j) return send_error(res, 404, fmt::format("no job {}", *id));
             const bool ok = act == "cancel" ? store.request_cancel(*id) : store.retry(*id);
             if (!ok)
               return send_error(res, 409,
                                 fmt::format("job {} is {}: it cannot be {}", *id, j->state,
                                             act == "cancel" ? "cancelled" : "retried"));
             send_json(res, job_json(*store.job(*id)));
           });
  }
  s.Get(R"(/api/v1/jobs/([^/]+)/artifacts)",
        [=](const httplib::Request& req, httplib::Response& res) {
          const auto id = job_id(req.matches[1]);
          if (!id) return send_error(res, 400, "job: not a job id");
          const auto j = store_for(state).job(*id);
          if (!j) return send_error(res, 404, fmt::format("no job {}", *id));
          const fs::path dir = orch::job_directory(state, j->key);
          json files = json::array();
          std::error_code ec;
          if (fs::is_directory(dir, ec))
            for (auto it = fs::recursive_directory_iterator(dir, ec);
                 it != fs::recursive_directory_iterator(); ++it)
              if (it->is_regular_file(ec) && it->path().extension() != ".tmp")
                files.push_back({{"path", fs::relative(it->path(), dir).string()},
                                 {"bytes", it->file_size(ec)}});
          send_json(res, files);
        });
  s.Get(R"(/api/v1/jobs/([^/]+)/artifacts/(.+))",
        [=](const httplib::Request& req, httplib::Response& res) {
          const auto id = job_id(req.matches[1]);
          if (!id) return send_error(res, 400, "job: not a job id");
          const auto j = store_for(state).job(*id);
          if (!j) return send_error(res, 404, fmt::format("no job {}", *id));
          const std::string rel = req.matches[2];
          const auto file = inside(orch::job_directory(state, j->key), rel);
          if (!file)
            return send_error(res, 404, fmt::format("job {} has no artifact '{}'", *id, rel));
          std::ifstream in(*file, std::ios::binary);
          std::string body((std::istreambuf_iterator<char>(in)), {});
          res.set_content(std::move(body), content_type(*file));
        });
  s.Get(R"(/api/v1/jobs/([^/]+)/observables)", [=](const httplib::Request& req,
                                                   httplib::Response& res) {
    const auto id = job_id(req.matches[1]);
    if (!id) return send_error(res, 400, "job: not a job id");
    const auto j = store_for(state).job(*id);
    if (!j) return send_error(res, 404, fmt::format("no job {}", *id));
    const auto csv = observables_columns(orch::job_directory(state, j->key) / "observables.csv");
    if (!csv) return send_error(res, 404, fmt::format("job {} has no observables yet", *id));
    send_json(res, *csv);
  });

  // The phase diagram.
  s.Get("/api/v1/diagram", [=](const httplib::Request& req, httplib::Response& res) {
    send_json(res, {{"campaign", req.get_param_value("campaign")},
                    {"points", diagram_points(store_for(state), req.get_param_value("campaign"))}});
  });
  s.Get("/api/v1/diagram.svg", [=](const httplib::Request& req, httplib::Response& res) {
    const std::string c = req.get_param_value("campaign");
    res.set_content(diagram_svg(diagram_points(store_for(state), c),
                                c.empty() ? "all campaigns" : "campaign " + c),
                    "image/svg+xml");
  });

  // Server-sent events: job state changes from ?after= (or Last-Event-ID) on, for up to
  // ?seconds= (default 300; browsers reconnect with Last-Event-ID).
  s.Get("/api/v1/events", [=](const httplib::Request& req, httplib::Response& res) {
    std::int64_t after = 0;
    const std::string from = req.has_header("Last-Event-ID") ? req.get_header_value("Last-Event-ID")
                                                             : req.get_param_value("after");
    if (!from.empty()) {
      const auto v = job_id(from);
      if (!v && from != "0") return send_error(res, 400, "after: not an event id");
      after = v.value_or(0);
    }
    double seconds = 300;
    if (req.has_param("seconds")) {
      try {
        seconds = std::stod(req.get_param_value("seconds"));
      } catch (const std::exception&) {
        return send_error(res, 400, "seconds: not a number");
      }
      if (!(seconds >= 0 && seconds <= 3600)) return send_error(res, 400, "seconds: in [0, 3600]");
    }
    auto last = std::make_shared<std::int64_t>(after);
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(long(seconds * 1000));
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream", [state, last, end](std::size_t, httplib::DataSink& sink) {
          auto& store = store_for(state);
          orch::Statement q(store.db(),
                            "SELECT e.id, e.at, e.job_id, e.state, e.detail FROM events e WHERE "
                            "e.id > ?1 ORDER BY e.id LIMIT 500");
          q.bind(1, *last);
          std::string out;
          while (q.step()) {
            *last = q.integer(0);
            out += fmt::format("id: {}\nevent: job\ndata: {}\n\n", *last,
                               json{{"id", *last},
                                    {"at", q.text(1)},
                                    {"job", q.integer(2)},
                                    {"state", q.text(3)},
                                    {"detail", q.text(4)}}
                                   .dump());
          }
          if (out.empty()) out = ": keep-alive\n\n";
          if (!sink.write(out.data(), out.size())) return false;
          if (std::chrono::steady_clock::now() >= end) {
            sink.done();
            return true;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          return true;
        });
  });

  // Pages.
  s.Get("/", [=](const httplib::Request& req, httplib::Response& res) {
    const std::string c = req.get_param_value("campaign");
    auto& store = store_for(state);
    orch::Statement last(store.db(), "SELECT IFNULL(MAX(id), 0) FROM events");
    last.step();
    res.set_content(diagram_page(diagram_svg(diagram_points(store, c),
                                             c.empty() ? "all campaigns" : "campaign " + c),
                                 store.campaigns(), c, long(last.integer(0))),
                    "text/html; charset=utf-8");
  });
  s.Get(R"(/jobs/([^/]+))", [=](const httplib::Request& req, httplib::Response& res) {
    const auto id = job_id(req.matches[1]);
    auto& store = store_for(state);
    const auto j = id ? store.job(*id) : std::nullopt;
    if (!j) {
      res.status = 404;
      return res.set_content(not_found_page("no job " + std::string(req.matches[1])),
                             "text/html; charset=utf-8");
    }
    const json result = store.result(*id).value_or(json());
    res.set_content(job_page(*j, result, orch::job_directory(state, j->key)),
                    "text/html; charset=utf-8");
  });
  s.Get(R"(/campaigns/([^/]+))", [=](const httplib::Request& req, httplib::Response& res) {
    auto& store = store_for(state);
    const std::string name = req.matches[1];
    const auto st = orch::status(store, state, int(std::thread::hardware_concurrency()));
    for (const auto& c : st["campaigns"])
      if (c["campaign"] == name)
        return res.set_content(campaign_page(c, store.jobs(name)), "text/html; charset=utf-8");
    res.status = 404;
    res.set_content(not_found_page("no campaign " + name), "text/html; charset=utf-8");
  });
}

}  // namespace settler::web
