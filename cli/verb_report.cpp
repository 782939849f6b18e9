// `settler report`: a campaign's results as one self-contained HTML document (and a PDF through
// headless chromium), written from the state directory, with or without a daemon running.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "campaign_report.hpp"
#include "io/atomic_file.hpp"
#include "state_dir.hpp"
#include "verbs.hpp"

namespace settler::cli {

namespace fs = std::filesystem;

namespace {

// A file:// URL of an absolute path, each byte outside the unreserved set and '/' escaped (an
// output folder named with '#', '?' or '%' is still the same file).
std::string file_url(const fs::path& p) {
  std::string url = "file://";
  for (const unsigned char c : fs::absolute(p).string())
    url += std::isalnum(c) || std::strchr("/-._~", c) ? std::string(1, char(c))
                                                      : fmt::format("%{:02X}", c);
  return url;
}

// chromium prints the page to PDF; as root it needs --no-sandbox. Its own output goes to a log
// beside the PDF, so that a failure can be read.
void print_pdf(const fs::path& html, const fs::path& pdf) {
  const char* browser = "/usr/bin/chromium";
  if (!fs::exists(browser))
    throw std::runtime_error("--pdf needs chromium (/usr/bin/chromium; scripts/install-deps.sh)");
  const fs::path log = pdf.parent_path() / "chromium.log";
  fs::remove(pdf);
  const std::string url = file_url(html);
  const std::string out = "--print-to-pdf=" + pdf.string();
  // A profile of its own (mkdtemp: private, unique), so that two reports at once, or two users,
  // never share one.
  std::string profile_template = (fs::temp_directory_path() / "settler-report-XXXXXX").string();
  if (!mkdtemp(profile_template.data()))
    throw std::runtime_error("--pdf: cannot make a profile folder for chromium");
  const fs::path profile = profile_template;
  const std::string profile_flag = "--user-data-dir=" + profile.string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("--pdf: cannot start chromium");
  if (pid == 0) {
    if (std::FILE* f = std::freopen(log.c_str(), "w", stdout)) dup2(fileno(f), 2);
    execl(browser, browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
          profile_flag.c_str(), out.c_str(), url.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // A browser that hangs is stopped after two minutes (a report of hundreds of cards prints in
  // seconds).
  int status = 0;
  bool ended = false;
  for (int tenth = 0; tenth < 1200 && !ended; ++tenth) {
    ended = waitpid(pid, &status, WNOHANG) == pid;
    if (!ended) usleep(100000);
  }
  if (!ended) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  std::error_code ec;
  fs::remove_all(profile, ec);
  if (!ended)
    throw std::runtime_error(
        fmt::format("--pdf: chromium did not finish in 120 s (see {})", log.string()));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(pdf))
    throw std::runtime_error(
        fmt::format("--pdf: chromium did not write {} (see {})", pdf.string(), log.string()));
}

}  // namespace

void add_report(CLI::App& app) {
  auto* c = app.add_subcommand(
      "report",
      "A campaign's diagram, agreement with the paper, costs and a card per job, as one HTML "
      "document (OUT/index.html; with --pdf also OUT/report.pdf)");
  auto state = std::make_shared<std::string>(default_state());
  auto campaign = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto pdf = std::make_shared<bool>(false);
  add_state_option(c, state);
  c->add_option("--campaign", *campaign, "Only this campaign (default: every one, a section each)");
  c->add_option("--out", *out, "Folder to write index.html (and report.pdf) into")->required();
  c->add_flag("--pdf", *pdf, "Also print it to OUT/report.pdf with headless chromium");
  c->callback([=] {
    auto store = open_store(*state, false);
    const std::string html = web::campaign_report(*store, *state, *campaign);
    fs::create_directories(*out);
    const fs::path index = fs::path(*out) / "index.html";
    io::write_atomically(index, html);
    std::fprintf(stderr, "report written to %s\n", index.c_str());
    if (*pdf) {
      print_pdf(index, fs::path(*out) / "report.pdf");
      std::fprintf(stderr, "and printed to %s\n", (fs::path(*out) / "report.pdf").c_str());
    }
  });
}

}  // namespace settler::cli
