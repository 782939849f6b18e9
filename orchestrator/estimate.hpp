// What a sweep will cost before it runs: its cell updates (every point's scene: cells x steps)
// over this machine's measured speed. The speed is the mean MLUPS per thread of the runs this
// store has finished (so it tracks the machine, the resolution mix and the coupling's share);
// with none yet, the figure measured for the main job's runs here (docs/PERFORMANCE.md).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"
#include "store.hpp"
#include "sweep.hpp"

namespace settler::orchestrator {

// MLUPS per thread of one coupled two-disk job here, one job per core, both cores busy
// (settler serve on examples/default-campaign.json, d_eq 6: 223-235 per job, mean 227; it was
// 186-190 while the fluid's full health check ran every 100 steps, see docs/ACCURACY.md).
inline constexpr double kFallbackMlupsPerThread = 227;
// How much faster a coupled d_eq 16 step is with populations in 16 bits than in float, same run
// (bench/half-speed.sh, docs/PERFORMANCE.md: 1.23-1.38, 2 threads). The store's measured speed
// is taken as float's: a half job's updates are costed at that speed times this.
inline constexpr double kHalfSpeedup = 1.3;

struct SweepEstimate {
  std::size_t jobs = 0;
  double cell_updates = 0;
  double mlups_per_thread = 0;
  std::string speed_source;  // "N finished runs in this store" or the fallback
  int concurrent_jobs = 1;   // cores / threads per job
  double seconds = 0;        // wall time with that many jobs at once
  nlohmann::json to_json() const;
};

SweepEstimate estimate(const Sweep& sweep, Store& store, int cores);

// A job's cost: its cell updates at its least length (cells x steps), and the same counted at
// float's speed (16-bit storage's go kHalfSpeedup faster). The estimate and `settler scene
// presets` both cost jobs with it.
struct JobCost {
  double updates = 0, float_updates = 0;
};
JobCost job_cost(const scene::Scene& s);

}  // namespace settler::orchestrator
