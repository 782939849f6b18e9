// The pages a person opens in a browser: the phase diagram (updating as jobs finish, each point
// a link to its job), a job page (parameters, labels and why, plots of Z*, theta, phi, D* and
// F_L* against Y*, field snapshots, the log) and a campaign page (progress and ETA). Plain HTML
// with server-side SVG; the diagram page listens to the event stream to redraw.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "store.hpp"

namespace settler::web {

// last_event: the newest event id when the page is drawn; the page redraws on later ones.
std::string diagram_page(const std::string& svg,
                         const std::vector<orchestrator::CampaignRow>& campaigns,
                         const std::string& selected, long last_event);
// row: the store's result row (none: not finished); stored: the record the store holds (its labels
// are the ones a reclassify wrote; the job directory's file keeps the run's own), else the
// directory's.
std::string job_page(const orchestrator::JobRow& job,
                     const std::optional<orchestrator::ResultRow>& row,
                     const std::optional<run::RunRecord>& stored, const std::filesystem::path& dir);
// A finished job's labels (a table), the reasons for them (a list) and its plots against Y*:
// the job page's and the report's card's (web/campaign_report.hpp).
struct JobParts {
  std::string labels, reasons;
  std::vector<std::string> plots;  // each "<h3>title</h3><svg>...</svg>"; empty: no observables
};
JobParts job_parts(const std::optional<orchestrator::ResultRow>& row,
                   const std::optional<run::RunRecord>& stored, const std::filesystem::path& dir);
// The lattice a job's params (its identity) describe, for its page: "d_eq 12, one level", or
// for a refined job (deq 16, refine_levels 2) "d_eq 32 at the disks, in a box that follows them;
// 16 outside (2 levels)"; "" without a d_eq.
std::string lattice_summary(const nlohmann::json& params);

std::string campaign_page(const nlohmann::json& status,
                          const std::vector<orchestrator::JobRow>& jobs);
std::string not_found_page(const std::string& what);

// A JSON number in `fmtstr`, "-" for anything else (a value not measured, or from before).
std::string number(const nlohmann::json& v, const char* fmtstr = "{:.4g}");

// observables.csv as {"columns": [...], "rows": n, "data": {column: [values]}}.
std::optional<nlohmann::json> observables_columns(const std::filesystem::path& csv);

}  // namespace settler::web
