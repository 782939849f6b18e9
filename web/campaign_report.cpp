// The campaign report (see campaign_report.hpp).
#include "campaign_report.hpp"

#include <map>
#include <set>

#include <fmt/format.h>

#include "analysis/classifier.hpp"
#include "common/build_info.hpp"
#include "common/enum_names.hpp"
#include "compare.hpp"
#include "job_files.hpp"
#include "motion_view.hpp"
#include "pages.hpp"
#include "svg.hpp"

namespace settler::web {

namespace fs = std::filesystem;
namespace orch = settler::orchestrator;
using nlohmann::json;

json diagram_points(orch::Store& store, const std::string& campaign) {
  std::map<std::int64_t, json> results;
  for (const auto& r : store.results(campaign)) results[r.job] = orch::to_json(r);
  json points = json::array();
  for (const auto& j : store.jobs(campaign)) {
    json p = {{"job", j.id},
              {"istar", j.istar},
              {"re", j.re},
              {"theta0", j.theta0},
              {"d2", j.d2},
              {"state", name_of(j.state)},
              {"re_measured", nullptr},
              {"pattern", analysis::kUnclassified},
              {"contact_regime", analysis::kUnclassified}};
    if (const auto it = results.find(j.id); it != results.end()) {
      for (const char* k : {"re_measured", "pattern", "contact_regime", "pattern_confidence",
                            "contact_confidence", "re_on_target"})
        p[k] = it->second[k];
      if (it->second.contains("resolution")) p["resolution"] = it->second["resolution"];
    }
    points.push_back(p);
  }
  return points;
}

namespace {

// Printed, each card starts a page; on screen they are boxes.
constexpr const char* kReportStyle = R"(<style>
body{font-family:sans-serif;margin:1.2em;color:#222;max-width:1100px}
table{border-collapse:collapse;font-size:13px} td,th{border-bottom:1px solid #ddd;padding:3px 8px;text-align:left}
.why{color:#555;font-size:13px} pre{font-size:11px;white-space:pre-wrap}
.card{border:1px solid #ccc;border-radius:4px;padding:0.6em 1em;margin:1.2em 0}
.dirty{color:#b00} td code{white-space:pre-wrap;word-break:break-all;font-size:11px}
.plots{display:grid;grid-template-columns:1fr 1fr;gap:0 1em} .plot{break-inside:avoid}
.plot svg{width:100%;height:auto} .plot h3{margin:0.4em 0 0.1em;font-size:13px}
.motion{display:flex;gap:1em;align-items:flex-start} .motion>div{flex:1}
@media print{.card{break-before:page;border:none} h1{margin-top:0}}
</style>)";

// Totals of a comparison as "a of b" per panel, by d_eq and in all.
std::string agreement_table(const json& cmp) {
  const auto row = [](const std::string& what, const json& t) {
    const auto& p = t["patterns"];
    const auto& r = t["contact_regimes"];
    return fmt::format("<tr><td>{}</td><td>{} of {}</td><td>{} of {}</td><td>{} of {}</td></tr>",
                       what, p["agree"].get<int>(), p["compared"].get<int>(),
                       p["low_confidence"]["compared"].get<int>(), p["compared"].get<int>(),
                       r["agree"].get<int>(), r["compared"].get<int>());
  };
  std::string s =
      "<table><tr><th></th><th>patterns agree</th><th>of them at low confidence</th><th>contact "
      "regimes agree</th></tr>";
  for (const auto& [deq, t] : cmp["by_deq"].items()) s += row("d_eq " + deq, t);
  s += row("<b>all</b>", cmp["totals"]);
  return s + "</table>";
}

// What the runs cost: jobs, mean steps and hours per d_eq.
std::string cost_table(const std::vector<orch::ResultRow>& results) {
  struct Cost {
    int jobs = 0;
    double steps = 0, seconds = 0;
  };
  std::map<double, Cost> by_deq;
  for (const auto& r : results) {
    Cost& c = by_deq[r.deq().value_or(0.0)];
    ++c.jobs;
    c.steps += double(r.steps.value_or(0));
    c.seconds += r.seconds.value_or(0.0);
  }
  std::string s =
      "<table><tr><th>d_eq</th><th>finished jobs</th><th>mean steps</th><th>hours (all "
      "jobs)</th><th>hours per job</th></tr>";
  for (const auto& [deq, c] : by_deq)
    s += fmt::format(
        "<tr><td>{:g}</td><td>{}</td><td>{:.0f}</td><td>{:.2f}</td><td>{:.2f}</td></tr>", deq,
        c.jobs, c.steps / c.jobs, c.seconds / 3600, c.seconds / 3600 / c.jobs);
  return s + "</table>";
}

// The fidelity and run keys of a job's params: its identity beyond the point.
std::string fidelity_of(const json& params) {
  json f = params;
  for (const char* k : {"istar", "re", "theta0", "d2"}) f.erase(k);
  return f.dump();
}

// The plots as cells of a two-column grid, so that a card prints on about one page and no
// title is parted from its plot.
std::string plot_grid(const std::vector<std::string>& plots) {
  if (plots.empty()) return "<p class=\"why\">No observables.</p>";
  std::string out;
  for (const auto& p : plots) out += "<div class=\"plot\">" + p + "</div>";
  return "<div class=\"plots\">" + out + "</div>";
}

std::string job_card(orch::Store& store, const fs::path& state, const orch::JobRow& j,
                     const std::optional<orch::ResultRow>& row) {
  const auto stored = store.result_document(j.id);
  const fs::path dir = readable_job_directory(state, j.key);
  const auto parts = job_parts(row, stored, dir);
  std::string motion = "<p class=\"why\">No trajectory.</p>";
  try {
    std::vector<std::string> names;
    if (const auto m = job_motion(dir, 12, &names)) motion = motion_svg(*m, names);
  } catch (const std::exception& e) {
    motion = "<p class=\"why\">The motion cannot be drawn: " + xml_escape(e.what()) + "</p>";
  }
  const auto commit = row ? row->commit : std::nullopt;
  const bool rebuildable = row && row->rebuildable == true;
  const std::string code =
      commit ? xml_escape(*commit) + (rebuildable ? ""
                                                  : " <span class=\"dirty\">(not a clean commit: "
                                                    "no checkout rebuilds it)</span>")
             : std::string("-");
  return fmt::format(
      R"(<div class="card" id="job-{0}"><h2>Job {0}: I* {1:g}, Re {2:g}, theta0 {3:g}, d2 {4:g}</h2>
<table><tr><th>state</th><td>{5}</td><th>measured Re</th><td>{6}</td></tr>
<tr><th>code</th><td colspan="3">{7}</td></tr><tr><th>scene hash</th><td colspan="3">{8}</td></tr>
<tr><th>fidelity</th><td colspan="3"><code>{9}</code></td></tr></table>
<div class="motion"><div>{10}{11}</div><div><h3>Motion</h3>{12}</div></div>{13}</div>)",
      j.id, j.istar, j.re, j.theta0, j.d2, xml_escape(name_of(j.state)),
      row && row->re_measured ? fmt::format("{:.1f}", *row->re_measured) : std::string("-"), code,
      xml_escape(row && row->scene_hash ? *row->scene_hash : std::string("-")),
      xml_escape(fidelity_of(json::parse(j.params))), parts.labels, parts.reasons, motion,
      plot_grid(parts.plots));
}

std::string campaign_section(orch::Store& store, const fs::path& state, const std::string& name) {
  const auto rows = store.results(name);
  std::map<std::int64_t, orch::ResultRow> by_job;
  for (const auto& r : rows) by_job[r.job] = r;
  const json cmp = orch::compare_with_reference(orch::paper_reference(), rows);
  // Rows no commit rebuilds (a dirty tree, or no checkout), listed where they are counted.
  std::string unrebuildable;
  for (const auto& r : rows)
    if (r.rebuildable == false)
      unrebuildable +=
          fmt::format("{}<a href=\"#job-{}\">job {}</a> ({})", unrebuildable.empty() ? "" : ", ",
                      r.job, r.job, xml_escape(r.commit.value_or("")));
  if (!unrebuildable.empty())
    unrebuildable =
        "<p class=\"dirty\">From builds that no commit rebuilds: " + unrebuildable + ".</p>";
  std::string cards;
  const auto jobs = store.jobs(name);
  for (const auto& j : jobs) {
    const auto it = by_job.find(j.id);  // none yet for a job without a result
    // One job's malformed files cost its card, not the report.
    try {
      cards +=
          job_card(store, state, j, it != by_job.end() ? std::optional(it->second) : std::nullopt);
    } catch (const std::exception& e) {
      cards += fmt::format(
          "<div class=\"card\" id=\"job-{0}\"><h2>Job {0}</h2><p class=\"dirty\">This job's "
          "card cannot be drawn: {1}</p></div>",
          j.id, xml_escape(e.what()));
    }
  }
  return fmt::format(
      R"(<section class="campaign"><h1>Campaign {0}</h1>
<p>{1} jobs, {2} finished with results.</p>{8}
<h2>Phase diagram</h2>{3}
<p class="why">Points at their measured Re; beneath them, the paper's statements (bands and rings in
the colour of the label the paper allows there). Patterns and contact regimes as in Table C1 and
Figure 20 of Liu et al.</p>
<h2>Agreement with the paper</h2>{4}
<pre>{5}</pre>
<h2>What the runs cost</h2>{6}
{7}</section>)",
      xml_escape(name), jobs.size(), rows.size(),
      diagram_svg(diagram_points(store, name), "campaign " + name, orch::paper_reference(),
                  "#job-"),
      agreement_table(cmp), xml_escape(orch::comparison_text(cmp, true)), cost_table(rows), cards,
      unrebuildable);
}

}  // namespace

std::string campaign_report(orch::Store& store, const fs::path& state,
                            const std::string& campaign) {
  std::vector<std::string> names;
  for (const auto& c : store.campaigns())
    if (campaign.empty() || c.name == campaign) names.push_back(c.name);
  if (!campaign.empty() && names.empty())
    throw std::invalid_argument("report: no campaign named '" + campaign + "' in this state");
  std::string body;
  for (const auto& n : names) body += campaign_section(store, state, n);
  if (names.empty()) body = "<p>No campaigns in this state.</p>";
  return fmt::format(
      R"(<!doctype html><html><head><meta charset="utf-8"><title>settler report{}</title>{}</head><body>
<p class="why">settler {} ({}{}), report of {}.</p>{}</body></html>)",
      campaign.empty() ? "" : ": " + xml_escape(campaign), kReportStyle, build_version(),
      build_commit(), rebuildable_commit(build_commit()) ? "" : ", not a clean commit",
      xml_escape(state.string()), body);
}

}  // namespace settler::web
