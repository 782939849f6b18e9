// Adaptive refinement (see refine.hpp).
#include "refine.hpp"

#include "job_state.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace settler::orchestrator {

using nlohmann::json;

namespace {

struct Label {
  std::string pattern, contact;
};

double geometric_mean(double a, double b) {
  return std::stod(fmt::format("{:.4g}", std::sqrt(a * b)));
}

}  // namespace

std::vector<Proposal> propose_refinement(const json& results) {
  // (theta0, d2) -> (istar, re) -> label
  std::map<std::pair<double, double>, std::map<std::pair<double, double>, Label>> planes;
  std::set<std::tuple<double, double, double, double>> present;
  for (const auto& r : results) {
    const double i = r.at("istar"), re = r.at("re"), t = r.at("theta0"), d = r.at("d2");
    present.insert({i, re, t, d});
    if (r.value("status", "") != name_of(JobState::done)) continue;
    const std::string p = r.at("pattern").dump(), c = r.value("contact_regime", "unclassified");
    if (p == "\"unclassified\"" || c == "unclassified") continue;
    planes[{t, d}][{i, re}] = {p, c};
  }
  std::vector<Proposal> out;
  std::set<std::tuple<double, double, double, double>> proposed;
  for (const auto& plane : planes) {
    // (named, not structured bindings: clang 14, used by the fuzz build, cannot capture those)
    const auto& td = plane.first;
    const auto& points = plane.second;
    std::set<double> istars, res;
    for (const auto& [ir, _] : points) istars.insert(ir.first), res.insert(ir.second);
    const std::vector<double> I(istars.begin(), istars.end()), R(res.begin(), res.end());
    auto consider = [&](std::pair<double, double> a, std::pair<double, double> b) {
      const auto ia = points.find(a), ib = points.find(b);
      if (ia == points.end() || ib == points.end()) return;
      const Label &la = ia->second, &lb = ib->second;
      if (la.pattern == lb.pattern && la.contact == lb.contact) return;
      const double i = geometric_mean(a.first, b.first), re = geometric_mean(a.second, b.second);
      const auto key = std::make_tuple(i, re, td.first, td.second);
      if (present.count(key) || !proposed.insert(key).second) return;
      std::string what;
      if (la.pattern != lb.pattern) what = "pattern " + la.pattern + " vs " + lb.pattern;
      if (la.contact != lb.contact)
        what +=
            (what.empty() ? "" : ", ") + std::string("contact ") + la.contact + " vs " + lb.contact;
      out.push_back({i, re, td.first, td.second,
                     fmt::format("between (I* {}, Re {}) and (I* {}, Re {}): {}", a.first, a.second,
                                 b.first, b.second, what)});
    };
    for (double re : R)
      for (std::size_t k = 0; k + 1 < I.size(); ++k) consider({I[k], re}, {I[k + 1], re});
    for (double i : I)
      for (std::size_t k = 0; k + 1 < R.size(); ++k) consider({i, R[k]}, {i, R[k + 1]});
  }
  // Points whose only missing neighbour pairs have no result (holes in the grid) are left out.
  std::erase_if(out, [](const Proposal& p) { return p.why.empty(); });
  return out;
}

json refinement_sweep(const std::vector<Proposal>& p, const json& base, const std::string& name) {
  json s = {{"settler_sweep", 1}, {"name", name}};
  for (const char* k : {"fidelity", "run", "threads", "priority", "max_failures", "window"})
    if (base.contains(k)) s[k] = base[k];
  // One (theta0, d2) per sweep: the proposals of the first plane (the usual case).
  json points = json::array();
  if (!p.empty()) {
    s["theta0"] = json::array({p[0].theta0});
    s["d2"] = json::array({p[0].d2});
  }
  for (const auto& q : p)
    if (q.theta0 == p[0].theta0 && q.d2 == p[0].d2) points.push_back({q.istar, q.re});
  s["points"] = points;
  return s;
}

}  // namespace settler::orchestrator
