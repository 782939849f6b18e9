// The out-of-plane growth rate of a run directory (see instability.hpp).
#include "run/instability.hpp"
#include "io/run_directory.hpp"

#include <stdexcept>

#include "analysis/observables.hpp"
#include "io/trajectory.hpp"
#include "run/classify_run.hpp"
#include "scene/perturbation.hpp"
#include "scene/scene.hpp"

namespace settler::run {

using nlohmann::json;

json instability_of_directory(const std::filesystem::path& dir, const InstabilityOptions& o) {
  const auto [s, t] = read_run_directory(dir);
  if (t.bodies().empty() || t.bodies()[0].size() < 2)
    throw std::runtime_error(io::RunDirectory{dir}.trajectory().string() + ": fewer than two rows");
  const double deq = equivalent_diameter(s);
  const auto obs = analysis::observables(t, deq, 1.0, s.viscosity, s.gravity);
  bool has_axis = !s.bodies.empty();
  for (const auto& b : s.bodies) has_axis = has_axis && b.shape == "cylinder";
  const double plane = o.plane_x.value_or(0.5 * s.shape.nx);
  const auto g = analysis::out_of_plane_growth(obs, plane, has_axis, o.growth, o.yaw_ceiling);
  json j = {{"run", dir.string()},
            {"deq", deq},
            {"plane_x", plane},
            {"rows", obs.step.size()},
            {"last_step", obs.step.back()},
            {"fall_deq", obs.y_star.back()},
            {"seed", scene::perturbation_table().write(s.perturbation)},
            {"offset_cells", analysis::to_json(g.offset)},
            {"yaw_degrees", analysis::to_json(g.yaw)},
            {"options",
             {{"transient_deq", o.growth.transient},
              {"envelope_deq", o.growth.envelope},
              {"start_factor", o.growth.start_factor},
              {"offset_ceiling_cells", o.growth.ceiling},
              {"yaw_ceiling_degrees", o.yaw_ceiling}}}};
  j["sigma_per_deq"] = g.offset.ok ? json(g.offset.sigma) : json(nullptr);
  return j;
}

}  // namespace settler::run
