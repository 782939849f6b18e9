// The hard corners of the (I*, Re) plane and of the set-up (issue 9): each case a scene at a
// given resolution, run through `settler run`'s loop, reported as refused before the run (the
// scene validation says what to change), bounded (with the mass drift, largest speeds and
// kinetic energies it stayed within) or diverged (the step, the part and the quantity that gave
// it away). The tests run every case short and coarse (tests/run/test_hard_cases.cpp);
// `settler-hard-cases` runs them longer and prints the table of docs/ACCURACY.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run/run_record.hpp"

#include "scene/scene.hpp"

namespace settler::validation {

struct HardCase {
  std::string name, what;
  std::function<scene::Scene(double deq, std::int64_t steps)> build;
};

// Re 1000 coarse, tau near 1/2, rho_s/rho_f 1.2 / 1.1 / 1.05, disks meeting fast, a disk
// thrown onto a wall, the thinnest disks, theta0 = 0 and 80 deg, d2 = 0.94 d_eq.
std::vector<HardCase> hard_cases();

struct HardCaseOutcome {
  std::string name;
  double deq = 0;
  std::string outcome;  // refused | bounded | diverged | failed
  std::string message;  // the refusal, the divergence or the failure
  std::vector<std::string> warnings;
  std::optional<run::RunRecord> result;  // result.json of the run (none when refused)
  bool stored_non_finite = false;        // a NaN or inf in result.json or observables.csv
  double seconds = 0;
  int contacts = 0;      // interaction episodes (pairs and walls) logged
  double min_gap = 1e9;  // the smallest gap in any of them, cells
};

HardCaseOutcome run_hard_case(const HardCase& c, double deq, std::int64_t steps,
                              const std::filesystem::path& out);

// One markdown row (and the header) for docs/ACCURACY.md.
std::string hard_case_header();
std::string hard_case_row(const HardCaseOutcome& o);

}  // namespace settler::validation
