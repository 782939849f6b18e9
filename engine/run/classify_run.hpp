// A run's place in the phase diagram: the classifier (analysis/classifier) applied to a run's
// trajectory with its scene's scales. `settler run` stores this in result.json; `settler
// classify DIR` recomputes it from DIR/scene.json and DIR/trajectory.h5.
//
// The JSON: the classification (pattern, pattern_name, contact_regime, confidence, reason,
// decisions), the features it was made from and the thresholds used.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "io/trajectory.hpp"
#include "run/run_status.hpp"
#include "scene/scene.hpp"

namespace settler::run {

// The diameter of the sphere of the first body's volume (the paper's d_eq).
double equivalent_diameter(const scene::Scene& s);

// Why a scene's runs cannot be labelled (not two free bodies, no buoyant weight, contacts off),
// or nothing when they can.
std::optional<std::string> not_classifiable(const scene::Scene& s);

// Runs that are not two free bodies settling under gravity are unclassified
// (analysis::kUnclassified), with the reason. gravity_scale: what the run's gravity was scaled by
// (the Reynolds controller's mean over its window; result.json has it as gravity_window_mean), so
// forces are scaled by the buoyant weight the bodies fell under.
nlohmann::json classify_trajectory(const scene::Scene& s, const io::Trajectory& t,
                                   double gravity_scale = 1);

// A run that did not finish ("diverged", "failed", "interrupted") gets no label: its pattern
// and contact regime become unclassified with the status as the reason; the decisions and
// features stay, so one can see where it stood.
void withhold_unless_done(nlohmann::json& classification, std::optional<RunStatus> run_status);

// A run directory's scene and trajectory; throws std::runtime_error naming the file when DIR
// lacks a readable scene.json or trajectory.h5.
struct RunFiles {
  scene::Scene scene;
  io::Trajectory trajectory;
};
RunFiles read_run_directory(const std::filesystem::path& dir);

// Throws std::runtime_error naming the file when DIR lacks a readable scene or trajectory.
// The run's status and the gravity it used are read from DIR/result.json where there is one.
// until_step > 0: the trajectory as it stood after that step (what a shorter run would have
// been labelled; the run-length study of issue 16); rows past it are dropped.
nlohmann::json classify_directory(const std::filesystem::path& dir, std::int64_t until_step = 0);

}  // namespace settler::run
