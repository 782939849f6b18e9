// The service verbs: `settler serve` (the daemon) and the commands that work on its queue:
// submit, status, cancel, retry, export, refine, reclassify. They share the state directory
// (--state, or $SETTLER_STATE, or ./settler-state); the queue is the SQLite file there, so a
// command works whether the daemon runs or not and says which it is.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "analysis/classifier.hpp"
#include "compare.hpp"
#include "daemon.hpp"
#include "estimate.hpp"
#include "input.hpp"
#include "io/atomic_file.hpp"
#include "refine.hpp"
#include "report.hpp"
#include "run/classify_run.hpp"
#include "server.hpp"
#include "state_dir.hpp"
#include "store.hpp"
#include "sweep.hpp"
#include "verbs.hpp"

namespace settler::cli {

namespace fs = std::filesystem;
namespace orch = settler::orchestrator;
namespace web = settler::web;
using nlohmann::json;

namespace {

json read_document(const std::string& path) {
  return read_json_document(path);
}

fs::path self_binary() {
  return fs::read_symlink("/proc/self/exe");
}

// What `settler serve` is told.
struct ServeFlags {
  std::shared_ptr<std::string> state = std::make_shared<std::string>(default_state());
  int cores = 0, max_jobs = 0, nice = 10, port = 8080;
  double max_memory_gb = 0;
  std::string sweep, executor = "local", host = "127.0.0.1";
  orch::SlurmOptions slurm;
};

void add_slurm_options(CLI::App* c, orch::SlurmOptions& slurm) {
  c->add_option("--slurm-partition", slurm.partition, "slurm: partition");
  c->add_option("--slurm-account", slurm.account, "slurm: account");
  c->add_option("--slurm-time", slurm.time_limit_minutes, "slurm: time limit, minutes")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--slurm-option", slurm.extra,
                "slurm: extra sbatch option (allow-list: --mem= --qos= --constraint= --gres= "
                "--reservation= --nice= --exclusive)");
  c->add_option("--slurm-completion-log", slurm.completion_log,
                "slurm: the controller's jobcomp/filetxt file (for jobs aged out)");
  c->add_option("--slurm-poll", slurm.poll_seconds,
                "slurm: seconds between state listings (one scontrol call for all jobs)")
      ->check(CLI::PositiveNumber)
      ->default_str("2");
}

// --submit's sweep, unless a campaign of its name is already in the store.
void submit_first(orch::Daemon& d, const ServeFlags& f, int cores) {
  orch::SweepLimits limits;
  limits.memory_bytes = orch::service_memory(*f.state);
  limits.cores = cores > 0 ? cores : orch::service_cores(*f.state);
  const auto s = orch::sweep_from_json(read_document(f.sweep), limits);
  for (const auto& c : d.store().campaigns())
    if (c.name == s.name) return;
  const auto r = d.store().submit(s);
  std::fprintf(stderr, "campaign '%s': %d new job(s), %d already known\n", s.name.c_str(),
               r.new_jobs, r.existing_jobs);
}

// The daemon and its HTTP API, until a signal stops the daemon.
void serve(const ServeFlags& f) {
  orch::DaemonOptions o;
  o.state = *f.state;
  o.cores = f.cores;
  o.max_jobs = f.max_jobs;
  o.max_memory_bytes = f.max_memory_gb * 1e9;
  o.nice = f.nice;
  o.settler_binary = self_binary();
  o.executor = f.executor;
  o.slurm = f.slurm;
  orch::Daemon d(o);
  if (!f.sweep.empty()) submit_first(d, f, o.cores);
  web::WebOptions wo;
  wo.state = *f.state;
  wo.host = f.host;
  wo.port = f.port;
  wo.daemon_health = [&d] {
    const auto h = d.health();
    return json{
        {"storage_problem", h.storage_problem}, {"since", h.since}, {"claiming", h.claiming}};
  };
  web::WebServer http(wo);
  http.start();
  std::fprintf(stderr, "settler serve: http://%s:%d/  (writes need the token in %s)\n",
               f.host.c_str(), http.port(), (fs::path(*f.state) / "api-token").c_str());
  orch::Daemon::install_signal_handlers();
  const int rc = d.run();
  http.stop();
  if (rc != 0) throw CLI::RuntimeError(rc);
}

void add_serve(CLI::App& app) {
  auto* c = app.add_subcommand("serve", "The daemon: runs the queued jobs on local cores");
  auto f = std::make_shared<ServeFlags>();
  add_state_option(c, f->state);
  c->add_option("--cores", f->cores, "Cores for jobs (threads per job x jobs; default: all)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--max-jobs", f->max_jobs, "Cap on jobs in flight (default: none beyond --cores)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--nice", f->nice, "CPU priority of the workers below the daemon's")
      ->check(CLI::Range(0, 19))
      ->default_str("10");
  c->add_option("--submit", f->sweep, "Submit this sweep first (skipped if already submitted)");
  c->add_option("--executor", f->executor, "Where jobs run: local cores or a Slurm cluster")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->default_str("local");
  add_slurm_options(c, f->slurm);
  c->add_option("--max-memory", f->max_memory_gb,
                "Memory jobs may use, GB: sweeps whose jobs would not fit are refused at submit "
                "(default: this machine's)")
      ->check(CLI::Range(0.1, 1e6));
  c->add_option("--host", f->host, "Address the HTTP API listens on")->default_str("127.0.0.1");
  c->add_option("--port", f->port, "HTTP port (0: any free one, printed at start)")
      ->check(CLI::Range(0, 65535))
      ->default_str("8080");
  c->callback([f] { serve(*f); });
}

void add_submit(CLI::App& app) {
  auto* c = app.add_subcommand("submit", "Queue a sweep (JSON) as a campaign");
  auto state = std::make_shared<std::string>(default_state());
  auto file = std::make_shared<std::string>();
  add_state_option(c, state);
  c->add_option("sweep", *file, "Sweep document (schema/sweep.schema.json)")->required();
  c->callback([=] {
    orch::SweepLimits limits;
    limits.memory_bytes = orch::service_memory(*state);
    limits.cores = orch::service_cores(*state);
    const auto s = orch::sweep_from_json(read_document(*file), limits);
    auto store = open_store(*state, true);
    const auto e = orch::estimate(s, *store, orch::service_cores(*state));
    const auto r = store->submit(s);
    std::printf("campaign '%s' (id %lld): %d new job(s), %d already queued or run%s\n",
                s.name.c_str(), (long long)r.campaign_id, r.new_jobs, r.existing_jobs,
                orch::daemon_pid(*state) > 0 ? "" : "; no daemon is running (settler serve)");
    std::printf("estimate: %.3g cell updates at %.0f MLUPS per thread (%s), %d at once: %.1f h\n",
                e.cell_updates, e.mlups_per_thread, e.speed_source.c_str(), e.concurrent_jobs,
                e.seconds / 3600);
  });
}

void add_status(CLI::App& app) {
  auto* c = app.add_subcommand("status", "Campaigns and running jobs, with progress and ETA");
  auto state = std::make_shared<std::string>(default_state());
  auto as_json = std::make_shared<bool>(false);
  add_state_option(c, state);
  c->add_flag("--json", *as_json, "JSON instead of a table");
  c->callback([=] {
    auto store = open_store(*state, false);
    const auto s = orch::status(*store, *state, orch::service_cores(*state));
    std::printf("%s\n", *as_json ? s.dump(2).c_str() : orch::status_table(s).c_str());
  });
}

void add_diagram(CLI::App& app) {
  auto* c = app.add_subcommand(
      "diagram", "The phase diagram so far, as a text grid; --compare paper scores it");
  auto state = std::make_shared<std::string>(default_state());
  auto campaign = std::make_shared<std::string>();
  auto compare = std::make_shared<std::string>();
  auto results = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  add_state_option(c, state);
  c->add_option("--campaign", *campaign, "Only this campaign's jobs");
  c->add_option("--compare", *compare,
                "Score against a reference: 'paper' (schema/reference/paper-diagram.json, "
                "compiled in) or a reference file of that form");
  c->add_option("--results", *results,
                "With --compare: results from an export (settler export: a .json or .csv file, "
                "or a folder of them) instead of the state directory")
      ->check(CLI::ExistingPath);
  c->add_flag("--json", *as_json, "With --compare: the comparison as JSON");
  c->callback([=] {
    if (compare->empty()) {
      if (!results->empty() || *as_json)
        throw CLI::ValidationError("--results and --json", "need --compare");
      auto store = open_store(*state, false);
      std::fputs(orch::diagram_text(*store, *campaign).c_str(), stdout);
      return;
    }
    const json reference = *compare == "paper" ? orch::paper_reference() : read_document(*compare);
    std::vector<orch::ResultRow> rows;
    if (!results->empty()) {
      if (!campaign->empty()) throw CLI::ValidationError("--campaign", "not with --results");
      rows = orch::results_from_export(*results);
    } else {
      rows = open_store(*state, false)->results(*campaign);
    }
    const json c = orch::compare_with_reference(reference, rows);
    std::fputs(*as_json ? (c.dump(2) + "\n").c_str() : orch::comparison_text(c).c_str(), stdout);
  });
}

void add_cancel(CLI::App& app) {
  auto* c = app.add_subcommand("cancel", "Cancel a job (by id) or a whole campaign");
  auto state = std::make_shared<std::string>(default_state());
  auto id = std::make_shared<long>(0);
  auto campaign = std::make_shared<std::string>();
  add_state_option(c, state);
  c->add_option("job", *id, "Job id")->check(CLI::PositiveNumber);
  c->add_option("--campaign", *campaign, "Cancel every job of this campaign");
  c->callback([=] {
    auto store = open_store(*state, false);
    if (!campaign->empty()) {
      std::printf("campaign '%s': %d job(s) cancelled or being cancelled\n", campaign->c_str(),
                  store->cancel_campaign(*campaign));
      return;
    }
    if (*id <= 0) throw std::invalid_argument("cancel: give a job id or --campaign NAME");
    const auto j = store->job(*id);
    if (!j) throw std::invalid_argument(fmt::format("cancel: no job {}", *id));
    if (!store->request_cancel(*id))
      throw std::invalid_argument(
          fmt::format("cancel: job {} is {} (only queued or running jobs can be cancelled)", *id,
                      name_of(j->state)));
    std::printf("job %ld: %s\n", *id,
                j->state == orch::JobState::running
                    ? "cancelling (the worker stops at its next step)"
                    : name_of(orch::JobState::cancelled).c_str());
  });
}

void add_retry(CLI::App& app) {
  auto* c = app.add_subcommand("retry", "Queue a failed, diverged or cancelled job again");
  auto state = std::make_shared<std::string>(default_state());
  auto id = std::make_shared<long>(0);
  add_state_option(c, state);
  c->add_option("job", *id, "Job id")->required()->check(CLI::PositiveNumber);
  c->callback([=] {
    auto store = open_store(*state, false);
    const auto j = store->job(*id);
    if (!j) throw std::invalid_argument(fmt::format("retry: no job {}", *id));
    if (!store->retry(*id))
      throw std::invalid_argument(
          fmt::format("retry: job {} is {} (only failed, diverged or cancelled jobs are retried)",
                      *id, name_of(j->state)));
    std::printf("job %ld: queued again\n", *id);
  });
}

void add_export(CLI::App& app) {
  auto* c = app.add_subcommand("export", "Results with their labels as CSV or JSON");
  auto state = std::make_shared<std::string>(default_state());
  auto format = std::make_shared<std::string>("csv");
  auto campaign = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  add_state_option(c, state);
  c->add_option("--format", *format, "csv or json")->check(CLI::IsMember({"csv", "json"}));
  c->add_option("--campaign", *campaign, "Only this campaign's jobs");
  c->add_option("--out", *out, "File to write (default: standard output)");
  c->callback([=] {
    auto store = open_store(*state, false);
    const auto r = store->results(*campaign);
    const std::string text =
        *format == "json" ? orch::to_json(r).dump(2) + "\n" : orch::results_csv(r);
    if (out->empty()) {
      std::fputs(text.c_str(), stdout);
      return;
    }
    io::write_atomically(*out, text);
    std::fprintf(stderr, "%zu result(s) written to %s\n", r.size(), out->c_str());
  });
}

void add_refine(CLI::App& app) {
  auto* c = app.add_subcommand(
      "refine",
      "Propose (and with --queue submit) points between neighbours that disagree, most "
      "uncertain first");
  auto state = std::make_shared<std::string>(default_state());
  auto campaign = std::make_shared<std::string>();
  auto queue = std::make_shared<bool>(false);
  auto top = std::make_shared<int>(0);
  add_state_option(c, state);
  c->add_option("campaign", *campaign, "Campaign whose diagram to refine")->required();
  c->add_flag("--queue", *queue, "Submit the proposals as a new campaign");
  c->add_option("--top", *top, "Only the N most uncertain proposals (a night's budget)")
      ->check(CLI::NonNegativeNumber);
  c->callback([=] {
    auto store = open_store(*state, false);
    const auto base = store->campaign_sweep(*campaign);
    if (!base) throw std::invalid_argument("refine: no campaign named '" + *campaign + "'");
    auto proposals = orch::propose_refinement(store->results(*campaign));
    if (*top > 0 && proposals.size() > std::size_t(*top)) proposals.resize(std::size_t(*top));
    for (const auto& p : proposals)
      std::printf("I* %-10.4g Re %-8.4g  uncertainty %.2f  %s\n", p.istar, p.re, p.uncertainty,
                  p.why.c_str());
    if (proposals.empty()) {
      std::printf("no neighbours disagree: nothing to refine\n");
      return;
    }
    int n = 1;
    std::string name;
    do {
      name = fmt::format("{}-refine-{}", *campaign, n++);
    } while ([&] {
      for (const auto& c : store->campaigns())
        if (c.name == name) return true;
      return false;
    }());
    const json sweep = orch::refinement_sweep(proposals, *base, name);
    if (!*queue) {
      std::printf("\n%s\n(not queued: add --queue to submit it as campaign '%s')\n",
                  sweep.dump(2).c_str(), name.c_str());
      return;
    }
    const auto r = store->submit(orch::sweep_from_json(sweep));
    std::printf("campaign '%s': %d new job(s)\n", name.c_str(), r.new_jobs);
  });
}

// A stored result's labels as one line: "pattern 3 (0.60), multiple".
std::string labels_text(analysis::Pattern pattern, const analysis::ContactLabel& regime,
                        std::optional<double> confidence) {
  return fmt::format("pattern {}{}, {}", pattern.text(),
                     confidence ? fmt::format(" ({:.2f})", *confidence) : "",
                     analysis::text_of(regime));
}

void add_reclassify(CLI::App& app) {
  auto* c = app.add_subcommand(
      "reclassify",
      "Relabel the stored runs with this build's classifier (after it changed), from their "
      "trajectories: no run is repeated");
  auto state = std::make_shared<std::string>(default_state());
  auto campaign = std::make_shared<std::string>();
  auto all = std::make_shared<bool>(false);
  add_state_option(c, state);
  c->add_option("--campaign", *campaign, "Only this campaign's results");
  c->add_flag("--all", *all,
              "Every finished result, also those this classifier version labelled already");
  c->callback([=] {
    // Beside a running daemon too: the labels go in as one write transaction of the store,
    // which SQLite serialises with the daemon's own.
    auto store = open_store(*state, false);
    std::vector<orch::Store::Relabel> changes;
    std::vector<std::string> moved;
    int considered = 0, unreadable = 0;
    for (const auto& r : store->results(*campaign)) {
      if (!r.finished()) continue;  // only finished runs have labels
      if (!*all && r.classifier_version >= analysis::kClassifierVersion) continue;
      ++considered;
      const fs::path dir = orch::job_directory(*state, r.key);
      json cls;
      try {
        cls = run::classify_directory(dir, 0);
      } catch (const std::exception& e) {
        ++unreadable;
        std::fprintf(stderr, "job %lld: left as it is: %s\n", static_cast<long long>(r.job),
                     e.what());
        continue;
      }
      auto labels = run::RunLabels::of_classification(std::move(cls));
      const std::string before = labels_text(r.pattern, r.contact_regime, r.pattern_confidence);
      const std::string after =
          labels_text(labels.pattern, labels.contact, labels.pattern_confidence());
      if (r.pattern != labels.pattern || r.contact_regime != labels.contact)
        moved.push_back(
            fmt::format("job {} (I* {}, Re {}): {} -> {}", r.job, r.istar, r.re, before, after));
      changes.push_back({r.job, std::move(labels)});
    }
    const auto kept = store->relabel(changes);
    for (const auto job : kept)
      std::fprintf(stderr, "job %lld: left as it is: its stored record cannot be read\n",
                   static_cast<long long>(job));
    unreadable += int(kept.size());
    std::printf(
        "reclassified %zu of %d result(s) with classifier version %d%s: %zu label(s) "
        "moved\n",
        changes.size() - kept.size(), considered, analysis::kClassifierVersion,
        unreadable ? fmt::format(" ({} left as they were: no readable run)", unreadable).c_str()
                   : "",
        moved.size());
    for (const auto& m : moved) std::printf("  %s\n", m.c_str());
  });
}

}  // namespace

void add_queue(CLI::App& app) {
  add_serve(app);
  add_submit(app);
  add_status(app);
  add_diagram(app);
  add_cancel(app);
  add_retry(app);
  add_export(app);
  add_refine(app);
  add_reclassify(app);
}

}  // namespace settler::cli
