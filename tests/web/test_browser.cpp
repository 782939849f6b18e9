// The pages in a real browser: Debian's chromium, headless, against a server on loopback with
// seeded results. The diagram draws every point; a mouse click on one opens its job page with
// its plots (tests/web/e2e/diagram_click.mjs). Screenshots land in build/test-artifacts/.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "seed.hpp"
#include "server.hpp"

extern char** environ;

using namespace settler;
namespace fs = std::filesystem;

TEST(Browser, TheDiagramDrawsEveryPointAndAClickOpensTheJobWithItsPlots) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "chromium is missing (scripts/install-deps.sh)";
  ASSERT_TRUE(fs::exists("/usr/bin/node")) << "node is missing (scripts/install-deps.sh)";
  const fs::path state = test::seeded_state("browser");
  web::WebOptions o;
  o.state = state;
  o.port = 0;
  web::WebServer server(o);
  server.start();
  const fs::path out = fs::path(SETTLER_ARTIFACTS_DIR) / "browser";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string url = "http://127.0.0.1:" + std::to_string(server.port()) + "/";
  std::vector<std::string> args{"/usr/bin/node", SETTLER_E2E_SCRIPT, url, out.string(), "4"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = out / "e2e.log";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  waitpid(pid, &status, 0);
  server.stop();
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  EXPECT_NE(text.find("\"markers\":8"), std::string::npos) << text;
  EXPECT_GT(fs::file_size(out / "diagram.png"), 10000u);
  EXPECT_GT(fs::file_size(out / "job.png"), 10000u);
}
