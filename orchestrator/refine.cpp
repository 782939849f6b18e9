// Adaptive refinement (see refine.hpp).
#include "refine.hpp"
#include "analysis/classifier.hpp"

#include "job_state.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <Eigen/Dense>

#include <fmt/format.h>

namespace settler::orchestrator {

using nlohmann::json;

namespace {

struct Labelled {
  double istar, re;
  std::string label;
  double confidence;
};

double geometric_mean(double a, double b) {
  return std::stod(fmt::format("{:.4g}", std::sqrt(a * b)));
}

// Features of a point: 1, log10 I*, log10 Re (scaled by the fitted points' spread).
struct Scaling {
  double mi = 0, si = 1, mr = 0, sr = 1;
  Eigen::Vector3d at(double istar, double re) const {
    return {1.0, (std::log10(istar) - mi) / si, (std::log10(re) - mr) / sr};
  }
};

// One logistic model per label, one against the rest, by Newton's method (IRLS).
class LabelModels {
 public:
  explicit LabelModels(const std::vector<Labelled>& points) {
    double n = double(points.size());
    for (const auto& p : points) sc_.mi += std::log10(p.istar) / n, sc_.mr += std::log10(p.re) / n;
    double vi = 0, vr = 0;
    for (const auto& p : points)
      vi += std::pow(std::log10(p.istar) - sc_.mi, 2) / n,
          vr += std::pow(std::log10(p.re) - sc_.mr, 2) / n;
    sc_.si = std::max(std::sqrt(vi), 0.1), sc_.sr = std::max(std::sqrt(vr), 0.1);
    std::set<std::string> labels;
    for (const auto& p : points) labels.insert(p.label);
    for (const auto& l : labels) beta_[l] = fit(points, l);
  }
  double probability(const std::string& label, double istar, double re) const {
    const auto it = beta_.find(label);
    if (it == beta_.end()) return 0;
    return 1 / (1 + std::exp(-it->second.dot(sc_.at(istar, re))));
  }

 private:
  Eigen::Vector3d fit(const std::vector<Labelled>& points, const std::string& label) const {
    constexpr double kRidge = 0.1;  // keeps separable labels' boundary finite and smooth
    Eigen::Vector3d beta = Eigen::Vector3d::Zero();
    for (int iteration = 0; iteration < 50; ++iteration) {
      Eigen::Matrix3d h = kRidge * Eigen::Matrix3d::Identity();
      h(0, 0) = 1e-9;  // the intercept is not regularised
      Eigen::Vector3d g = kRidge * beta;
      g(0) = 0;
      for (const auto& p : points) {
        const Eigen::Vector3d x = sc_.at(p.istar, p.re);
        const double q = 1 / (1 + std::exp(-beta.dot(x)));
        const double w = std::clamp(p.confidence, 0.05, 1.0);
        g += w * (q - (p.label == label ? 1.0 : 0.0)) * x;
        h += w * q * (1 - q) * x * x.transpose();
      }
      const Eigen::Vector3d step = h.ldlt().solve(g);
      beta -= step;
      if (step.norm() < 1e-10) break;
    }
    return beta;
  }
  Scaling sc_;
  std::map<std::string, Eigen::Vector3d> beta_;
};

}  // namespace

std::vector<Proposal> propose_refinement(const std::vector<ResultRow>& results) {
  using Plane = std::pair<double, double>;           // (theta0, d2)
  std::map<Plane, std::vector<Labelled>> panels[2];  // patterns, contact regimes
  std::set<std::tuple<double, double, double, double>> present;
  for (const auto& r : results) {
    const double i = r.istar, re = r.re, t = r.theta0, d = r.d2;
    present.insert({i, re, t, d});
    if (!r.finished()) continue;
    // A label without a confidence (an old export) counts as sure.
    if (r.pattern.classified())
      panels[0][{t, d}].push_back(
          {i, re, "pattern " + r.pattern.text(), r.pattern_confidence.value_or(1.0)});
    if (r.contact_regime)
      panels[1][{t, d}].push_back({i, re, "contact " + analysis::text_of(r.contact_regime),
                                   r.contact_confidence.value_or(1.0)});
  }
  // One proposal per point: its highest uncertainty over the panels, every reason kept.
  std::map<std::tuple<double, double, double, double>, Proposal> by_point;
  for (const auto& panel : panels)
    for (const auto& entry : panel) {
      // (named, not structured bindings: clang 14, used by the fuzz build, cannot capture those)
      const auto& plane = entry.first;
      const auto& points = entry.second;
      const LabelModels models(points);
      std::map<std::pair<double, double>, const Labelled*> at;
      std::set<double> istars, res;
      for (const auto& p : points)
        at[{p.istar, p.re}] = &p, istars.insert(p.istar), res.insert(p.re);
      const std::vector<double> I(istars.begin(), istars.end()), R(res.begin(), res.end());
      auto consider = [&](std::pair<double, double> a, std::pair<double, double> b) {
        const auto ia = at.find(a), ib = at.find(b);
        if (ia == at.end() || ib == at.end()) return;
        const Labelled &la = *ia->second, &lb = *ib->second;
        if (la.label == lb.label) return;
        const double i = geometric_mean(a.first, b.first), re = geometric_mean(a.second, b.second);
        const auto key = std::make_tuple(i, re, plane.first, plane.second);
        if (present.count(key)) return;
        const double pa = models.probability(la.label, i, re) + 1e-12,
                     pb = models.probability(lb.label, i, re) + 1e-12;
        const double q = pa / (pa + pb), u = 1 - std::abs(2 * q - 1);
        const std::string why = fmt::format(
            "{} (confidence {:.2f}) at (I* {:g}, Re {:g}) vs {} ({:.2f}) at (I* {:g}, Re {:g}): "
            "P({}) = {:.2f} here",
            la.label, la.confidence, a.first, a.second, lb.label, lb.confidence, b.first, b.second,
            la.label, q);
        Proposal fresh;
        fresh.istar = i, fresh.re = re, fresh.theta0 = plane.first, fresh.d2 = plane.second;
        const auto it = by_point.try_emplace(key, fresh).first;
        it->second.uncertainty = std::max(it->second.uncertainty, u);
        it->second.why += (it->second.why.empty() ? "" : "; ") + why;
      };
      for (double re : R)
        for (std::size_t k = 0; k + 1 < I.size(); ++k) consider({I[k], re}, {I[k + 1], re});
      for (double i : I)
        for (std::size_t k = 0; k + 1 < R.size(); ++k) consider({i, R[k]}, {i, R[k + 1]});
    }
  std::vector<Proposal> out;
  for (auto& [_, p] : by_point) out.push_back(std::move(p));
  std::stable_sort(out.begin(), out.end(), [](const Proposal& a, const Proposal& b) {
    return a.uncertainty > b.uncertainty;
  });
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
