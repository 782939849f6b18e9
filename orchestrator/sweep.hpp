// The sweep document (schema/sweep.schema.json): a campaign's name, the grids or lists over
// I*, Re, theta0 and d2, the fidelity, run lengths, threads per job, priority and an optional
// nightly window. Validated on reading: every error names the field and the allowed range.
// Expanded into jobs whose identity is their normalised parameters (JobSpec::key), so a point
// already run or queued is not run again.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/field_error.hpp"
#include "scene/two_disk.hpp"

namespace settler::orchestrator {

// One rule for campaign names (issue 38): they name a page, an API path and a row, so only
// letters, digits and . _ - (a letter or digit first), at most 100. A name such as `a/b`,
// `../../etc`, spaces only or U+202E was accepted and could then be neither viewed nor cancelled.
inline constexpr const char* kCampaignNameRule =
    "a name is 1 to 100 characters of A-Z a-z 0-9 . _ -, starting with a letter or a digit";
bool valid_campaign_name(std::string_view name);

// A window of the day in local time, in minutes after midnight; end < start spans midnight.
struct DayWindow {
  int start = 0, end = 0;
  bool contains(int minute_of_day) const;
};

// A job: one point's parameters, all of them (scene/two_disk_knobs.hpp declares each knob).
struct JobSpec : scene::TwoDiskParameters {
  std::string params() const;  // canonical JSON: the job's identity (scene::identity_of)
  std::string key() const;     // 16 hex digits of a 64-bit FNV-1a hash of params()
  scene::TwoDiskParameters scene_parameters(int checkpoint_every) const;
};

struct Sweep {
  Sweep() { base.checkpoint_every = 2000; }
  std::string name;
  std::vector<double> istar, re, theta0, d2;
  // Instead of the istar x re grid, explicit (I*, Re) points (what `settler refine` proposes).
  std::vector<std::pair<double, double>> points;
  // What every job shares: the fidelity, run and release keys as read (the point's own
  // istar, re, theta0 and d2 are the axes').
  scene::TwoDiskParameters base;
  // Each point also at this finer fidelity (the resolution check, issue 17): keys not given
  // are the sweep's, an explicit run length is scaled by the ratio of d_eq. Store::results
  // pairs the two and says whether their labels agree.
  std::optional<scene::TwoDiskParameters> verify;
  int threads = 1, priority = 0, max_failures = 3;
  std::optional<DayWindow> window;
  nlohmann::json document;  // as submitted

  // The grid (or the points), I* slowest, d2 fastest; then the same at the verify fidelity.
  std::vector<JobSpec> jobs() const;
};

// A sweep over the size limit (the HTTP layer answers 413 for it).
class SweepTooLarge : public FieldError {
 public:
  explicit SweepTooLarge(const std::string& what)
      : FieldError("", what, ErrorKind::too_large, "sweep") {}
};

struct SweepLimits {
  std::size_t max_jobs = 10000;  // the same over HTTP and on the CLI
  // The machine's memory for jobs (0: not checked) and the cores they share: a sweep whose
  // jobs would not fit, as many at once as the cores run, is refused (ErrorKind::unfit). A
  // `verify: paper` job ran at 8.5 GB and d_eq 64 (~66 GB) was accepted on 24 GB (issue 38).
  double memory_bytes = 0;
  int cores = 1;
};

// Throws std::invalid_argument("sweep.<field>: ...") for anything out of place, including
// points whose scene the builder would refuse (the first few are named).
Sweep sweep_from_json(const nlohmann::json& doc, const SweepLimits& limits = {});
// The JSON Schema of sweep documents, from the reader's tables (schema/sweep.schema.json is this).
nlohmann::json sweep_schema();

// Parameters from their canonical JSON (as stored in the jobs table).
JobSpec job_from_params(const std::string& params);

}  // namespace settler::orchestrator
