// HTML pages (see pages.hpp).
#include "pages.hpp"
#include "io/run_directory.hpp"

#include "job_files.hpp"
#include "result_row.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "motion_view.hpp"
#include "svg.hpp"

namespace settler::web {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kStyle = R"(<style>
body{font-family:sans-serif;margin:1.2em;color:#222;max-width:1100px}
a{color:#1f5fa8} table{border-collapse:collapse;font-size:13px}
td,th{border-bottom:1px solid #ddd;padding:3px 8px;text-align:left}
.bar{background:#eee;width:300px;height:12px;display:inline-block}
.bar>span{background:#2ca02c;height:12px;display:block}
.why{color:#555;font-size:13px} nav{margin-bottom:1em}
</style>)";

std::string head(const std::string& title) {
  return fmt::format(
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>{}</title>{}</head><body>"
      "<nav><a href=\"/\">phase diagram</a></nav>",
      xml_escape(title), kStyle);
}

}  // namespace

std::string number(const json& v, const char* fmtstr) {
  return v.is_number() ? fmt::format(fmt::runtime(fmtstr), v.get<double>()) : std::string("-");
}

std::optional<json> observables_columns(const fs::path& csv) {
  const auto text = read_plain_file(csv);
  if (!text) return std::nullopt;
  std::istringstream in(*text);
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string n;
    while (std::getline(ss, n, ',')) names.push_back(n);
  }
  std::vector<std::vector<double>> cols(names.size());
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string v;
    for (std::size_t k = 0; k < names.size() && std::getline(ss, v, ','); ++k) {
      try {
        cols[k].push_back(std::stod(v));
      } catch (const std::exception&) {
        cols[k].push_back(NAN);
      }
    }
    ++rows;
  }
  json data = json::object();
  for (std::size_t k = 0; k < names.size(); ++k) {
    json col = json::array();
    for (double v : cols[k]) col.push_back(std::isfinite(v) ? json(v) : json(nullptr));
    data[names[k]] = col;
  }
  return json{{"columns", names}, {"rows", rows}, {"data", data}};
}

std::string diagram_page(const std::string& svg,
                         const std::vector<orchestrator::CampaignRow>& campaigns,
                         const std::string& selected, long last_event) {
  std::string options = "<option value=\"\">all campaigns</option>";
  std::string list;
  for (const auto& c : campaigns) {
    options += fmt::format("<option value=\"{0}\"{1}>{0}</option>", xml_escape(c.name),
                           c.name == selected ? " selected" : "");
    list += fmt::format(
        "<li><a href=\"/campaigns/{0}\">{0}</a>: {1} jobs, {2} done, {3} running, "
        "{4} queued</li>",
        xml_escape(c.name), c.jobs, c.count(orchestrator::JobState::done),
        c.count(orchestrator::JobState::running), c.count(orchestrator::JobState::queued));
  }
  return head("settler: phase diagram") +
         fmt::format(R"(<h1>Two-disk sedimentation: phase diagram</h1>
<p>Campaign <select id="campaign">{}</select> <span id="live" class="why">live</span></p>
<div id="diagram">{}</div>
<p class="why">Points sit at their measured Re (eq 5.2); click one to open its job.
Patterns and contact regimes as in Table C1 and Figure 20 of Liu et al.</p>
<h2>Campaigns</h2><ul>{}</ul>
<script>
const sel = document.getElementById('campaign');
sel.onchange = () => {{ location.search = sel.value ? '?campaign=' + encodeURIComponent(sel.value) : ''; }};
let pending = null;
function redraw() {{
  const q = sel.value ? '?campaign=' + encodeURIComponent(sel.value) : '';
  fetch('/api/v1/diagram.svg' + q).then(r => r.text()).then(t => {{
    document.getElementById('diagram').innerHTML = t;
    document.getElementById('live').textContent = 'live, updated ' + new Date().toLocaleTimeString();
  }});
}}
if (window.EventSource) {{
  const es = new EventSource('/api/v1/events?after=' + {});
  es.addEventListener('job', () => {{ clearTimeout(pending); pending = setTimeout(redraw, 300); }});
}}
</script></body></html>)",
                     options, svg, list, last_event);
}

namespace {

// A finished job's labels as a table, from its result row.
std::string labels_table(const orchestrator::ResultRow& row) {
  const auto optional = [](const std::optional<double>& v, const char* f) {
    return number(v ? json(*v) : json(), f);
  };
  return fmt::format(
      "<table><tr><th>pattern</th><td id=\"pattern\">{}</td></tr><tr><th>contact regime</th>"
      "<td id=\"regime\">{}</td></tr><tr><th>confidence</th><td>pattern {}, contact {}</td></tr>"
      "<tr><th>measured Re</th><td>{}</td></tr><tr><th>status</th>"
      "<td>{}</td></tr><tr><th>seconds</th><td>{}</td></tr><tr><th>classifier</th><td "
      "id=\"classifier\">{}</td></tr></table>",
      xml_escape(row.pattern.text()), xml_escape(analysis::text_of(row.contact_regime)),
      optional(row.pattern_confidence, "{:.2f}"), optional(row.contact_confidence, "{:.2f}"),
      optional(row.re_measured, "{:.1f}"), xml_escape(name_of(row.status)),
      optional(row.seconds, "{:.0f}"),
      row.classifier_version > 0 ? fmt::format("version {}", row.classifier_version)
                                 : std::string("before versions (settler reclassify relabels it)"));
}

// The classifier's reason and decisions as a list ("" when it said nothing).
std::string reasons_list(const run::RunLabels& labels) {
  const auto& c = labels.classification;
  if (c.empty()) return "";
  std::string out = "<ul class=\"why\">";
  if (c.contains("reason") && c["reason"].is_string() && !c["reason"].get<std::string>().empty())
    out += "<li>" + xml_escape(c["reason"]) + "</li>";
  if (c.contains("decisions") && c["decisions"].is_object())
    for (const auto& [k, d] : c["decisions"].items())
      out += fmt::format("<li>{}: <b>{}</b> ({:.2f}): {}</li>", k, xml_escape(d.value("value", "")),
                         d.value("confidence", 0.0), xml_escape(d.value("why", "")));
  return out + "</ul>";
}

}  // namespace

JobParts job_parts(const std::optional<orchestrator::ResultRow>& row,
                   const std::optional<run::RunRecord>& stored, const fs::path& dir) {
  std::string labels = "<p>Not finished yet.</p>";
  std::string reasons;
  std::optional<run::RunRecord> full = stored;
  // Read as any file the pages serve (no links, a size cap: web/job_files.hpp).
  if (const auto text = full ? std::nullopt : read_plain_file(io::RunDirectory{dir}.result())) {
    try {
      full = run::run_record_from_json(json::parse(*text));
    } catch (const std::exception&) {  // an unreadable record: no reasons to show
    }
  }
  if (row) {
    labels = labels_table(*row);
    if (full) reasons = reasons_list(full->labels);
  }
  // Plots of the observables against Y*, one entry each (a title and its SVG).
  std::vector<std::string> plots;
  if (const auto obs = observables_columns(io::RunDirectory{dir}.observables())) {
    const auto& d = (*obs)["data"];
    auto col = [&](const std::string& n) {
      std::vector<double> v;
      if (d.contains(n))
        for (const auto& x : d[n]) v.push_back(x.is_number() ? x.get<double>() : NAN);
      return v;
    };
    const auto y = col("Y*");
    auto plot = [&](const std::string& title, const std::vector<std::string>& names) {
      std::vector<Series> series;
      for (const auto& n : names)
        if (d.contains(n)) series.push_back({n, y, col(n)});
      if (series.empty()) return;
      plots.push_back(fmt::format("<h3>{}</h3>", xml_escape(title)) +
                      line_plot_svg(series, "Y*", title));
    };
    // A disk's axis has no sign: theta jumps between +90 and -90 (and phi changes sign) where
    // the axis passes the horizontal. Drawn as it stands, each jump is a vertical line that
    // looks like motion; the line breaks there instead (issue 40).
    auto axis_plot = [&](const std::string& title, const std::string& column) {
      std::vector<Series> series;
      for (const std::string body : {"trailing", "leading"}) {
        if (!d.contains(column + "_" + body) || !d.contains("theta_" + body)) continue;
        series.push_back(
            axis_series(column + "_" + body, y, col(column + "_" + body), col("theta_" + body)));
      }
      if (series.empty()) return;
      plots.push_back(fmt::format("<h3>{}</h3>", xml_escape(title)) +
                      line_plot_svg(series, "Y*", title));
    };
    plot("Z*", {"Z*_trailing", "Z*_leading"});
    axis_plot("theta (deg)", "theta");
    axis_plot("phi (deg)", "phi");
    plot("D*", {"D*"});
    plot("F_L*", {"F_L*_trailing", "F_L*_leading"});
  }
  return {labels, reasons, plots};
}

std::string lattice_summary(const json& params) {
  const auto deq = orchestrator::lattice_deqs(params);
  if (!deq) return "";
  if (deq->coarse)
    return fmt::format(
        "d_eq {:g} at the disks, in a box that follows them; {:g} outside (2 levels)",
        deq->at_bodies, *deq->coarse);
  return fmt::format("d_eq {:g}, one level", deq->at_bodies);
}

std::string job_page(const orchestrator::JobRow& j,
                     const std::optional<orchestrator::ResultRow>& row,
                     const std::optional<run::RunRecord>& stored, const fs::path& dir) {
  const auto [labels, reasons, plot_list] = job_parts(row, stored, dir);
  std::string plots;
  for (const auto& p : plot_list) plots += p;
  if (plots.empty()) plots = "<p>No observables yet.</p>";
  // Sequential snapshots of the bodies and the animation (the paper's Figures 9 and 16); they
  // grow with a running job's trajectory.
  std::string motion = "<p>No trajectory yet.</p>";
  const bool live =
      j.state == orchestrator::JobState::queued || j.state == orchestrator::JobState::running;
  try {
    std::vector<std::string> names;
    if (const auto m = job_motion(dir, 12, &names))
      motion = "<div id=\"snapshots\">" + motion_svg(*m, names) + "</div>" +
               motion_animation_html(j.id, live);
    else if (live)
      motion = "<div id=\"snapshots\"><p>No trajectory yet.</p></div>" +
               motion_animation_html(j.id, live);
  } catch (const std::exception& e) {
    motion = "<p class=\"why\">The motion cannot be drawn: " + xml_escape(e.what()) + "</p>";
  }
  // Field snapshots and other files.
  std::string files;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         it != fs::recursive_directory_iterator(); ++it)
      if (plain_file(it->path()) && it->path().extension() != ".tmp") {  // links not listed
        const std::string rel = fs::relative(it->path(), dir).string();
        files += fmt::format("<li><a href=\"/api/v1/jobs/{}/artifacts/{}\">{}</a> ({} bytes)</li>",
                             j.id, xml_escape(rel), xml_escape(rel), it->file_size(ec));
      }
  return head(fmt::format("settler: job {}", j.id)) +
         fmt::format(
             R"(<h1>Job {}</h1>
<table><tr><th>I*</th><td>{:g}</td><th>Re (target)</th><td>{:g}</td><th>theta0</th><td>{:g}</td>
<th>d2</th><td>{:g}</td></tr>
<tr><th>lattice</th><td colspan="7" id="lattice">{}</td></tr></table>
<p>State <b id="state">{}</b>, attempt {}, failures {} {}</p>
<h2>Labels</h2>{}{}
<h2>Trajectories</h2><div id="plots">{}</div>
<h2>Motion</h2>{}
<h2>Files</h2><ul>{}</ul></body></html>)",
             j.id, j.istar, j.re, j.theta0, j.d2,
             xml_escape(lattice_summary(json::parse(j.params, nullptr, false))),
             xml_escape(name_of(j.state)), j.attempts, j.failures,
             j.message.empty() ? "" : "<span class=\"why\">" + xml_escape(j.message) + "</span>",
             labels, reasons, plots, motion, files);
}

std::string campaign_page(const json& c, const std::vector<orchestrator::JobRow>& jobs) {
  std::string rows;
  for (const auto& j : jobs)
    rows += fmt::format(
        "<tr><td><a href=\"/jobs/{0}\">{0}</a></td><td>{1:g}</td><td>{2:g}</td>"
        "<td>{3:g}</td><td>{4:g}</td><td>{5}</td><td>{6}</td></tr>",
        j.id, j.istar, j.re, j.theta0, j.d2, xml_escape(name_of(j.state)), j.attempts);
  const double progress = c["progress"].get<double>();
  const std::string eta = c["eta_seconds"].is_number()
                              ? fmt::format("{:.0f} s", c["eta_seconds"].get<double>())
                              : "unknown";
  const std::string name = c["campaign"];
  // "3 done, 1 running, ...": the states in the order the page has always listed them.
  std::string counts;
  for (const auto st : {orchestrator::JobState::done, orchestrator::JobState::running,
                        orchestrator::JobState::queued, orchestrator::JobState::diverged,
                        orchestrator::JobState::failed, orchestrator::JobState::cancelled})
    counts +=
        fmt::format("{}{} {}", counts.empty() ? "" : ", ", c[name_of(st)].get<int>(), name_of(st));
  return head("settler: campaign " + name) + fmt::format(R"(<h1>Campaign {}</h1>
<p><span class="bar"><span style="width:{:.0f}%"></span></span> {:.0f} % finished, ETA {}</p>
<p>{} jobs: {}.
<a href="/?campaign={}">Its phase diagram</a>.</p>
<table><tr><th>job</th><th>I*</th><th>Re</th><th>theta0</th><th>d2</th><th>state</th><th>attempts</th></tr>{}</table>
</body></html>)",
                                                         xml_escape(name), 100 * progress,
                                                         100 * progress, eta, c["jobs"].get<int>(),
                                                         counts, xml_escape(name), rows);
}

std::string not_found_page(const std::string& what) {
  return head("settler: not found") + "<h1>Not found</h1><p>" + xml_escape(what) +
         "</p></body></html>";
}

}  // namespace settler::web
