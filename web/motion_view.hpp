// The job page's pictures of the motion: sequential snapshots of the bodies' true outlines in
// the y-z and x-y planes at equal intervals of fall (as the paper's Figures 9 and 16, contacts
// marked), and the frames the page's animation plays, read from a job directory's scene.json
// and trajectory.h5 (written as the run goes, so a running job's pictures grow).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/motion.hpp"

namespace settler::web {

// The motion of the job in `dir` at `frames` rows, or nothing while it has no trajectory.
// Throws std::runtime_error for a directory whose scene or trajectory cannot be read.
std::optional<analysis::Motion> job_motion(const std::filesystem::path& dir, std::size_t frames,
                                           std::vector<std::string>* names = nullptr);

// The snapshot figure: one panel per plane, equal scales, every frame's outlines
// (path.outline, data-frame and data-body set; frames inside a contact filled).
std::string motion_svg(const analysis::Motion& m, const std::vector<std::string>& names);

// What the animation reads: {bodies, total_fall, frames: [{step, fall, touching, at_wall,
// centre, yz, xy}], contacts: [{a, b, first, last, fall_first, fall_last}]}, coordinates in
// d_eq rounded to 1e-3.
nlohmann::json motion_json(const analysis::Motion& m, const std::vector<std::string>& names);

// The animation's markup and script for job `id` (an SVG that a timer advances; its data-frame
// attribute is the frame shown). It fetches /api/v1/jobs/ID/motion, and again every 10 s with
// the snapshot figure while `live` (the job is not finished).
std::string motion_animation_html(std::int64_t id, bool live);

}  // namespace settler::web
