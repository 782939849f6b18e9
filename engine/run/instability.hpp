// `settler bench instability`: the growth rate of a run's out-of-plane motion (issue 35), read
// from a run directory (scene.json and trajectory.h5, written by `settler run` or a campaign's
// worker, finished or still going), with the fit of analysis/growth_rate.
#pragma once

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "analysis/growth_rate.hpp"

namespace settler::run {

struct InstabilityOptions {
  analysis::GrowthOptions growth;
  double yaw_ceiling = 2;         // degrees: the paper's planar limit
  std::optional<double> plane_x;  // the release plane, cells (default: the box's x centre)
};

// {"sigma_per_deq" (the offset's, the headline), "offset": fit, "yaw": fit, "deq", "plane_x",
// "fall_deq" (the run's), "rows", "seed" (the scene's perturbation), "options"}. Throws
// std::runtime_error naming the file when DIR lacks a readable scene or trajectory.
nlohmann::json instability_of_directory(const std::filesystem::path& dir,
                                        const InstabilityOptions& o);

}  // namespace settler::run
