// The HTTP API over real HTTP on loopback, every endpoint with its 400, 401, 404 and 413 cases,
// path-traversal attempts on artifacts, and proof that a refused request changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/build_info.hpp"
#include "compare.hpp"
#include "io/trajectory.hpp"
#include "pages.hpp"
#include "scene/two_disk.hpp"
#include "seed.hpp"
#include "server.hpp"
#include "store.hpp"
#include "svg.hpp"
// httplib last: its <resolv.h> breaks Eigen headers included after it.
#include <httplib.h>

using namespace settler;
namespace fs = std::filesystem;
using nlohmann::json;
using test::small_sweep;

namespace {

struct Fixture : ::testing::Test {
  fs::path state;
  std::unique_ptr<web::WebServer> server;
  std::unique_ptr<httplib::Client> client;
  httplib::Headers auth;

  void SetUp() override {
    state = test::seeded_state(::testing::UnitTest::GetInstance()->current_test_info()->name());
    web::WebOptions o;
    o.state = state;
    o.port = 0;
    o.max_body_bytes = 64 * 1024;
    o.max_sweep_jobs = 50;
    server = std::make_unique<web::WebServer>(o);
    server->start();
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
    auth = {{"Authorization", "Bearer " + server->token()}};
  }
  void TearDown() override { server->stop(); }

  int campaigns() {
    orchestrator::Store s(state / "settler.db");
    return int(s.campaigns().size());
  }
  static json body(const httplib::Result& r) { return json::parse(r->body); }
};

}  // namespace

TEST_F(Fixture, TheTokenIsCreatedOnceWithMode0600) {
  const auto p = state / "api-token";
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(web::ensure_token(state), server->token());  // kept across starts
  EXPECT_GE(server->token().size(), 32u);
}

TEST_F(Fixture, ReadsAreOpenAndListCampaignsJobsResultsAndTheDiagram) {
  auto r = client->Get("/api/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  // Issue 40: the code answering, and whether a commit rebuilds what it stores.
  EXPECT_EQ(body(r)["build"]["commit"], settler::build_commit());
  EXPECT_EQ(body(r)["build"]["rebuildable"], settler::rebuildable_commit(settler::build_commit()));
  r = client->Get("/api/v1/openapi.json");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["openapi"], "3.0.3");
  EXPECT_TRUE(body(r)["paths"].contains("/api/v1/diagram.svg"));
  r = client->Get("/api/v1/campaigns");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["campaigns"][0]["campaign"], "seeded");
  EXPECT_EQ(body(r)["campaigns"][0]["done"], 3);
  r = client->Get("/api/v1/campaigns/seeded");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["jobs_list"].size(), 4u);
  r = client->Get("/api/v1/jobs?state=done");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r).size(), 3u);
  r = client->Get("/api/v1/jobs/1");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["result"]["pattern"], 1);
  EXPECT_EQ(body(r)["attempts"].size(), 1u);
  r = client->Get("/api/v1/jobs/1/observables");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["rows"], 50);
  EXPECT_EQ(body(r)["data"]["D*"].size(), 50u);
  r = client->Get("/api/v1/diagram");
  ASSERT_EQ(r->status, 200);
  const auto points = body(r)["points"];
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[0]["pattern"], 1);
  EXPECT_DOUBLE_EQ(points[0]["re_measured"].get<double>(), 90);
  EXPECT_EQ(points[3]["state"], "queued");
  r = client->Get("/api/v1/diagram.svg?campaign=seeded");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/svg+xml");
  std::size_t anchors = 0;
  for (std::size_t at = 0; (at = r->body.find("class=\"point", at)) != std::string::npos; ++at)
    ++anchors;
  EXPECT_EQ(anchors, 8u);  // every point in both panels
  // Issue 17: job 2's pattern (confidence 0.3) is drawn faded, its contact regime (0.9) not.
  std::size_t faded = 0;
  for (std::size_t at = 0; (at = r->body.find("point low-confidence", at)) != std::string::npos;
       ++at)
    ++faded;
  EXPECT_EQ(faded, 1u);
  EXPECT_NE(r->body.find("data-job=\"2\" data-panel=\"0\"><title>job 2"), std::string::npos);
  EXPECT_NE(r->body.find("(confidence 0.30)"), std::string::npos);
  // Issue 40: every finished point's tooltip gives its measured Re and each label's confidence,
  // firm ones too (job 2's contact regime, 0.90).
  EXPECT_NE(r->body.find("(confidence 0.90)"), std::string::npos);
  EXPECT_NE(r->body.find("Re 90 measured (target"), std::string::npos);
  EXPECT_NE(r->body.find("(b) contact regimes"), std::string::npos);
  // Issue 17: the run off its target Re is ringed in both panels, and the points say so.
  std::size_t rings = 0;
  for (std::size_t at = 0; (at = r->body.find("class=\"off-target\"", at)) != std::string::npos;
       ++at)
    ++rings;
  EXPECT_EQ(rings, 2u);
  EXPECT_EQ(points[0]["re_on_target"], false);
  EXPECT_TRUE(points[1]["re_on_target"].is_null());
}

// Issue 40: the report to send, from the service (what `settler report --campaign` writes).
TEST_F(Fixture, ACampaignsReportHasBothPanelsTheAgreementAndACardPerJob) {
  auto r = client->Get("/campaigns/seeded/report");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_NE(r->body.find("<h1>Campaign seeded</h1>"), std::string::npos);
  EXPECT_NE(r->body.find("(a) falling patterns"), std::string::npos);
  EXPECT_NE(r->body.find("(b) contact regimes"), std::string::npos);
  EXPECT_NE(r->body.find("Agreement with the paper"), std::string::npos);
  std::size_t cards = 0;
  for (std::size_t at = 0; (at = r->body.find("class=\"card\"", at)) != std::string::npos; ++at)
    ++cards;
  EXPECT_EQ(cards, 4u);  // the queued job too: a card says it has no labels yet
  EXPECT_EQ(r->body.find("<script"), std::string::npos);  // a document, not a page that runs
  // The row no commit rebuilds is listed, and its card says so; the clean ones are not.
  EXPECT_NE(r->body.find("From builds that no commit rebuilds: <a href=\"#job-3\">job 3</a> "
                         "(0123456789ab-dirty)."),
            std::string::npos);
  std::size_t warnings = 0;
  for (std::size_t at = 0; (at = r->body.find("not a clean commit", at)) != std::string::npos; ++at)
    ++warnings;
  EXPECT_EQ(warnings, 1u + (settler::rebuildable_commit(settler::build_commit()) ? 0u : 1u));
  r = client->Get("/campaigns/nope/report");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_NE(r->body.find("no campaign named &#39;nope&#39;"), std::string::npos) << r->body;
}

// Issue 17: a point run at two d_eq (a sweep's verify) says in the API whether its labels agree,
// and the diagram hatches a label that changes.
TEST_F(Fixture, TheResolutionCheckReachesTheApiAndTheDiagram) {
  {
    orchestrator::Store store(state / "settler.db");
    json d = small_sweep("verified");
    d["istar"] = {1.37e-1};
    d["verify"] = {{"deq", 10}};
    d["priority"] = 50;  // claimed before the seeded campaign's queued job
    ASSERT_EQ(store.submit(orchestrator::sweep_from_json(d)).new_jobs, 2);
    for (const char* regime : {"single", "none"}) {
      const auto j = store.claim(8, 0);
      ASSERT_TRUE(j);
      orchestrator::Outcome o;
      o.kind = orchestrator::AttemptEnd::done;
      o.result = settler::run::run_record_from_json(
          {{"status", "done"},
           {"pattern", 4},
           {"contact_regime", regime},
           {"re_measured", 50.0},
           {"classification", {{"confidence", {{"pattern", 0.9}, {"contact_regime", 0.9}}}}}});
      store.finish(j->id, o);
    }
  }
  auto r = client->Get("/api/v1/diagram?campaign=verified");
  ASSERT_EQ(r->status, 200);
  const auto points = body(r)["points"];
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    EXPECT_EQ(p["resolution"]["state"], "unstable") << p;
    EXPECT_EQ(p["resolution"]["pattern"], true);
    EXPECT_EQ(p["resolution"]["contact_regime"], false);
    EXPECT_EQ(p["resolution"]["deq"], json({8.0, 10.0}));
  }
  r = client->Get("/api/v1/diagram.svg?campaign=verified");
  ASSERT_EQ(r->status, 200);
  std::size_t hatched = 0;
  for (std::size_t at = 0; (at = r->body.find("resolution-unstable", at)) != std::string::npos;
       ++at)
    ++hatched;
  EXPECT_EQ(hatched, 2u);  // both jobs' contact markers, not their patterns
  // The seeded campaign has no check: no resolution in its points.
  r = client->Get("/api/v1/diagram?campaign=seeded");
  for (const auto& p : body(r)["points"]) EXPECT_FALSE(p.contains("resolution"));
}

// Issue 17: the diagram draws the paper's statements beneath the points (a band per range, a
// dashed ring per stated point, in each panel the paper says something of), unless asked not to.
TEST_F(Fixture, TheDiagramDrawsThePapersStatementsBeneathThePoints) {
  std::size_t ranges = 0, stated = 0;
  const json reference = orchestrator::paper_reference();
  for (const auto& e : reference["entries"])
    for (const char* panel : {"patterns", "contact_regimes"})
      if (!e[panel].empty()) {
        if (e["kind"] == "range")
          ++ranges;
        else
          ++stated;
      }
  ASSERT_GT(ranges, 10u);
  ASSERT_GT(stated, 5u);
  auto count = [](const std::string& body, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = 0; (at = body.find(what, at)) != std::string::npos; ++at) ++n;
    return n;
  };
  for (const char* path : {"/api/v1/diagram.svg?campaign=seeded", "/?campaign=seeded"}) {
    const auto r = client->Get(path);
    ASSERT_EQ(r->status, 200) << path;
    EXPECT_EQ(count(r->body, "class=\"reference-range\""), ranges) << path;
    EXPECT_EQ(count(r->body, "class=\"reference-point\""), stated) << path;
    EXPECT_NE(r->body.find("paper, fig12 (stated)"), std::string::npos);
    // Beneath: the overlay comes before the first point.
    EXPECT_LT(r->body.find("class=\"reference\""), r->body.find("class=\"point"));
  }
  auto r = client->Get("/api/v1/diagram.svg?campaign=seeded&reference=none");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(count(r->body, "reference-"), 0u);
  r = client->Get("/api/v1/diagram.svg?reference=bogus");
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("reference"), std::string::npos) << r->body;
}

TEST_F(Fixture, ArtifactsAreServedAndNothingOutsideTheJobDirectory) {
  auto r = client->Get("/api/v1/jobs/1/artifacts");
  ASSERT_EQ(r->status, 200);
  bool has_csv = false;
  for (const auto& f : body(r)) has_csv = has_csv || f["path"] == "observables.csv";
  EXPECT_TRUE(has_csv);
  r = client->Get("/api/v1/jobs/1/artifacts/observables.csv");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->body.rfind("step,Y*", 0), 0u);
  r = client->Get("/api/v1/jobs/1/artifacts/fields/fields.xmf");
  ASSERT_EQ(r->status, 200);
  // A link inside the job directory that points outside it.
  orchestrator::Store s(state / "settler.db");
  const fs::path dir = orchestrator::job_directory(state, s.job(1)->key);
  fs::create_symlink(state / "settler.db", dir / "escape.db");
  for (const char* bad :
       {"/api/v1/jobs/1/artifacts/../../settler.db",
        "/api/v1/jobs/1/artifacts/..%2f..%2fsettler.db",
        "/api/v1/jobs/1/artifacts/%2e%2e/%2e%2e/settler.db", "/api/v1/jobs/1/artifacts//etc/passwd",
        "/api/v1/jobs/1/artifacts/fields/../../../api-token", "/api/v1/jobs/1/artifacts/escape.db",
        "/api/v1/jobs/1/artifacts/nope.txt", "/api/v1/jobs/1/artifacts/fields"}) {
    r = client->Get(bad);
    ASSERT_TRUE(r) << bad;
    EXPECT_EQ(r->status, 404) << bad;
    EXPECT_EQ(r->body.find("SQLite"), std::string::npos) << bad;
    EXPECT_EQ(r->body.find(server->token()), std::string::npos) << bad;
  }
}

TEST_F(Fixture, WritesNeedTheTokenAndARefusedOneChangesNothing) {
  const int before = campaigns();
  const std::string doc = small_sweep("new").dump();
  auto r = client->Post("/api/v1/campaigns", doc, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_NE(body(r)["error"].get<std::string>().find("Bearer"), std::string::npos);
  r = client->Post("/api/v1/campaigns", {{"Authorization", "Bearer wrong"}}, doc,
                   "application/json");
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(client->Post("/api/v1/jobs/4/cancel")->status, 401);
  EXPECT_EQ(client->Post("/api/v1/jobs/3/retry")->status, 401);
  EXPECT_EQ(client->Post("/api/v1/campaigns/seeded/cancel")->status, 401);
  EXPECT_EQ(campaigns(), before);
  orchestrator::Store s(state / "settler.db");
  EXPECT_EQ(s.job(4)->state, settler::orchestrator::JobState::queued);
  // With the token.
  r = client->Post("/api/v1/campaigns", auth, doc, "application/json");
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(body(r)["new_jobs"], 1);
  EXPECT_EQ(body(r)["estimate"]["jobs"], 1);  // the seeded runs give the machine's speed
  EXPECT_NE(body(r)["estimate"]["speed_source"].get<std::string>().find("3 finished"),
            std::string::npos);
  EXPECT_EQ(campaigns(), before + 1);
  r = client->Post("/api/v1/campaigns", auth, doc, "application/json");
  EXPECT_EQ(r->status, 409);  // the name is taken
  r = client->Post("/api/v1/jobs/4/cancel", auth, "", "application/json");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["state"], "cancelled");
  r = client->Post("/api/v1/jobs/4/cancel", auth, "", "application/json");
  EXPECT_EQ(r->status, 409);
  r = client->Post("/api/v1/jobs/4/retry", auth, "", "application/json");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(body(r)["state"], "queued");
  r = client->Post("/api/v1/campaigns/nope/cancel", auth, "", "application/json");
  EXPECT_EQ(r->status, 404);
}

TEST_F(Fixture, BadRequestsGet4xxNamingTheField) {
  const int before = campaigns();
  auto r = client->Post("/api/v1/campaigns", auth, "{not json", "application/json");
  EXPECT_EQ(r->status, 400);
  json bad = small_sweep("bad");
  bad["re"] = {50, 1e6};
  r = client->Post("/api/v1/campaigns", auth, bad.dump(), "application/json");
  ASSERT_EQ(r->status, 400);
  EXPECT_EQ(body(r)["field"], "re[1]");
  bad = small_sweep("bad");
  bad["colour"] = "red";
  r = client->Post("/api/v1/campaigns", auth, bad.dump(), "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(body(r)["field"], "colour");
  // 413: a body over the limit, and a sweep over the size limit.
  r = client->Post("/api/v1/campaigns", auth, std::string(100 * 1024, ' '), "application/json");
  EXPECT_EQ(r->status, 413);
  bad = small_sweep("huge");
  bad["re"] = {{"from", 20}, {"to", 80}, {"count", 60}};
  r = client->Post("/api/v1/campaigns", auth, bad.dump(), "application/json");
  EXPECT_EQ(r->status, 413);
  EXPECT_NE(body(r)["error"].get<std::string>().find("limit of 50"), std::string::npos);
  EXPECT_EQ(campaigns(), before);
  // Reads with bad parameters, and things that are not there.
  EXPECT_EQ(client->Get("/api/v1/jobs?state=sleeping")->status, 400);
  EXPECT_EQ(client->Get("/api/v1/jobs/abc")->status, 400);
  EXPECT_EQ(client->Get("/api/v1/jobs/999")->status, 404);
  EXPECT_EQ(client->Get("/api/v1/jobs/999/artifacts")->status, 404);
  EXPECT_EQ(client->Get("/api/v1/jobs/4/observables")->status, 404);
  EXPECT_EQ(client->Get("/api/v1/campaigns/nope")->status, 404);
  EXPECT_EQ(client->Get("/api/v1/events?after=x")->status, 400);
  EXPECT_EQ(client->Get("/api/v1/events?seconds=99999")->status, 400);
  r = client->Get("/api/v1/nothing-here");
  EXPECT_EQ(r->status, 404);
  EXPECT_TRUE(body(r).contains("error"));
  EXPECT_EQ(client->Get("/jobs/999")->status, 404);
}

TEST_F(Fixture, TheEventStreamSendsJobStateChanges) {
  auto r = client->Get("/api/v1/events?after=0&seconds=0");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
  // 4 queued, 3 running, 3 done.
  std::size_t events = 0;
  for (std::size_t at = 0; (at = r->body.find("event: job", at)) != std::string::npos; ++at)
    ++events;
  EXPECT_EQ(events, 10u) << r->body;
  EXPECT_NE(r->body.find("\"state\":\"done\""), std::string::npos);
  // From a later id only the later events.
  r = client->Get("/api/v1/events?after=9&seconds=0");
  EXPECT_NE(r->body.find("id: 10"), std::string::npos);
  EXPECT_EQ(r->body.find("id: 9\n"), std::string::npos);
  // A new submit shows up on a stream that is open.
  std::string streamed;
  std::thread listener([&] {
    httplib::Client c("127.0.0.1", server->port());
    c.Get("/api/v1/events?after=10&seconds=3", [&](const char* d, std::size_t n) {
      streamed.append(d, n);
      return streamed.find("submitted by live") == std::string::npos;
    });
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  client->Post("/api/v1/campaigns", auth, small_sweep("live").dump(), "application/json");
  listener.join();
  EXPECT_NE(streamed.find("submitted by live"), std::string::npos) << streamed;
}

TEST_F(Fixture, PagesForAPerson) {
  auto r = client->Get("/");
  ASSERT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("<svg"), std::string::npos);
  EXPECT_NE(r->body.find("EventSource"), std::string::npos);
  r = client->Get("/jobs/1");
  ASSERT_EQ(r->status, 200);
  std::size_t plots = 0;
  for (std::size_t at = 0; (at = r->body.find("class=\"settler-plot\"", at)) != std::string::npos;
       ++at)
    ++plots;
  EXPECT_EQ(plots, 5u);  // Z*, theta, phi, D*, F_L*
  // The lattice it ran on (issue 36: a refined job names its levels).
  EXPECT_NE(r->body.find("<td colspan=\"7\" id=\"lattice\">d_eq 8, one level</td>"),
            std::string::npos)
      << r->body;
  EXPECT_EQ(settler::web::lattice_summary({{"deq", 16.0}, {"refine_levels", 2}}),
            "d_eq 32 at the disks, in a box that follows them; 16 outside (2 levels)");
  EXPECT_EQ(settler::web::lattice_summary(json::object()), "");
  EXPECT_NE(r->body.find("fields/fields.xmf"), std::string::npos);
  // The classifier behind the labels (the seeded result is from before versions).
  EXPECT_NE(r->body.find("<td id=\"classifier\">before versions"), std::string::npos) << r->body;
  EXPECT_NE(client->Get("/api/v1/jobs/1")->body.find("\"classifier_version\":0"),
            std::string::npos);
  r = client->Get("/campaigns/seeded");
  ASSERT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("75 % finished"), std::string::npos) << r->body;
  EXPECT_EQ(client->Get("/campaigns/nope")->status, 404);
}

TEST_F(Fixture, TheMotionOfAJobIsServedOnceItHasATrajectory) {
  EXPECT_EQ(client->Get("/api/v1/jobs/1/motion")->status, 404);
  EXPECT_EQ(client->Get("/api/v1/jobs/1/motion.svg")->status, 404);
  // Job 1 gets a scene and a trajectory of its two disks falling side by side.
  scene::TwoDiskParameters p;
  p.deq = 4;
  const auto s = scene::two_disk_scene(p);
  const fs::path dir =
      orchestrator::job_directory(state, orchestrator::Store(state / "settler.db").job(1)->key);
  std::ofstream(dir / "scene.json") << scene::to_json(s).dump();
  std::vector<body::RigidBody> bodies;
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    bodies.emplace_back(scene::make_shape(s.bodies[i]), 1.2, scene::release_pose(s, i));
  io::Trajectory t({s.bodies[0].name, s.bodies[1].name});
  for (int k = 0; k <= 60; ++k) {
    for (auto& b : bodies) {
      body::Pose q = b.pose();
      q.position.y() -= 0.5;
      b.set_pose(q);
    }
    t.record(50 * k, 50.0 * k, bodies, std::vector<body::Wrench>(2), nullptr);
  }
  t.write(dir / "trajectory.h5");
  auto r = client->Get("/api/v1/jobs/1/motion?frames=5");
  ASSERT_EQ(r->status, 200);
  const json m = body(r);
  ASSERT_EQ(m["frames"].size(), 5u);
  EXPECT_EQ(m["bodies"], json({s.bodies[0].name, s.bodies[1].name}));
  EXPECT_NEAR(m["total_fall"].get<double>(), 60 * 0.5 / 4, 1e-3);
  EXPECT_NEAR(m["frames"][4]["fall"].get<double>(), 60 * 0.5 / 4, 1e-3);
  EXPECT_EQ(m["frames"][2]["yz"].size(), 2u);
  EXPECT_GE(m["frames"][2]["yz"][0].size(), 4u);
  EXPECT_EQ(body(client->Get("/api/v1/jobs/1/motion"))["frames"].size(), 61u);  // every row
  r = client->Get("/api/v1/jobs/1/motion.svg?snapshots=7");
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("image/svg+xml", 0), 0u);
  std::size_t outlines = 0;
  for (std::size_t at = 0; (at = r->body.find("class=\"outline\"", at)) != std::string::npos; ++at)
    ++outlines;
  EXPECT_EQ(outlines, 7u * 2 * 2);
  const std::string page = client->Get("/jobs/1")->body;
  EXPECT_NE(page.find("id=\"animation\""), std::string::npos);
  EXPECT_NE(page.find("class=\"settler-motion\""), std::string::npos);
  // Bad counts name the parameter.
  for (const char* q : {"frames=1", "frames=401", "frames=ten", "frames=-3"}) {
    r = client->Get(std::string("/api/v1/jobs/1/motion?") + q);
    EXPECT_EQ(r->status, 400) << q;
    EXPECT_EQ(body(r)["field"], "frames") << q;
  }
  EXPECT_EQ(body(client->Get("/api/v1/jobs/1/motion.svg?snapshots=0"))["field"], "snapshots");
  // A scene that cannot be read is said so, on the API and on the page.
  std::ofstream(dir / "scene.json") << "{broken";
  r = client->Get("/api/v1/jobs/1/motion");
  EXPECT_EQ(r->status, 500);
  EXPECT_NE(body(r)["error"].get<std::string>().find("scene.json"), std::string::npos);
  EXPECT_NE(client->Get("/jobs/1")->body.find("The motion cannot be drawn"), std::string::npos);
}

// Issue 40: a disk's axis has no sign, so theta jumps from +90 to -90 where it passes the
// horizontal; the plot breaks its line there instead of drawing a vertical stroke.
TEST(Plots, AnAxisAngleBreaksItsLineWhereTheAxisPassesTheHorizontal) {
  const std::vector<double> y = {0, 1, 2, 3, 4};
  const std::vector<double> theta = {80, 88, -89, -85, -80};
  const auto s = web::axis_series("theta_leading", y, theta, theta);
  ASSERT_EQ(s.y.size(), 6u);  // one gap, between rows 1 and 2
  EXPECT_TRUE(std::isnan(s.y[2]));
  EXPECT_DOUBLE_EQ(s.y[3], -89);
  EXPECT_DOUBLE_EQ(s.x[3], 2);
  // phi is broken at theta's flips, where it changes sign with the axis.
  const auto phi = web::axis_series("phi_leading", y, {5, 6, -6, -5, -4}, theta);
  EXPECT_TRUE(std::isnan(phi.y[2]));
  const std::string svg = web::line_plot_svg({s}, "Y*", "theta");
  const auto path = svg.substr(svg.find("<path d=\"") + 9);
  EXPECT_EQ(path.substr(0, path.find('"')).find(" M"), path.substr(0, path.find('"')).rfind(" M"));
  EXPECT_NE(path.substr(0, path.find('"')).find(" M"), std::string::npos);
  // Joined rows stay joined: a swing within the half-range is one line.
  const auto swing =
      web::axis_series("theta_leading", y, {10, -10, 10, -10, 10}, {10, -10, 10, -10, 10});
  EXPECT_EQ(swing.y.size(), 5u);
}
