// Status and export (see report.hpp).
#include "report.hpp"
#include "analysis/classifier.hpp"
#include "io/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "daemon.hpp"

namespace settler::orchestrator {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  const long t = long(s);
  if (t >= 86400) return fmt::format("{}d{:02d}h", t / 86400, (t / 3600) % 24);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
  return fmt::format("{}m{:02d}s", t / 60, t % 60);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

long daemon_pid(const fs::path& state) {
  const fs::path lock = state / "daemon.lock";
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long pid = 0;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {  // held: a daemon runs
    std::ifstream in(lock);
    in >> pid;
    if (pid <= 0) pid = -1;
  }
  ::close(fd);
  return pid;
}

json status(Store& store, const fs::path& state, int cores) {
  json running = json::array();
  std::map<std::int64_t, double> remaining_fraction;  // running job -> share left
  std::map<std::int64_t, double> running_eta;         // running job -> its own ETA, seconds
  for (const auto& j : store.jobs("", JobState::running)) {
    json r = {{"job", j.id}, {"istar", j.istar},      {"re", j.re},          {"theta0", j.theta0},
              {"d2", j.d2},  {"attempt", j.attempts}, {"threads", j.threads}};
    // The resolution tells apart a point's runs at two fidelities (a sweep's "verify").
    const json params = json::parse(j.params, nullptr, false);
    if (const auto deq = lattice_deqs(params)) r["deq"] = deq->at_bodies;
    std::ifstream in(io::RunDirectory{job_directory(state, j.key)}.progress());
    double left = 1;
    if (in) {
      try {
        const json p = json::parse(in);
        r["step"] = p["step"];
        r["steps"] = p["steps"];
        r["mlups"] = p["mlups"];
        r["eta_seconds"] = p["eta_seconds"];
        left = 1 - p["step"].get<double>() / std::max(1.0, p["steps"].get<double>());
        if (p["eta_seconds"].is_number()) running_eta[j.id] = p["eta_seconds"].get<double>();
        // A run until settled goes on past its least length, up to its cap: the ETA above is
        // to the steps it is heading for now, this one to the cap at the same speed.
        const double step = p["step"].get<double>(), steps = p["steps"].get<double>();
        if (p.contains("cap_steps") && p["eta_seconds"].is_number() && steps > step)
          r["eta_cap_seconds"] = p["eta_seconds"].get<double>() *
                                 (p["cap_steps"].get<double>() - step) / (steps - step);
      } catch (const std::exception&) {  // being replaced this instant: shown without progress
      }
    }
    remaining_fraction[j.id] = left;
    running.push_back(r);
  }
  // Seconds a job takes here: the mean over all stored results.
  const auto [mean_seconds, all_n] = store.mean_seconds();
  json campaigns = json::array();
  for (const auto& c : store.campaigns()) {
    double per_job = all_n ? mean_seconds : NAN, threads = 1;
    // The campaign's jobs on its slots (cores / threads): each running job holds a slot until
    // its own ETA (its progress file knows its size and speed, where the store's mean over all
    // jobs does not: a d_eq 24 job is ~20 times a d_eq 12 one), or its share of the mean job if
    // it has written none yet; each queued job of the mean length takes the slot free first.
    std::vector<double> busy_until;
    int queued = 0;
    for (const auto& j : store.jobs(c.name)) {
      threads = j.threads;
      if (j.state == JobState::queued) ++queued;
      if (j.state != JobState::running) continue;
      const double share = remaining_fraction.count(j.id) ? remaining_fraction[j.id] : 1.0;
      busy_until.push_back(running_eta.count(j.id) ? running_eta[j.id] : share * per_job);
    }
    const auto slots = static_cast<std::size_t>(std::max(1.0, std::floor(cores / threads)));
    if (busy_until.size() < slots) busy_until.resize(slots, 0.0);
    std::sort(busy_until.begin(), busy_until.end());
    for (int k = 0; k < queued; ++k) {  // the earliest free slot takes the next job
      busy_until.front() += per_job;
      std::sort(busy_until.begin(), busy_until.end());
    }
    const double eta = *std::max_element(busy_until.begin(), busy_until.end());
    const int finished = c.jobs - c.count(JobState::queued) - c.count(JobState::running);
    json row = {{"campaign", c.name}, {"state", c.state}, {"jobs", c.jobs}};
    for (const auto st : enum_names(JobState{}).values()) row[name_of(st)] = c.count(st);
    row["progress"] = c.jobs ? double(finished) / c.jobs : 1.0;
    row["eta_seconds"] = std::isfinite(eta) ? json(eta) : json(nullptr);
    campaigns.push_back(row);
  }
  const long pid = daemon_pid(state);
  const std::string storage = pid > 0 ? reported_storage_problem(state) : "";
  return {{"campaigns", campaigns},
          {name_of(JobState::running), running},
          {"daemon", pid > 0 ? json(pid) : json(nullptr)},
          {"storage_problem", storage.empty() ? json(nullptr) : json(storage)}};
}

int service_cores(const fs::path& state) {
  if (daemon_pid(state) > 0) {
    std::ifstream in(state / "daemon.lock");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("cores: ", 0) == 0) return std::max(1, std::atoi(line.c_str() + 7));
  }
  return int(std::max(1u, std::thread::hardware_concurrency()));
}

double service_memory(const fs::path& state) {
  if (daemon_pid(state) > 0) {
    std::ifstream in(state / "daemon.lock");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("memory: ", 0) == 0) return std::atof(line.c_str() + 8);
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

std::string reported_storage_problem(const fs::path& state) {
  std::ifstream in(state / "daemon.lock");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("storage: ", 0) == 0) return line.substr(9);
  return "";
}

std::string status_table(const json& s) {
  std::string out = s["daemon"].is_null()
                        ? "daemon: not running (start it with settler serve)\n"
                        : fmt::format("daemon: pid {}\n", s["daemon"].get<long>());
  if (s.value("storage_problem", json()).is_string())
    out += fmt::format("storage: {}\n  no new job is claimed until writes succeed again\n",
                       s["storage_problem"].get<std::string>());
  // The columns of the job states, in the order the table has always shown them.
  const JobState columns[] = {JobState::done,     JobState::running, JobState::queued,
                              JobState::diverged, JobState::failed,  JobState::cancelled};
  const int widths[] = {6, 7, 6, 8, 6, 9};
  // As wide as the longest name: campaigns often share a long prefix (paper-diagram-verify-...).
  std::size_t name_width = 24;
  for (const auto& c : s["campaigns"])
    name_width = std::max(name_width, c["campaign"].get<std::string>().size());
  out += fmt::format("\n{:<{}} {:>6}", "campaign", name_width, "jobs");
  for (int k = 0; k < 6; ++k) out += fmt::format(" {:>{}}", name_of(columns[k]), widths[k]);
  out += fmt::format(" {:>6} {:>8}\n", "prog", "ETA");
  for (const auto& c : s["campaigns"]) {
    out += fmt::format("{:<{}} {:>6}", c["campaign"].get<std::string>(), name_width,
                       c["jobs"].get<int>());
    for (int k = 0; k < 6; ++k)
      out += fmt::format(" {:>{}}", c[name_of(columns[k])].get<int>(), widths[k]);
    out += fmt::format(" {:>5.0f}% {:>8}\n", 100 * c["progress"].get<double>(),
                       c["eta_seconds"].is_null() ? "-" : duration(c["eta_seconds"].get<double>()));
  }
  const std::string running = name_of(JobState::running);  // the list of running jobs
  if (!s[running].empty()) {
    out += fmt::format("\n{:>6} {:>10} {:>8} {:>7} {:>6} {:>6} {:>15} {:>6} {:>8} {:>8}\n", "job",
                       "I*", "Re", "theta0", "d2", "d_eq", "step", "MLUPS", "ETA", "at most");
    for (const auto& r : s[running]) {
      const std::string step =
          r.contains("step") ? fmt::format("{}/{}", r["step"].get<long>(), r["steps"].get<long>())
                             : "starting";
      out += fmt::format(
          "{:>6} {:>10.4g} {:>8.4g} {:>7.4g} {:>6.4g} {:>6} {:>15} {:>6} {:>8} {:>8}\n",
          r["job"].get<long>(), r["istar"].get<double>(), r["re"].get<double>(),
          r["theta0"].get<double>(), r["d2"].get<double>(),
          r.contains("deq") ? fmt::format("{:g}", r["deq"].get<double>()) : "-", step,
          r.contains("mlups") ? fmt::format("{:.0f}", r["mlups"].get<double>()) : "-",
          r.contains("eta_seconds") ? duration(r["eta_seconds"].get<double>()) : "-",
          r.contains("eta_cap_seconds") ? duration(r["eta_cap_seconds"].get<double>()) : "-");
    }
  }
  return out;
}

std::string results_csv(const std::vector<ResultRow>& results) {
  std::string out =
      "job,key,istar,re,theta0,d2,status,re_measured,pattern,contact_regime,pattern_confidence,"
      "contact_confidence,steps,seconds,re_on_target,deq,coarse_deq,resolution,commit,scene_hash,"
      "classifier_version,rebuildable\n";
  // A value as the JSON export writes it; empty where the row has none.
  auto num = [](const auto& v) { return v ? json(*v).dump() : std::string(); };
  auto text = [](const std::optional<std::string>& v) { return v ? csv_field(*v) : std::string(); };
  for (const auto& r : results)
    out +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.job,
                    r.key, json(r.istar).dump(), json(r.re).dump(), json(r.theta0).dump(),
                    json(r.d2).dump(), csv_field(name_of(r.status)), num(r.re_measured),
                    r.pattern.text(), csv_field(analysis::text_of(r.contact_regime)),
                    num(r.pattern_confidence), num(r.contact_confidence), num(r.steps),
                    num(r.seconds), num(r.re_on_target), num(r.deq()), num(r.coarse_deq()),
                    r.resolution ? std::string(name_of(r.resolution->state)) : std::string(),
                    text(r.commit), text(r.scene_hash), r.classifier_version, num(r.rebuildable));
  return out;
}

std::string diagram_text(Store& store, const std::string& campaign) {
  // Labels of finished jobs by id.
  std::map<std::int64_t, std::string> label;
  for (const auto& r : store.results(campaign)) {
    // The regime's initial (E, M, S, N), '?' for none decided.
    const char c = r.contact_regime ? char(std::toupper(name_of(*r.contact_regime)[0])) : '?';
    const std::string p = r.pattern.classified() ? r.pattern.text() : "?";
    label[r.job] =
        r.status == JobState::diverged ? "x" : fmt::format("{} {}", p, std::string(1, c));
  }
  std::map<std::pair<double, double>, std::map<std::pair<double, double>, std::string>> planes;
  for (const auto& j : store.jobs(campaign)) {
    std::string cell = j.state == JobState::queued      ? "."
                       : j.state == JobState::running   ? "~"
                       : j.state == JobState::failed    ? "!"
                       : j.state == JobState::cancelled ? "-"
                       : label.count(j.id)              ? label[j.id]
                                                        : "?";
    planes[{j.theta0, j.d2}][{j.istar, j.re}] = cell;
  }
  std::string out;
  for (const auto& [td, cells] : planes) {
    std::set<double> is, rs;
    for (const auto& [ir, _] : cells) is.insert(ir.first), rs.insert(ir.second);
    out += fmt::format(
        "theta0 = {} deg, d2 = {} d_eq   (pattern 1-10, contact E/M/S/N; . queued, "
        "~ running, x diverged, ! failed)\n{:>10} |",
        td.first, td.second, "I* \\ Re");
    for (double r : rs) out += fmt::format(" {:>6.4g}", r);
    out += '\n';
    out.append(11, '-');
    out += '+';
    out.append(7 * rs.size(), '-');
    out += '\n';
    for (auto it = is.rbegin(); it != is.rend(); ++it) {
      out += fmt::format("{:>10.4g} |", *it);
      for (double r : rs) {
        const auto c = cells.find({*it, r});
        out += fmt::format(" {:>6}", c == cells.end() ? "" : c->second);
      }
      out += "\n";
    }
    out += "\n";
  }
  return out.empty() ? "no jobs\n" : out;
}

}  // namespace settler::orchestrator
