// A state directory with seeded results for the web tests: a campaign of three points, two
// finished with results, observables and a field file, one queued.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "daemon.hpp"
#include "store.hpp"

namespace settler::test {

inline std::filesystem::path seeded_state(const std::string& name) {
  namespace fs = std::filesystem;
  using nlohmann::json;
  namespace orch = settler::orchestrator;
  const fs::path state = fs::temp_directory_path() / "settler-test-web" / name;
  fs::remove_all(state);
  orch::prepare_state_directory(state);
  orch::Store store(state / "settler.db");
  const json sweep = {{"settler_sweep", 1},
                      {"name", "seeded"},
                      {"istar", {5.97e-3, 2.86e-2}},
                      {"re", {100, 255}},
                      {"fidelity", {{"deq", 8}}}};
  store.submit(orch::sweep_from_json(sweep));
  // Jobs 1..3 finished (patterns 1, 2 and unclassified), job 4 stays queued.
  const json labels[] = {{{"pattern", 1}, {"contact_regime", "enduring"}},
                         {{"pattern", 2}, {"contact_regime", "multiple"}},
                         {{"pattern", "unclassified"}, {"contact_regime", "single"}}};
  for (int k = 0; k < 3; ++k) {
    const auto j = store.claim(8, 0);
    const fs::path dir = orch::job_directory(state, j->key);
    fs::create_directories(dir / "fields");
    std::ofstream csv(dir / "observables.csv");
    csv << "step,Y*,D*,Z*_trailing,X*_trailing,theta_trailing,phi_trailing,"
           "omega_l/omega_d_trailing,F_H*_trailing,F_L*_trailing,Z*_leading,X*_leading,"
           "theta_leading,phi_leading,omega_l/omega_d_leading,F_H*_leading,F_L*_leading\n";
    for (int i = 0; i < 50; ++i)
      csv << 50 * i << "," << 0.5 * i << "," << 2.8 - 0.03 * i << "," << 0.01 * i << ",0," << 60 - i
          << ",0,0,0.5,0," << 0.02 * i << ",0," << 55 - i << ",0,0,-0.5," << (i > 40 ? 0.3 : 0.0)
          << "\n";
    std::ofstream(dir / "fields" / "fields.xmf") << "<Xdmf/>";
    std::ofstream(dir / "log.txt") << "step 1/10\n";
    json result = {
        {"status", "done"},
        {"steps", 2500},
        {"seconds", 12.5},
        {"mlups", 150.0},
        {"re_measured", 90.0 + 80 * k},
        // Job 1 (target 100) fell at 90: off its target, as its result says.
        {"re_on_target", k == 0 ? json(false) : json(nullptr)},
        // Job 3 came from a dirty tree: no commit rebuilds it (issue 40).
        {"code", {{"commit", k == 2 ? "0123456789ab-dirty" : "0123456789ab"}}},
        {"pattern", labels[k]["pattern"]},
        {"contact_regime", labels[k]["contact_regime"]},
        {"classification",
         {{"reason", ""},
          // Job 2's pattern is the nearest row only (issue 17): a low confidence.
          {"confidence", {{"pattern", k == 1 ? 0.3 : 0.8}, {"contact_regime", 0.9}}},
          {"decisions",
           {{"dynamics", {{"value", "steady"}, {"confidence", 0.8}, {"why", "settled"}}}}}}}};
    std::ofstream(dir / "result.json") << result.dump();
    orch::Outcome o;
    o.kind = settler::orchestrator::AttemptEnd::done;
    o.exit_code = 0;
    o.result = settler::run::run_record_from_json(result);
    store.finish(j->id, o);
  }
  return state;
}

// A one-point sweep named `name` (d_eq 8), for submits in the web tests.
inline nlohmann::json small_sweep(const std::string& name) {
  return {{"settler_sweep", 1},
          {"name", name},
          {"istar", {2.86e-2}},
          {"re", {50}},
          {"fidelity", {{"deq", 8}}}};
}

}  // namespace settler::test
