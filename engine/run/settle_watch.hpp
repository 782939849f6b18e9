// The run loop's side of until_settled (scene/until_settled.hpp): at each check the trajectory
// so far is classified; the run may end once the labels are settled and equal to the previous
// check's. Checks only read, so a run's steps are bit for bit those of a fixed-length run; on a
// resume the checks before the checkpoint are replayed from the trajectory, so an interrupted
// run ends where an uninterrupted one would.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/trajectory.hpp"
#include "run/run_status.hpp"
#include "scene/scene.hpp"

namespace settler::run {

class SettleWatch {
 public:
  // The labels of the trajectory so far (classify_trajectory unless a test scripts them).
  using Labeller = std::function<nlohmann::json(const io::Trajectory&)>;
  // steps: the run's least length (the scene's, or the caller's override).
  SettleWatch(const scene::Scene& s, std::int64_t steps, Labeller labeller = nullptr);

  std::int64_t last_step() const { return cap_; }  // the most steps the run may take
  // After step k: true when a check falls on k and finds the labels settled and unchanged.
  bool settled_at(std::int64_t k, const io::Trajectory& t);
  // On a resume after step `done`: the checks up to it, from the trajectory as it was then.
  // True when the run ends at `done` (a check fell on it and its end test holds: the run was
  // stopped just before that test).
  bool replay(const io::Trajectory& t, std::int64_t done);
  // result.json's "until_settled": what ended the run, and the checks.
  nlohmann::json report(std::int64_t done, RunStatus status) const;
  bool due(std::int64_t k) const;  // a check falls on step k

 private:
  struct Check {
    std::int64_t step;
    std::string pattern, contact_regime;
    bool settled;
    double confidence;  // the smaller of the two labels' confidences
  };
  Check check(std::int64_t k, const io::Trajectory& t) const;
  bool ends_at_last_check();  // the end rule on the last two checks; records the end

  Labeller labeller_;
  std::int64_t steps_, least_, every_, first_, cap_;
  double confidence_;          // needed at two checks for an end before steps_
  std::int64_t ended_at_ = 0;  // the check that ended the run
  std::string off_why_;        // why the run has a fixed length (empty: it is watched)
  std::vector<Check> checks_;
  bool ended_settled_ = false;
};

}  // namespace settler::run
