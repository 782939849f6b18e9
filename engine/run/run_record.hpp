// result.json as a type (issue 39): what `settler run` writes at the end of a run, and what the
// daemon, the store, the classifier, `settler reclassify` and the pages read back, each key
// spelled in run_record.cpp alone.
//
// Records of older builds and hand-made ones may lack any key but "status": a field they lack
// stays absent (std::nullopt) and is not written back, so a record read and written again is
// the document it was. Four keys this build always writes read absent as "" or null and are
// written so: message, and resumed_from, re_measured and settling_speed (null where there is
// none). A number that was not finite is written null and kept so. Keys this build does not
// know (a newer build's) are kept as read. A key of the wrong type is refused
// (std::invalid_argument naming it); a label no table knows reads as not decided, so that one
// record never makes a results table unreadable, and is written back as it was.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/labels.hpp"
#include "body/shape.hpp"
#include "run/run_status.hpp"

namespace settler::run {

// The build behind a run (common/build_info.hpp): an exported row names the code behind it.
struct CodeVersion {
  std::optional<std::string> version, commit, simd_target;
  nlohmann::json other = nlohmann::json::object();  // keys a newer build added, as read
  friend bool operator==(const CodeVersion&, const CodeVersion&) = default;
};

// The Re a run aimed at and whether it landed within the tolerance (null: Re not measured).
// A hand-made record may say whether it landed without saying where it aimed.
struct ReynoldsTarget {
  std::optional<double> target, tolerance;
  std::optional<bool> on_target;
  friend bool operator==(const ReynoldsTarget&, const ReynoldsTarget&) = default;
};

// A run's phase-diagram labels and how the classifier decided them.
struct RunLabels {
  analysis::Pattern pattern;  // not decided unless the classifier decided it
  analysis::ContactLabel contact;
  std::optional<std::string> pattern_name;
  std::optional<nlohmann::json> features;  // the classifier's measured features
  // The classifier's output but the features: the labels again, reason, decisions, confidence,
  // classifier_version.
  nlohmann::json classification = nlohmann::json::object();
  // A label no table knows (another build's), kept as it was written; and whether the record
  // has labels at all (a hand-made one may not).
  std::optional<nlohmann::json> pattern_as_written, contact_as_written;
  bool written = true;

  // From what the classifier returns (analysis/classifier.hpp, run/classify_run.hpp).
  static RunLabels of_classification(nlohmann::json c);
  // Not decided, with the reason (a classifier that threw).
  static RunLabels undecided(const std::string& reason);
  int classifier_version() const;  // 0: labelled before versions
  std::optional<double> pattern_confidence() const;
  std::optional<double> contact_confidence() const;
  friend bool operator==(const RunLabels&, const RunLabels&) = default;
};

struct RunRecord {
  RunStatus status = RunStatus::failed;
  std::string message;
  std::optional<std::string> scene, scene_hash, precision;
  std::optional<CodeVersion> code;
  std::optional<nlohmann::json> parameters;  // the builder's point (I*, Re, ...)
  std::optional<std::int64_t> steps, steps_requested, cells;
  std::optional<std::int64_t> resumed_from;          // null: this attempt began at step 1
  std::optional<double> seconds, mlups, mass_drift;  // mass drift: of the summed delta-rho per cell
  std::optional<double> re_measured, settling_speed;  // null: not measured
  std::optional<std::string> re_method;
  // The gravity at the end (the Reynolds controller may scale it) and its mean over the
  // controller's window, which scales the forces for the labels.
  std::optional<body::Vec3> gravity_used, gravity_window_mean;
  std::optional<ReynoldsTarget> reynolds;
  // Reports of their own parts, stored as their parts write them: until_settled
  // (run/settle_watch), checkpoint_rejected and checkpoints_rejected (this attempt's refusal and
  // every attempt's), effects (each effect's seconds and report), stability (run/stability),
  // diverged_at ({step, part, quantity, value} or null), si_frame and si (a scene written in SI),
  // flow (run/flow_report).
  std::optional<nlohmann::json> until_settled, checkpoint_rejected, checkpoints_rejected, effects,
      stability, diverged_at, si_frame, si, flow;
  RunLabels labels;
  nlohmann::json other = nlohmann::json::object();  // keys this build does not know, as read

  // The gravity whose mean scaled the forces of the labels (where the record says).
  std::optional<body::Vec3> label_gravity() const {
    return gravity_window_mean ? gravity_window_mean : gravity_used;
  }
  // Every attempt's checkpoint refusals, oldest first (older records kept only the last).
  nlohmann::json all_checkpoint_rejections() const;
  friend bool operator==(const RunRecord&, const RunRecord&) = default;
};

nlohmann::json to_json(const RunRecord& r);
RunRecord run_record_from_json(const nlohmann::json& j);  // std::invalid_argument, naming the key

// DIR/result.json read back: nothing when there is none; std::invalid_argument when it is not
// a record (not JSON, or a key of the wrong type), naming the file.
std::optional<RunRecord> read_run_record(const std::filesystem::path& dir);
void write_run_record(const std::filesystem::path& dir, const RunRecord& r);  // atomically

}  // namespace settler::run
