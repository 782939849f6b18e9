// The resolution check (see resolution.hpp).
#include "resolution.hpp"
#include "analysis/classifier.hpp"
#include "scene/two_disk_knobs.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "job_state.hpp"

namespace settler::orchestrator {

using nlohmann::json;

namespace {

// The point a job's parameters name, its fidelity left out.
std::string point_of(json params) {
  for (const auto& k : scene::two_disk_fidelity_keys()) params.erase(k);
  return params.dump();
}

// Whether two labels agree; null where either is missing.
json agree(const json& a, const json& b) {
  auto labelled = [](const json& v) { return !(v.is_string() && v == analysis::kUnclassified); };
  if (!labelled(a) || !labelled(b)) return nullptr;
  return a == b;
}

}  // namespace

void add_resolution_checks(json& rows, const std::vector<JobRow>& jobs) {
  struct Member {
    double deq;
    std::int64_t job;
  };
  std::map<std::string, std::vector<Member>> points;
  for (const auto& j : jobs) {
    const json p = json::parse(j.params);
    points[point_of(p)].push_back({p.value("deq", 0.0), j.id});
  }
  std::map<std::int64_t, const json*> by_job;
  for (const auto& r : rows) by_job[r["job"].get<std::int64_t>()] = &r;
  std::map<std::int64_t, json> checks;
  for (auto& [_, members] : points) {
    std::sort(members.begin(), members.end(),
              [](const Member& a, const Member& b) { return a.deq < b.deq; });
    if (members.size() < 2 || members.front().deq == members.back().deq) continue;
    const Member &coarse = members.front(), &fine = members.back();
    json c = {{"deq", {coarse.deq, fine.deq}},
              {"jobs", {coarse.job, fine.job}},
              {"pattern", nullptr},
              {"contact_regime", nullptr}};
    const auto a = by_job.find(coarse.job), b = by_job.find(fine.job);
    if (a == by_job.end() || b == by_job.end()) {
      c["state"] = "pending";
    } else if ((*a->second)["status"] != name_of(JobState::done) ||
               (*b->second)["status"] != name_of(JobState::done)) {
      c["state"] = "not_comparable";
    } else {
      c["pattern"] = agree((*a->second)["pattern"], (*b->second)["pattern"]);
      c["contact_regime"] = agree((*a->second)["contact_regime"], (*b->second)["contact_regime"]);
      const bool any = !c["pattern"].is_null() || !c["contact_regime"].is_null();
      const bool differ = c["pattern"] == false || c["contact_regime"] == false;
      c["state"] = !any ? "not_comparable" : differ ? "unstable" : "stable";
    }
    checks[coarse.job] = c;
    checks[fine.job] = c;
  }
  for (auto& r : rows)
    if (const auto it = checks.find(r["job"].get<std::int64_t>()); it != checks.end())
      r["resolution"] = it->second;
}

}  // namespace settler::orchestrator
