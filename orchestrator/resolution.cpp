// The resolution check (see resolution.hpp).
#include "resolution.hpp"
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
template <class L>
std::optional<bool> agree(const L& a, const L& b, bool labelled_a, bool labelled_b) {
  if (!labelled_a || !labelled_b) return std::nullopt;
  return a == b;
}

}  // namespace

void add_resolution_checks(std::vector<ResultRow>& rows, const std::vector<JobRow>& jobs) {
  struct Member {
    double deq;
    std::int64_t job;
  };
  std::map<std::string, std::vector<Member>> points;
  for (const auto& j : jobs) {
    const json p = json::parse(j.params);
    const auto deq = lattice_deqs(p);  // a refined job's is the d_eq at its disks
    points[point_of(p)].push_back({deq ? deq->at_bodies : 0.0, j.id});
  }
  std::map<std::int64_t, const ResultRow*> by_job;
  for (const auto& r : rows) by_job[r.job] = &r;
  std::map<std::int64_t, ResolutionCheck> checks;
  using State = ResolutionCheck::State;
  for (auto& [_, members] : points) {
    std::sort(members.begin(), members.end(),
              [](const Member& a, const Member& b) { return a.deq < b.deq; });
    if (members.size() < 2 || members.front().deq == members.back().deq) continue;
    const Member &coarse = members.front(), &fine = members.back();
    ResolutionCheck c;
    c.deq = {coarse.deq, fine.deq};
    c.jobs = {coarse.job, fine.job};
    const auto a = by_job.find(coarse.job), b = by_job.find(fine.job);
    if (a == by_job.end() || b == by_job.end()) {
      c.state = State::pending;
    } else if (!a->second->finished() || !b->second->finished()) {
      c.state = State::not_comparable;
    } else {
      const ResultRow &x = *a->second, &y = *b->second;
      c.pattern = agree(x.pattern, y.pattern, x.pattern.classified(), y.pattern.classified());
      c.contact_regime = agree(x.contact_regime, y.contact_regime, x.contact_regime.has_value(),
                               y.contact_regime.has_value());
      const bool any = c.pattern || c.contact_regime;
      const bool differ = c.pattern == false || c.contact_regime == false;
      c.state = !any ? State::not_comparable : differ ? State::unstable : State::stable;
    }
    checks[coarse.job] = c;
    checks[fine.job] = c;
  }
  for (auto& r : rows)
    if (const auto it = checks.find(r.job); it != checks.end()) r.resolution = it->second;
}

}  // namespace settler::orchestrator
