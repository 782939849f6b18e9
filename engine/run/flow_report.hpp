// result.json's "flow": drag and lift coefficients and the Strouhal number of every body of a
// scene with a velocity inlet (analysis/flow_coefficients.hpp), with the stream's Reynolds
// number, and the frequency in hertz for a scene written in SI.
#pragma once

#include <nlohmann/json.hpp>

#include "io/trajectory.hpp"
#include "scene/scene.hpp"

namespace settler::run {

// Null if the scene has no velocity inlet or the trajectory is too short (fewer than 4 rows).
nlohmann::json flow_report(const scene::Scene& s, const io::Trajectory& t);

}  // namespace settler::run
