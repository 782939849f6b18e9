// One simulation from a scene to its results directory: the loop of `settler run`.
//
// DIR/scene.json     the scene as run (lattice units)
// DIR/trajectory.h5  bodies and interactions every output.trajectory_every steps (io/trajectory)
// DIR/fields/        pressure and vorticity slices (and the volume if asked) with an XDMF index
// DIR/observables.csv  section 5's Y*, Z*, theta, phi, F_H*, F_L*, D*, omega_l/omega_d per row
// DIR/checkpoint.h5  every checkpoint.every steps: fluid, bodies and effects (run/checkpoint)
// DIR/result.json    parameters, status, steps, cells, seconds, MLUPS, the active effects with
//                    the seconds each took, the measured Re, the fluid's mass drift (change of
//                    the summed delta-rho per cell), and the classification with its
//                    classifier version (engine/analysis/classifier.hpp)
// Every file is written to a temporary name and renamed. A run that goes unstable stops within
// a few steps of it (run/stability.hpp: bodies every step, the fluid every 20; a body moving
// too fast, a contact too stiff) and is recorded as "diverged" with the step, the part and the
// quantity and its value; nothing it wrote is lost and no non-finite value is stored.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "run/run_record.hpp"
#include "run/run_status.hpp"
#include "scene/scene.hpp"

namespace settler::run {

// Set (by a SIGTERM or SIGINT handler, see install_stop_handlers) to ask a running loop to
// checkpoint and stop at the end of its current step: status "interrupted", resumable.
void request_stop();
void install_stop_handlers();

struct RunOptions {
  std::filesystem::path out;
  std::int64_t steps = 0;  // 0: the scene's
  bool resume = false;     // continue from DIR/checkpoint.h5 (same scene), bit for bit
  bool progress = true;    // a line on stderr about once a second
  // If set, {"step", "steps", "mlups", "eta_seconds"} written there (atomically) about every two
  // seconds: what a supervising daemon shows as progress and ETA.
  std::filesystem::path progress_file;
  int health_every = 20;     // steps between checks of the whole fluid (bodies: every step)
  std::int64_t stop_at = 0;  // > 0: stop after this step as a signal would (checkpoint, resume)
};

struct RunResult {
  RunStatus status = RunStatus::failed;
  std::string message;
  std::int64_t steps = 0;
  RunRecord record;         // what result.json holds
  nlohmann::json diverged;  // {step, part, quantity, value} of a diverged run, else null
};

RunResult run_scene(const scene::Scene& s, const RunOptions& o);

}  // namespace settler::run
