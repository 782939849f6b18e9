// Classification of a run (see classify_run.hpp).
#include "run/classify_run.hpp"
#include "io/run_directory.hpp"
#include "run/run_record.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "analysis/classifier.hpp"
#include "analysis/observables.hpp"

namespace settler::run {

using nlohmann::json;

double equivalent_diameter(const scene::Scene& s) {
  if (s.parameters.contains("deq")) return s.parameters["deq"].get<double>();
  if (s.bodies.empty()) return 0;
  return scene::make_shape(s.bodies[0])->equivalent_diameter();
}

namespace {

json unclassified(const std::string& why) {
  return {{"pattern", analysis::kUnclassified},
          {"pattern_name", analysis::kUnclassified},
          {"contact_regime", analysis::kUnclassified},
          {"confidence", {{"pattern", 0.0}, {"contact_regime", 0.0}}},
          {"reason", why},
          {"settled", false}};
}

double buoyant_weight(const scene::Scene& s, double gravity_scale) {
  const auto& b = s.bodies[0];
  return std::abs(b.density - 1) * scene::make_shape(b)->volume() * gravity_scale *
         s.gravity.norm();
}

}  // namespace

std::optional<std::string> not_classifiable(const scene::Scene& s) {
  int free = 0;
  for (const auto& b : s.bodies) free += b.motion == body::Motion::free;
  if (s.bodies.size() != 2 || free != 2)
    return "the classifier labels two free disks settling (this scene has " +
           std::to_string(s.bodies.size()) + " bodies, " + std::to_string(free) + " free)";
  if (!(buoyant_weight(s, 1) > 0)) return "no buoyant weight: the disks do not settle";
  if (s.contacts.mode == scene::ContactsMode::off)
    return "the scene turns contacts off: disk-disk contacts cannot be counted";
  return std::nullopt;
}

json classify_trajectory(const scene::Scene& s, const io::Trajectory& t, double gravity_scale) {
  if (const auto why = not_classifiable(s)) return unclassified(*why);
  const double weight = buoyant_weight(s, gravity_scale);
  if (!(weight > 0)) return unclassified("no buoyant weight: the disks do not settle");
  if (t.bodies().empty() || t.bodies()[0].size() < 2)
    return unclassified("too short: fewer than two trajectory rows");
  const auto obs = analysis::observables(t, equivalent_diameter(s), weight, s.viscosity, s.gravity);
  const analysis::Thresholds thresholds;
  const auto features = analysis::compute_features(
      obs, t.episodes_logged() ? t.episodes() : analysis::sampled_episodes(t), t.episodes_logged(),
      weight, thresholds);
  json j = analysis::to_json(analysis::classify(features, thresholds));
  j["features"] = analysis::to_json(features);
  j["thresholds"] = analysis::to_json(thresholds);
  return j;
}

void withhold_unless_done(json& c, std::optional<RunStatus> s) {
  const std::string status = s ? name_of(*s) : "unknown";
  c["run_status"] = status;
  if (s == RunStatus::done) return;
  c["pattern"] = analysis::kUnclassified;
  c["pattern_name"] = analysis::kUnclassified;
  c["contact_regime"] = analysis::kUnclassified;
  c["confidence"] = {{"pattern", 0.0}, {"contact_regime", 0.0}};
  c["reason"] = "the run did not finish (status " + status +
                "): only a finished run is labelled; the decisions show where it stood";
}

RunFiles read_run_directory(const std::filesystem::path& dir) {
  const io::RunDirectory run{dir};
  const auto scene_path = run.scene(), trajectory_path = run.trajectory();
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error(dir.string() + ": not a run directory");
  std::ifstream in(scene_path);
  if (!in) throw std::runtime_error(scene_path.string() + ": cannot read (not a run directory?)");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(scene_path.string() + ": not valid JSON: " + e.what());
  }
  auto s = scene::scene_from_json(doc);
  if (!std::filesystem::exists(trajectory_path))
    throw std::runtime_error(trajectory_path.string() + ": missing (the run wrote no trajectory)");
  return {std::move(s), io::Trajectory::read(trajectory_path)};
}

json classify_directory(const std::filesystem::path& dir, std::int64_t until_step) {
  auto [s, trajectory] = read_run_directory(dir);
  std::optional<RunStatus> status;  // unknown: no result (yet), or one that cannot be read
  double gravity_scale = 1;
  try {
    if (const auto record = read_run_record(dir)) {
      status = record->status;
      if (const auto g = record->label_gravity(); g && s.gravity.norm() > 0)
        gravity_scale = g->norm() / s.gravity.norm();
    }
  } catch (const std::invalid_argument&) {  // a record that cannot be read: state unknown
  }
  if (until_step > 0) trajectory.truncate_after(until_step);
  json c = classify_trajectory(s, trajectory, gravity_scale);
  if (until_step > 0) c["until_step"] = until_step;
  // A run still going (no result yet) or of unknown state is described, not labelled.
  withhold_unless_done(c, status);
  return c;
}

}  // namespace settler::run
