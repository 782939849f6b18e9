// The pages in a real browser: Debian's chromium, headless, against a server on loopback with
// seeded results. The diagram draws every point; a mouse click on one opens its job page with
// its plots (tests/web/e2e/diagram_click.mjs); a job with a real (tiny) run shows its motion as
// snapshots and an animation that plays (job_motion.mjs). Screenshots land in
// build/test-artifacts/.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "motion_view.hpp"
#include "run/run.hpp"
#include "scene/two_disk.hpp"
#include "seed.hpp"
#include "server.hpp"

extern char** environ;

using namespace settler;
namespace fs = std::filesystem;

namespace {

// Runs `node SCRIPT args...` with its output in OUT/e2e.log; returns the exit status and the log.
std::pair<int, std::string> run_e2e(const std::string& script, std::vector<std::string> args,
                                    const fs::path& out) {
  const std::vector<std::string> node{"/usr/bin/node", std::string(SETTLER_E2E_DIR) + "/" + script};
  args.insert(args.begin(), node.begin(), node.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = out / "e2e.log";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid;
  int status = -1;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0) waitpid(pid, &status, 0);
  posix_spawn_file_actions_destroy(&fa);
  std::ifstream in(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          std::string((std::istreambuf_iterator<char>(in)), {})};
}

// A server on a free loopback port over `state`, started.
std::unique_ptr<web::WebServer> serve(const fs::path& state) {
  web::WebOptions o;
  o.state = state;
  o.port = 0;
  auto server = std::make_unique<web::WebServer>(o);
  server->start();
  return server;
}

fs::path artifacts(const std::string& name) {
  const fs::path out = fs::path(SETTLER_ARTIFACTS_DIR) / name;
  fs::remove_all(out);
  fs::create_directories(out);
  return out;
}

}  // namespace

TEST(Browser, TheDiagramDrawsEveryPointAndAClickOpensTheJobWithItsPlots) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "chromium is missing (scripts/install-deps.sh)";
  ASSERT_TRUE(fs::exists("/usr/bin/node")) << "node is missing (scripts/install-deps.sh)";
  const fs::path state = test::seeded_state("browser");
  const auto server = serve(state);
  const fs::path out = artifacts("browser");
  const std::string url = "http://127.0.0.1:" + std::to_string(server->port()) + "/";
  const auto [status, text] = run_e2e("diagram_click.mjs", {url, out.string(), "4"}, out);
  server->stop();
  ASSERT_EQ(status, 0) << text;
  EXPECT_NE(text.find("\"markers\":8"), std::string::npos) << text;
  EXPECT_GT(fs::file_size(out / "diagram.png"), 10000u);
  EXPECT_GT(fs::file_size(out / "job.png"), 10000u);
}

TEST(Browser, AJobPageShowsTheMotionAsSnapshotsAndAnAnimationThatPlays) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "chromium is missing (scripts/install-deps.sh)";
  const fs::path state = test::seeded_state("browser-motion");
  // Job 1's directory gets a real run: two thick disks released 1.35 d_eq apart at d_eq 4,
  // 800 steps; they touch mid-run (the scene warns that they start within a cell).
  scene::TwoDiskParameters p;
  p.istar = 2.86e-2, p.re = 30, p.theta0 = 60, p.d2 = 1.35, p.deq = 4, p.steps = 800;
  p.trajectory_every = 20;
  p.until_settled.cap = 0;
  const fs::path dir =
      orchestrator::job_directory(state, orchestrator::Store(state / "settler.db").job(1)->key);
  run::RunOptions ro;
  ro.out = dir;
  ro.progress = false;
  ASSERT_EQ(run::run_scene(scene::two_disk_scene(p), ro).status, run::RunStatus::done);
  std::vector<std::string> names;
  const auto snapshots = web::job_motion(dir, 12, &names);
  const auto frames = web::job_motion(dir, 120);
  ASSERT_TRUE(snapshots && frames);
  ASSERT_EQ(names.size(), 2u);
  ASSERT_FALSE(frames->contacts.empty()) << "the tiny run should touch";
  const auto server = serve(state);
  const fs::path out = artifacts("browser-motion");
  const std::string url = "http://127.0.0.1:" + std::to_string(server->port()) + "/jobs/1";
  const auto [status, text] =
      run_e2e("job_motion.mjs",
              {url, out.string(), std::to_string(snapshots->frames.size() * 2 * 2),
               std::to_string(frames->contacts.size())},
              out);
  server->stop();
  ASSERT_EQ(status, 0) << text;
  EXPECT_EQ(snapshots->frames.size(), 12u);
  EXPECT_GT(fs::file_size(out / "motion.png"), 10000u);
  EXPECT_GT(fs::file_size(out / "snapshots.png"), 10000u);
}
