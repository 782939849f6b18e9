// The daemon's HTTP face under attack (issue 20): requests that crashed it, framing it used to
// accept, clients that held every worker, and links that exposed the state directory. Each test
// failed on the cpp-httplib server this replaced; all of them run against the real server on
// loopback, the malformed requests written byte by byte.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

#include "raw_client.hpp"
#include "seed.hpp"
#include "server.hpp"
#include "store.hpp"

using namespace settler;
namespace fs = std::filesystem;
using nlohmann::json;
using test::RawConnection;
using test::small_sweep;
using test::status_of;

namespace {

struct Hardening : ::testing::Test {
  fs::path state;
  std::unique_ptr<web::WebServer> server;
  int port = 0;
  std::size_t body_limit = 64 * 1024;

  void start(web::HttpLimits limits = {}, bool seed = true) {
    if (seed)
      state = test::seeded_state(::testing::UnitTest::GetInstance()->current_test_info()->name());
    web::WebOptions o;
    o.state = state;
    o.port = 0;
    o.max_body_bytes = body_limit;
    o.max_sweep_jobs = 50;
    o.limits = limits;
    server = std::make_unique<web::WebServer>(o);
    server->start();
    port = server->port();
  }
  void SetUp() override { start(); }
  void TearDown() override {
    if (server) server->stop();
  }

  std::string get(const std::string& target) {
    return "GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  }
  std::string post(const std::string& target, const std::string& body,
                   const std::string& extra = "Content-Type: application/json\r\n",
                   bool with_token = true) {
    return "POST " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n" + extra +
           (with_token ? "Authorization: Bearer " + server->token() + "\r\n" : "") +
           "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  }
  static json body_of(const std::string& response) {
    const auto at = response.find("\r\n\r\n");
    return json::parse(response.substr(at + 4));
  }

  // p95 of `n` health requests, each on a new connection, in ms (a failed one counts 10 s).
  double health_p95_ms(int n = 20) {
    std::vector<double> ms;
    for (int i = 0; i < n; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const int s = status_of(port, get("/api/v1/health"));
      const double dt =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ms.push_back(s == 200 ? dt : 10000.0);
    }
    std::sort(ms.begin(), ms.end());
    return ms[std::size_t(0.95 * (n - 1) + 0.5)];
  }

  int campaigns() {
    orchestrator::Store s(state / "settler.db");
    return int(s.campaigns().size());
  }
};

}  // namespace

TEST_F(Hardening, InvalidUtf8PathsGet400AndTheServerLives) {
  // Each of these aborted the daemon: the 404 body was built from the decoded path.
  for (const char* target : {"/%ff", "/api/v1/%ff", "/x%c3%28", "/api/v1/jobs/1/artifacts/%c0%ae",
                             "/api/v1/campaigns/%ff", "/api/v1/diagram?campaign=%ff"}) {
    std::string response;
    EXPECT_EQ(status_of(port, get(target), &response), 400) << target;
    EXPECT_NE(response.find("UTF-8"), std::string::npos) << response;
  }
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
}

TEST_F(Hardening, RequestFramingIsStrict) {
  const std::string b = small_sweep("framing").dump();
  const std::string t = "Authorization: Bearer " + server->token() + "\r\n";
  const std::string head = "POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nConnection: close\r\n" +
                           t + "Content-Type: application/json\r\n";
  auto n = std::to_string(b.size());
  // Two different Content-Lengths; Content-Length with Transfer-Encoding; a signed length.
  EXPECT_EQ(status_of(port, head + "Content-Length: " + n + "\r\nContent-Length: 3\r\n\r\n" + b),
            400);
  EXPECT_EQ(
      status_of(port, head + "Content-Length: " + n + "\r\nTransfer-Encoding: chunked\r\n\r\n" + b),
      400);
  EXPECT_EQ(status_of(port, head + "Content-Length: +" + n + "\r\n\r\n" + b), 400);
  // A write whose body is not JSON by its type.
  EXPECT_EQ(status_of(port, post("/api/v1/campaigns", b, "Content-Type: text/plain\r\n")), 415);
  EXPECT_EQ(status_of(port, post("/api/v1/campaigns", b, "")), 415);
  // Duplicate keys: the last would have won.
  std::string response;
  EXPECT_EQ(status_of(port,
                      post("/api/v1/campaigns",
                           R"({"settler_sweep": 1, "name": "dup", "istar": [0.0286],
                               "re": [50], "re": [500], "fidelity": {"deq": 8}})"),
                      &response),
            400);
  EXPECT_EQ(body_of(response)["field"], "re") << response;
  EXPECT_EQ(campaigns(), 1);
  // The token exactly: a trailing space or tab, another character or a NUL and more is another
  // token (or no token at all).
  for (const std::string& tail :
       {std::string(" "), std::string("\t"), std::string("x"), std::string("\0junk", 5)}) {
    const std::string req =
        "POST /api/v1/jobs/4/cancel HTTP/1.1\r\nHost: x\r\nConnection: "
        "close\r\nAuthorization: Bearer " +
        server->token() + tail + "\r\nContent-Length: 0\r\n\r\n";
    const int s = status_of(port, req);
    EXPECT_TRUE(s == 401 || s == 400) << s;
  }
  orchestrator::Store store(state / "settler.db");
  EXPECT_EQ(store.job(4)->state, settler::orchestrator::JobState::queued);
}

TEST_F(Hardening, WrongMethodsGet405WithAllow) {
  std::string response;
  for (const char* m : {"PUT", "DELETE", "PATCH"}) {
    const std::string req =
        std::string(m) + " /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
    EXPECT_EQ(status_of(port, req, &response), 405) << m;
    EXPECT_NE(response.find("Allow: GET, HEAD, POST"), std::string::npos) << response;
  }
  EXPECT_EQ(status_of(port, get("/api/v1/jobs/4/cancel"), &response), 405);
  EXPECT_NE(response.find("Allow: POST"), std::string::npos) << response;
  EXPECT_EQ(status_of(port, "DELETE /nowhere HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"),
            404);
}

TEST_F(Hardening, BadNumbersAndNamesGet400NamingTheField) {
  struct Case {
    std::string body, field;
  };
  const std::vector<Case> cases = {
      {R"({"settler_sweep": 1, "name": "a", "istar": [0.0286], "re": [50], "theta0": [1e-310]})",
       "theta0[0]"},
      {R"({"settler_sweep": 1, "name": "b", "istar": [0.0286],
           "re": {"from": 20, "to": 80, "count": 3, "scale": 5}})",
       "re.scale"},
      {R"({"settler_sweep": 1, "name": "c", "istar": [0.0286], "re": [50], "theta0": 1e999})",
       "theta0"},
      {R"({"settler_sweep": 1, "name": "d", "istar": [0.0286], "re": [50], "run": {"steps": 1.5}})",
       "run.steps"},
      {"{\"settler_sweep\": 1, \"name\": \"bad\xff\xfe\", \"istar\": [0.0286], \"re\": [50]}",
       "name"},
      // A disk 1.13 cells thick at every point: the knob is the sweep's fidelity.deq.
      {R"({"settler_sweep": 1, "name": "f", "istar": [0.00597], "re": [50], "fidelity": {"deq": 6}})",
       "fidelity.deq"},
  };
  for (const auto& c : cases) {
    std::string response;
    EXPECT_EQ(status_of(port, post("/api/v1/campaigns", c.body), &response), 400) << c.body;
    const json j = body_of(response);
    if (!c.field.empty()) {
      EXPECT_EQ(j.value("field", ""), c.field) << response;
    }
    EXPECT_EQ(j["error"].get<std::string>().find("internal"), std::string::npos) << response;
  }
  EXPECT_EQ(campaigns(), 1);
}

TEST_F(Hardening, LinksInAJobDirectoryAreNeitherListedNorServed) {
  orchestrator::Store s(state / "settler.db");
  const fs::path dir = orchestrator::job_directory(state, s.job(1)->key);
  fs::create_symlink("../../api-token", dir / "token-link");
  fs::create_symlink(state / "settler.db", dir / "db-link");
  fs::create_symlink("/etc/passwd", dir / "passwd");
  fs::create_directory_symlink(state, dir / "state-dir");
  fs::create_hard_link(state / "api-token", dir / "token-hard");
  std::string response;
  ASSERT_EQ(status_of(port, get("/api/v1/jobs/1/artifacts"), &response), 200);
  for (const char* name :
       {"token-link", "db-link", "passwd", "state-dir", "token-hard", "api-token"})
    EXPECT_EQ(response.find(name), std::string::npos) << name << " listed: " << response;
  EXPECT_NE(response.find("observables.csv"), std::string::npos);
  for (const char* name : {"token-link", "db-link", "passwd", "token-hard", "state-dir/api-token",
                           "state-dir/settler.db"}) {
    EXPECT_EQ(status_of(port, get(std::string("/api/v1/jobs/1/artifacts/") + name), &response), 404)
        << name;
    EXPECT_EQ(response.find(server->token()), std::string::npos) << name;
  }
}

TEST_F(Hardening, HeldEventStreamsLeaveTheApiAnswering) {
  for (int streams : {16, 32}) {
    std::vector<RawConnection> held;
    for (int i = 0; i < streams; ++i) {
      held.emplace_back(port, "127.0.0." + std::to_string(2 + i % 8));
      held.back().send(get("/api/v1/events?after=0&seconds=60"));
    }
    for (auto& h : held) EXPECT_NE(h.read(3000, "event: job").find("200 OK"), std::string::npos);
    const double p95 = health_p95_ms();
    EXPECT_LT(p95, 100.0) << streams << " streams";
    std::printf("  %d held event streams: health p95 %.1f ms\n", streams, p95);
  }
}

TEST_F(Hardening, SlowHeaderClientsLeaveTheApiAnswering) {
  // 32 clients from 8 addresses, each sending its head a few bytes at a time.
  std::vector<RawConnection> slow;
  for (int i = 0; i < 32; ++i) {
    slow.emplace_back(port, "127.0.0." + std::to_string(2 + i % 8));
    slow.back().send("GET /api/v1/health HTTP/1.1\r\nHo");
  }
  std::vector<double> p95s;
  for (int round = 0; round < 3; ++round) {
    for (auto& s : slow) s.send("s");
    p95s.push_back(health_p95_ms());
  }
  for (double p : p95s) EXPECT_LT(p, 100.0);
  std::printf("  32 slow-header clients: health p95 %.1f %.1f %.1f ms\n", p95s[0], p95s[1],
              p95s[2]);
}

TEST_F(Hardening, AStalledHeadIsClosedAtTheDeadline) {
  server->stop();
  web::HttpLimits l;
  l.header_timeout_ms = 600;
  start(l);
  RawConnection c(port);
  c.send("GET /api/v1/health HTTP/1.1\r\n");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(c.closed_by_peer(3000));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(s, 0.4);
  EXPECT_LT(s, 1.5);
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
}

TEST_F(Hardening, CapsOnStreamsAndConnectionsAnswerOrCloseAtOnce) {
  server->stop();
  web::HttpLimits l;
  l.max_streams = 4;
  l.max_connections_per_client = 6;
  l.max_connections = 40;
  l.max_waiting_per_client = 32;
  start(l);
  // Streams past the cap: 503 with Retry-After, at once.
  std::vector<RawConnection> streams;
  for (int i = 0; i < 4; ++i) {
    streams.emplace_back(port, "127.0.0.2");
    streams.back().send(get("/api/v1/events?seconds=60"));
    EXPECT_NE(streams.back().read(2000, "keep-alive").find("200 OK"), std::string::npos);
  }
  RawConnection fifth(port, "127.0.0.3");
  fifth.send(get("/api/v1/events?seconds=60"));
  EXPECT_EQ(fifth.status(), 503);
  EXPECT_NE(fifth.last().find("Retry-After"), std::string::npos);
  // 127.0.0.2 has 4 requests being served (its streams); two more reach its cap of 6, and the
  // next one is answered 503 at once, while other addresses are served.
  // (Two writes whose head has come and whose body has not: served, and waiting.)
  std::vector<RawConnection> two;
  for (int i = 0; i < 2; ++i) {
    two.emplace_back(port, "127.0.0.2");
    two.back().send("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                    server->token() +
                    "\r\nContent-Type: application/json\r\nContent-Length: 50\r\n\r\n");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  RawConnection over(port, "127.0.0.2");
  over.send(get("/api/v1/health"));
  EXPECT_EQ(over.status(2000), 503);
  EXPECT_NE(over.last().find("Retry-After"), std::string::npos);
  EXPECT_LT(health_p95_ms(), 100.0);
  // Idle connections are not requests: 40 from one address and 100 from others stay open
  // (past the per-address cap of 32 idle ones, the oldest are closed for the newer), and the
  // API answers.
  std::vector<RawConnection> idle;
  for (int i = 0; i < 140; ++i)
    idle.emplace_back(port, i < 40 ? "127.0.1.1" : "127.0.1." + std::to_string(2 + i % 10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_LT(health_p95_ms(), 100.0);
  const json h = json::parse(test::body_of_get(port, "/api/v1/health"));
  EXPECT_EQ(h["http"]["closed_for_room"], 8) << h.dump();
}

TEST(HttpDeadline, AClientWhoseHeadArrivedInTimeIsServedWhenTheServerIsBehind) {
  // One loop thread, busy in a slow handler for longer than the head deadline: a second client
  // sends its whole head at once meanwhile. Its bytes wait in the socket, unread by a server
  // that is behind, so the deadline must not close it (it did: found by fuzz_http on a loaded
  // machine, where a health check was shut unanswered).
  web::HttpLimits l;
  l.loop_threads = 1;
  l.header_timeout_ms = 300;
  web::HttpServer http(l);
  http.route("GET", "/slow", [](const web::HttpRequest&, web::HttpResponse& res) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    res.body = "{}";
  });
  http.route("GET", "/fast",
             [](const web::HttpRequest&, web::HttpResponse& res) { res.body = "{}"; });
  http.start("127.0.0.1", 0);
  RawConnection fast(http.port());  // accepted while the loop is idle: its deadline runs
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  RawConnection slow(http.port());
  slow.send("GET /slow HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  fast.send("GET /fast HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(slow.status(5000), 200);
  EXPECT_EQ(fast.status(5000), 200);
  // A client that stalls mid-head is still closed at the deadline once the server has caught up.
  RawConnection stalled(http.port());
  stalled.send("GET /fast HTTP/1.1\r\n");
  EXPECT_TRUE(stalled.closed_by_peer(3000));
  http.stop();
}

// Issue 38, 1: a long path segment overflowed std::regex's recursion on a server thread and
// killed the daemon, with no token needed. Routes are matched in one pass now, and a path over
// the limit gets 414.
TEST_F(Hardening, LongPathsGet414AndTheServerLives) {
  for (const std::string& target : {"/api/v1/jobs/1/artifacts/" + std::string(30000, 'a'),
                                    "/api/v1/jobs/" + std::string(60000, 'a'),
                                    "/api/v1/campaigns/" + std::string(5000, 'a') + "/cancel"}) {
    std::string response;
    EXPECT_EQ(status_of(port, get(target), &response), 414) << response.substr(0, 200);
  }
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
  // Just under the limit: matched, and answered by the route's handler (no such job id).
  std::string response;
  EXPECT_EQ(status_of(port, get("/api/v1/jobs/" + std::string(4000, '9')), &response), 400)
      << response.substr(0, 200);
  EXPECT_EQ(response.find("longer than"), std::string::npos) << response.substr(0, 200);
  EXPECT_EQ(status_of(port, get("/api/v1/jobs/4/artifacts/" + std::string(3000, 'a'))), 404);
}

// Issue 38, 2: a value nested 100 000 deep (a 600 kB body) killed the daemon in a recursive copy.
TEST_F(Hardening, DeeplyNestedBodiesGet400NamingTheField) {
  std::string nested;
  for (int i = 0; i < 100000; ++i) nested += "{\"a\":";
  nested += "1" + std::string(100000, '}');
  const std::string body =
      R"({"settler_sweep": 1, "name": "deep", "istar": [0.0286], "re": )" + nested + "}";
  server->stop();
  body_limit = 1 << 20;  // (the fixture's 64 KiB would refuse it for its size)
  start();
  std::string response;
  EXPECT_EQ(status_of(port, post("/api/v1/campaigns", body), &response), 400)
      << response.substr(0, 300);
  EXPECT_EQ(body_of(response)["field"], "re") << response.substr(0, 300);
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
  EXPECT_EQ(campaigns(), 1);
}

// Issue 38, 13: a campaign named `a/b` or `../../etc` was created and could then be neither viewed
// nor cancelled; names of spaces only or with U+0085, U+202E, U+2028 were accepted.
TEST_F(Hardening, CampaignNamesFollowOneRuleRefusedAtSubmit) {
  for (const std::string& name :
       std::vector<std::string>{"a/b", "../../etc", "   ", "x\u0085y", "\u202Eevil", "a\u2028b",
                                ".hidden", "-flag", std::string(101, 'a'), ""}) {
    json sweep = small_sweep("x");
    sweep["name"] = name;
    std::string response;
    EXPECT_EQ(status_of(port, post("/api/v1/campaigns", sweep.dump()), &response), 400) << name;
    EXPECT_EQ(body_of(response)["field"], "name") << response;
    EXPECT_NE(response.find("A-Z a-z 0-9"), std::string::npos) << response;
  }
  EXPECT_EQ(campaigns(), 1);
  // What the rule allows is created and can be viewed.
  json sweep = small_sweep("x");
  sweep["name"] = "Fig12_d-eq.16";
  EXPECT_EQ(status_of(port, post("/api/v1/campaigns", sweep.dump())), 201);
  EXPECT_EQ(status_of(port, get("/api/v1/campaigns/Fig12_d-eq.16")), 200);
}

// Issue 38, 10: %00 ended the decoded path, so `/api/v1/health%00x` answered 200 and
// `result.json%00.png` served result.json.
TEST_F(Hardening, ANulInThePathOrQueryGets400) {
  for (const char* target : {"/api/v1/health%00x", "/api/v1/jobs/1/artifacts/result.json%00.png",
                             "/api/v1/diagram?campaign=seeded%00x", "/%00", "/api/v1/jobs%00"}) {
    std::string response;
    EXPECT_EQ(status_of(port, get(target), &response), 400) << target;
    EXPECT_NE(response.find("NUL"), std::string::npos) << response;
  }
  // Escapes still decode, and a bad escape stays as it is.
  EXPECT_EQ(status_of(port, get("/api/v1/%68ealth")), 200);
  EXPECT_EQ(status_of(port, get("/api/v1/health?x=%zz")), 200);
}

namespace {

// The resident memory of this process (the server runs in it), from /proc.
long resident_kib() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace

// Issue 38, 6: artifacts were read whole into memory and copied again into the response: 16
// GETs of a 22 MB checkpoint took the daemon from 14 to 480 MB. They are streamed from the
// descriptor now. Four clients each fetch a 256 MiB (sparse) file at once.
TEST_F(Hardening, LargeArtifactsAreStreamedInBoundedMemory) {
  orchestrator::Store s(state / "settler.db");
  const fs::path big = orchestrator::job_directory(state, s.job(1)->key) / "checkpoint.h5";
  const std::uint64_t bytes = 256ull << 20;
  { std::ofstream f(big, std::ios::binary); }
  fs::resize_file(big, bytes);
  const long before = resident_kib();
  long peak = before;
  std::vector<std::thread> clients;
  std::vector<std::uint64_t> got(4, 0);
  std::vector<std::string> heads(4);
  std::atomic<bool> done{false};
  std::thread watch([&] {
    while (!done) {
      peak = std::max(peak, resident_kib());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  for (int i = 0; i < 4; ++i)
    clients.emplace_back([&, i] {
      RawConnection c(port);
      c.send(get("/api/v1/jobs/1/artifacts/checkpoint.h5"));
      got[std::size_t(i)] = c.drain(60000, &heads[std::size_t(i)]);
    });
  for (auto& t : clients) t.join();
  done = true;
  watch.join();
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(heads[std::size_t(i)].rfind("HTTP/1.1 200", 0), 0u) << heads[std::size_t(i)];
    EXPECT_GT(got[std::size_t(i)], bytes) << i;  // the file and the head
    EXPECT_LT(got[std::size_t(i)], bytes + 1024) << i;
  }
  EXPECT_LT(peak - before, 50 * 1024) << "resident memory grew by " << (peak - before) << " KiB";
  // A FIFO in its place is neither opened nor waited on.
  fs::remove(big);
  ASSERT_EQ(::mkfifo(big.c_str(), 0644), 0);
  EXPECT_EQ(status_of(port, get("/api/v1/jobs/1/artifacts/checkpoint.h5")), 404);
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
}

// Issue 38, 14: 200 random bytes written into settler.db after its header: /health said ok while
// every read answered 500. Damage found at start refuses the start with the way to recover (here
// and in settler serve: test_cli); damage that comes later is in /health's store.quick_check.
TEST_F(Hardening, ADamagedStoreIsRefusedAtStartAndReportedByHealth) {
  // Later: a table's page damaged under the running server (read by a connection of its own).
  {
    std::fstream f(state / "settler.db", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);  // the second page's b-tree header
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) f.put(char(rng() & 0xff));
  }
  std::string response;
  ASSERT_EQ(status_of(port, get("/api/v1/health"), &response), 200) << response;
  const json h = body_of(response);
  EXPECT_FALSE(h["ok"].get<bool>()) << h.dump();
  ASSERT_TRUE(h.contains("store")) << h.dump();
  EXPECT_NE(h["store"]["quick_check"].get<std::string>(), "ok") << h.dump();
  // At start: page 1 after the file header (the issue's damage) refuses the server.
  server->stop();
  {
    std::fstream f(state / "settler.db", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    for (int i = 0; i < 200; ++i) f.put(char((i * 73 + 11) & 0xff));
  }
  try {
    start({}, false);
    FAIL() << "started on a damaged store";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(".recover"), std::string::npos) << e.what();
  }
  server.reset();
}

// Issue 38, 7: a sweep at d_eq 64 (~87 GB a job) was queued on a 24 GB machine. A sweep whose
// jobs would not fit, as many at once as the cores run, is refused with 422 and the figures.
TEST_F(Hardening, ASweepWhoseJobsWouldNotFitInMemoryGets422) {
  json sweep = small_sweep("huge");
  sweep["fidelity"] = {{"deq", 64}};
  std::string response;
  EXPECT_EQ(status_of(port, post("/api/v1/campaigns", sweep.dump()), &response), 422) << response;
  const std::string error = body_of(response)["error"];
  EXPECT_NE(error.find("GB"), std::string::npos) << error;
  EXPECT_NE(error.find("--max-memory"), std::string::npos) << error;
  EXPECT_EQ(campaigns(), 1);
}

// Issue 38, 8 (part): on a full disk POST /campaigns and /jobs/N/cancel answered 500 "database
// or disk is full". They answer 507 with the reason, and nothing is changed.
TEST_F(Hardening, AFullDiskIsAnswered507) {
  server->stop();
  const fs::path mnt =
      fs::temp_directory_path() / ("settler-test-web-full-" + std::to_string(::getpid()));
  fs::create_directories(mnt);
  if (std::system(("mount -t tmpfs -o size=4m tmpfs '" + mnt.string() + "'").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  struct Unmount {
    fs::path p;
    ~Unmount() {
      if (std::system(("umount -l '" + p.string() + "'").c_str()) != 0) {
      }
    }
  } unmount{mnt};
  fs::copy(state, mnt / "state", fs::copy_options::recursive);
  state = mnt / "state";
  start({}, false);
  {  // fill what is left of the disk
    std::ofstream fill(mnt / "fill", std::ios::binary);
    const std::string block(1 << 16, 'x');
    while (fill.write(block.data(), block.size())) {
    }
  }
  std::string response;
  EXPECT_EQ(
      status_of(port, post("/api/v1/campaigns", small_sweep("on-a-full-disk").dump()), &response),
      507)
      << response;
  EXPECT_NE(response.find("full"), std::string::npos) << response;
  EXPECT_EQ(status_of(port, post("/api/v1/jobs/4/cancel", ""), &response), 507) << response;
  fs::remove(mnt / "fill");
  EXPECT_EQ(campaigns(), 1);
  server->stop();
}

// Issue 38, 9: the /jobs/N page listed linked files with their resolved names and sizes; a job
// directory that is itself a symlink was followed (jobs/<key> -> .. served api-token); a FIFO
// named observables.csv plus four GETs held every server thread.
TEST_F(Hardening, LinksAndFifosAreNeitherListedNorReadAnywhere) {
  orchestrator::Store s(state / "settler.db");
  const fs::path dir = orchestrator::job_directory(state, s.job(1)->key);
  fs::create_symlink("../../api-token", dir / "token-link");
  fs::create_hard_link(state / "api-token", dir / "token-hard");
  std::string page;
  ASSERT_EQ(status_of(port, get("/jobs/1"), &page), 200);
  for (const char* name : {"token-link", "token-hard"})
    EXPECT_EQ(page.find(name), std::string::npos) << name << " listed on the page";
  // Job 2's directory replaced by a link to the state directory.
  const fs::path dir2 = orchestrator::job_directory(state, s.job(2)->key);
  fs::remove_all(dir2);
  fs::create_directory_symlink("../", dir2);
  std::string response;
  EXPECT_EQ(status_of(port, get("/api/v1/jobs/2/artifacts/api-token"), &response), 404);
  EXPECT_EQ(response.find(server->token()), std::string::npos);
  ASSERT_EQ(status_of(port, get("/api/v1/jobs/2/artifacts"), &response), 200);
  EXPECT_EQ(response.find("api-token"), std::string::npos) << response;
  ASSERT_EQ(status_of(port, get("/jobs/2"), &page), 200);
  EXPECT_EQ(page.find("settler.db"), std::string::npos);
  // Job 3's observables.csv a FIFO: four readers at once, and the server still answers.
  const fs::path dir3 = orchestrator::job_directory(state, s.job(3)->key);
  fs::remove(dir3 / "observables.csv");
  ASSERT_EQ(::mkfifo((dir3 / "observables.csv").c_str(), 0644), 0);
  std::vector<std::thread> readers;
  for (int i = 0; i < 4; ++i)
    readers.emplace_back(
        [&, i] { status_of(port, get(i % 2 ? "/jobs/3" : "/api/v1/jobs/3/observables")); });
  for (auto& t : readers) t.join();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  EXPECT_EQ(status_of(port, get("/api/v1/jobs/3/observables")), 404);
}

// Issue 38, 3: an obs-folded Content-Length was ignored and the body read as a second request
// (three answers to two requests); a folded line glued onto a header name. Refused, once.
TEST_F(Hardening, FoldedHeadersAreRefusedAndNothingIsSmuggled) {
  const std::string inner = "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n";
  for (const std::string& fold :
       {"Content-Length:\r\n " + std::to_string(inner.size()) + "\r\n",
        "X-A: 1\r\n\tContent-Length: " + std::to_string(inner.size()) + "\r\n",
        "Content-Length: " + std::to_string(inner.size()) + "\r\n Content-Type: text/plain\r\n"}) {
    RawConnection c(port);
    c.send(
        "POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        "Authorization: Bearer " +
        server->token() + "\r\n" + fold + "\r\n" + inner + inner);
    const std::string all = c.read(2000);
    EXPECT_EQ(all.rfind("HTTP/1.1 400", 0), 0u) << all;
    EXPECT_NE(all.find("folded"), std::string::npos) << all;
    EXPECT_EQ(test::status_lines(all), 1) << all;
  }
  EXPECT_EQ(campaigns(), 1);
}

// Issue 38, 11: the 413 by Content-Length, the 401 and the 415 came only once the whole body had
// arrived; `Expect: 100-continue` with 10 MiB got 100 Continue; a transfer coding other than
// chunked hung for 60 s. Each is answered now from the head, with no byte of the body sent.
TEST_F(Hardening, RefusalsAreAnsweredFromTheHeadWithoutWaitingForTheBody) {
  const std::string token = "Authorization: Bearer " + server->token() + "\r\n";
  const std::string json_type = "Content-Type: application/json\r\n";
  struct Case {
    std::string extra;
    int status;
  };
  const std::vector<Case> cases = {
      {token + json_type + "Content-Length: 10485760\r\n", 413},
      {json_type + "Content-Length: 1000\r\n", 401},
      {token + "Content-Type: text/plain\r\nContent-Length: 1000\r\n", 415},
      {token + json_type + "Expect: 100-continue\r\nContent-Length: 10485760\r\n", 413},
      {token + json_type +
           "Expect: 100-continue\r\nContent-Length: 1000\r\nX: y\r\n"
           "Expect: fancy\r\n",
       417},
      {token + json_type + "Transfer-Encoding: xchunked\r\n", 501},
      {token + json_type + "Transfer-Encoding: chunked, identity\r\n", 400},
  };
  for (const auto& c : cases) {
    RawConnection conn(port);
    const auto t0 = std::chrono::steady_clock::now();
    conn.send("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\n" + c.extra + "\r\n");
    EXPECT_EQ(conn.status(1000), c.status) << c.extra << conn.last();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5)
        << c.extra;
    EXPECT_EQ(conn.last().find("100 Continue"), std::string::npos) << c.extra;
  }
  // An acceptable size still gets its 100 Continue, and the request is served.
  RawConnection ok(port);
  const std::string body = small_sweep("continued").dump();
  ok.send("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\n" + token + json_type +
          "Expect: 100-continue\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n");
  EXPECT_NE(ok.read(1000, "\r\n\r\n").find("HTTP/1.1 100 Continue"), std::string::npos);
  ok.send(body);
  EXPECT_EQ(ok.status(3000), 201) << ok.last();
  EXPECT_EQ(campaigns(), 2);
}

// Issue 38, 12: libmicrohttpd answered these with the status line and headers twice, closed the
// connection without a status, or accepted them. One answer each now, and the server lives.
TEST_F(Hardening, MalformedHeadsGetExactlyOneAnswer) {
  const std::string post_head = "POST /api/v1/jobs/4/cancel HTTP/1.1\r\nHost: x\r\n";
  struct Case {
    std::string request;
    int status;
  };
  std::string empties;
  for (int i = 0; i < 2000; ++i) empties += '&';
  const std::vector<Case> cases = {
      {"GET /api/v1/health HTTP/1.1\r\nConnection: close\r\n\r\n", 400},
      {"GET /api/v1/health HTTP/1.1\r\nHost : x\r\n\r\n", 400},
      {post_head + "Content-Length: +5\r\n\r\nhello", 400},
      {post_head + "Content-Length: 0x2\r\n\r\nhi", 400},
      {post_head + "Content-Length: -1\r\n\r\n", 400},
      {post_head + "Content-Length: 2, 2\r\n\r\nhi", 400},
      {"GET /api/v1/health?" + empties + " HTTP/1.1\r\nHost: x\r\n\r\n", 400},
      {"GET /api/v1/health HTTP/1.1\nHost: x\n\n", 400},
      {"GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-A: a\rb\r\n\r\n", 400},
      {"GET /api/v1/health HTTP/1.1\r\nHost: x\r\nHost: y\r\n\r\n", 400},
      {std::string("GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-A: a\0b\r\n\r\n", 50), 400},
      {"GET /api/v1/health HTTP/2.0\r\nHost: x\r\n\r\n", 505},
  };
  for (const auto& c : cases) {
    RawConnection conn(port);
    conn.send(c.request);
    const std::string all = conn.read(2000);
    EXPECT_EQ(all.substr(0, 12), "HTTP/1.1 " + std::to_string(c.status)) << c.request << all;
    EXPECT_EQ(test::status_lines(all), 1) << c.request << all;
  }
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
  orchestrator::Store store(state / "settler.db");
  EXPECT_EQ(store.job(4)->state, settler::orchestrator::JobState::queued);
}

// Issue 38, 4: 32 idle sockets from the client's own address, reopened as soon as the server
// closed them, kept every other local client out; 1 000 idle ones from 40 addresses left no
// answer in 2 s. Idle connections are the first to go when a cap is reached now.
namespace {

// `n` idle sockets from `source`, each reopened as soon as the server closes it, until destroyed.
struct ReconnectingHog {
  std::atomic<bool> done{false};
  std::atomic<int> reopened{0};
  std::thread t;
  ReconnectingHog(int port, int n, const std::string& source = "127.0.0.1") {
    t = std::thread([this, port, n, source] {
      std::vector<std::unique_ptr<RawConnection>> held;
      for (int i = 0; i < n; ++i) held.push_back(std::make_unique<RawConnection>(port, source));
      while (!done) {
        for (auto& h : held)
          if (h->closed_now()) h = std::make_unique<RawConnection>(port, source), ++reopened;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    });
  }
  ~ReconnectingHog() {
    done = true;
    t.join();
  }
};

}  // namespace

TEST_F(Hardening, IdleConnectionsCannotLockOutAClient) {
  // 32 from the client's own address, under the default caps: the client's requests are served,
  // also those whose head comes a moment after the connection (5 or 50 ms: a browser, a
  // loaded machine).
  double own = 0;
  int delayed_ok = 0;
  {
    ReconnectingHog hog(port, 32);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    own = health_p95_ms();
    for (int i = 0; i < 20; ++i) {
      RawConnection c(port);
      std::this_thread::sleep_for(std::chrono::milliseconds(i % 2 ? 5 : 50));
      c.send(get("/api/v1/health"));
      delayed_ok += c.status(2000) == 200;
    }
  }
  EXPECT_LT(own, 1000.0);
  EXPECT_EQ(delayed_ok, 20);
  // The same with the address's cap at 32, which the hog fills: each new connection closes the
  // oldest waiting one, whose owner reopens it at once, and a head sent with its connection is
  // still read first.
  server->stop();
  web::HttpLimits l;
  l.max_waiting_per_client = 32;
  start(l);
  double capped = 0;
  int reopened = 0;
  {
    ReconnectingHog hog(port, 32);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    capped = health_p95_ms();
    reopened = hog.reopened;
  }
  EXPECT_LT(capped, 1000.0);
  EXPECT_GT(reopened, 0);  // the hog did fill the address's cap
  // 1 000 idle from 40 addresses, all held.
  std::vector<RawConnection> idle;
  for (int i = 0; i < 1000; ++i) idle.emplace_back(port, "127.0.3." + std::to_string(1 + i % 40));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double many = health_p95_ms();
  EXPECT_LT(many, 1000.0);
  const json h = json::parse(test::body_of_get(port, "/api/v1/health"));
  EXPECT_GE(h["http"]["waiting_for_head"].get<int>(), 990) << h.dump();
  std::printf(
      "  /health p95 beside 32 reopening idle sockets of its own address: %.1f ms (20 of "
      "20 delayed heads served), %.1f ms with that address's cap filled (%d reopened); "
      "beside 1000 idle from 40 addresses: %.1f ms\n",
      own, capped, reopened, many);
}

// Found by review of the front door: libmicrohttpd 0.9.75 splits its connection limit across its
// loop threads and, past one thread's share, took a lock it never gave back; the thread hung
// with its connections, whose slots never came back, and stop() never returned. Every served
// slot held at once must come back when its client goes.
TEST_F(Hardening, EveryServedSlotComesBackWhenItsClientGoes) {
  std::vector<RawConnection> held;
  const std::string head = "POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                           server->token() +
                           "\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n";
  // (This holds the property; it does not make the deadlock itself, which needed descriptors
  // arranged to load one loop thread past its share: the review's harness did, this test does
  // not, and passes with the old limit too.)
  for (int i = 0; i < 256; ++i) {
    held.emplace_back(port, "127.0.6." + std::to_string(1 + i % 8));
    held.back().send(head);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 503);  // every served slot is taken
  held.clear();
  ASSERT_TRUE(test::wait_for_condition(
      [&] { return status_of(port, get("/api/v1/health")) == 200; }, 5000));
  json h;
  EXPECT_TRUE(test::wait_for_condition(
      [&] {
        h = json::parse(test::body_of_get(port, "/api/v1/health"));
        return h["http"]["connections"].get<int>() <= 1;
      },
      5000))
      << h.dump();
}

// A body that trickles in holds a served slot: it gets body_timeout_s in all, then is closed.
TEST_F(Hardening, ATricklingBodyIsClosedAtItsDeadline) {
  server->stop();
  web::HttpLimits l;
  l.body_timeout_s = 1;
  start(l);
  RawConnection c(port);
  c.send("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + server->token() +
         "\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n");
  const auto t0 = std::chrono::steady_clock::now();
  bool closed = false;
  for (int i = 0; i < 20 && !closed; ++i) {
    c.send("{");
    closed = c.closed_by_peer(300);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(closed);
  EXPECT_LT(s, 3.0);
  EXPECT_EQ(status_of(port, get("/api/v1/health")), 200);
}

// Found with wrk: 32 clients from one address, each sending its next request as soon as the
// last was answered, got 503s (13 % of 33 000), because a served slot came back only when
// libmicrohttpd closed the connection, after the client's own close and often after its next
// connect. The slot is free once a whole answer is queued now: every request is served.
TEST_F(Hardening, ThirtyTwoBusyClientsFromOneAddressAreAllServed) {
  std::atomic<int> ok{0}, other{0};
  std::vector<std::thread> clients;
  for (int t = 0; t < 32; ++t)
    clients.emplace_back([&] {
      for (int i = 0; i < 40; ++i) (status_of(port, get("/api/v1/health")) == 200 ? ok : other)++;
    });
  for (auto& c : clients) c.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(ok.load(), 32 * 40);
}
