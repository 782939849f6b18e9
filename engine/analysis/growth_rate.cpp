// Fitting the exponential growth of the out-of-plane motion (see growth_rate.hpp).
#include "analysis/growth_rate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::analysis {

namespace {

// Least squares of ln A on fall over rows [lo, hi] with A > 0.
void fit_window(const std::vector<double>& fall, const std::vector<double>& a, std::size_t lo,
                std::size_t hi, GrowthFit& f) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = lo; i <= hi; ++i) {
    if (!(a[i] > 0)) continue;
    const double x = fall[i], y = std::log(a[i]);
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
  }
  f.rows = int(n);
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (!(vx > 0)) {
    f.reason = "the window spans no fall";
    return;
  }
  f.sigma = cxy / vx;
  f.r2 = vy > 0 ? cxy * cxy / (vx * vy) : 1.0;
  f.ok = true;
}

// The largest value of the signal over the trailing `width` of fall, row by row.
std::vector<double> envelope_of(const std::vector<double>& fall, const std::vector<double>& s,
                                double width) {
  std::vector<double> a(s.size());
  std::size_t first = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    while (fall[first] < fall[i] - width) ++first;
    a[i] = *std::max_element(s.begin() + long(first), s.begin() + long(i) + 1);
  }
  return a;
}

}  // namespace

GrowthFit fit_growth(const std::vector<double>& fall, const std::vector<double>& signal,
                     const GrowthOptions& o) {
  if (fall.size() != signal.size()) throw std::invalid_argument("fit_growth: lengths differ");
  GrowthFit f;
  const std::size_t n = fall.size();
  const std::vector<double> a = envelope_of(fall, signal, o.envelope);
  std::size_t t = 0;  // the transient's end
  while (t < n && fall[t] < o.transient) ++t;
  if (t >= n) {
    f.reason = fmt::format("the run fell less than the transient ({:g} d_eq)", o.transient);
    return f;
  }
  // The reference level: the amplitude at the transient's end (an envelope already, so a zero
  // crossing of a swing does not set it).
  const double ref = a[t];
  f.reference = ref;
  if (!(ref > 0)) {
    f.reason = "the signal is zero at the transient's end (an exactly symmetric run)";
    return f;
  }
  std::size_t lo = t;
  while (lo < n && a[lo] < o.start_factor * ref) ++lo;
  f.growing = lo < n && a[lo] < o.ceiling;
  if (!f.growing) lo = t;
  if (a[lo] >= o.ceiling) {
    f.reason =
        fmt::format("the signal is past the ceiling ({:g}) at the transient's end", o.ceiling);
    return f;
  }
  std::size_t hi = lo;
  while (hi + 1 < n && a[hi + 1] < o.ceiling) ++hi;
  f.from = fall[lo], f.to = fall[hi];
  f.amplitude_from = a[lo], f.amplitude_to = a[hi];
  if (int(hi - lo + 1) < o.min_rows) {
    f.rows = int(hi - lo + 1);
    f.reason = fmt::format("{} rows in the window, fewer than {}", f.rows, o.min_rows);
    return f;
  }
  fit_window(fall, a, lo, hi, f);
  return f;
}

OutOfPlaneGrowth out_of_plane_growth(const Observables& obs, double plane_x, bool has_axis,
                                     const GrowthOptions& o, double yaw_ceiling) {
  OutOfPlaneGrowth g;
  const std::size_t n = obs.step.size();
  for (std::size_t i = 0; i < n; ++i) {
    double off = 0, yaw = 0;
    for (const auto& b : obs.bodies) {
      off = std::max(off, std::abs(b.position[i].x() - plane_x));
      if (has_axis) yaw = std::max(yaw, std::abs(b.phi[i]));
    }
    g.fall.push_back(obs.y_star[i]);
    g.offset_cells.push_back(off);
    g.yaw_degrees.push_back(yaw);
  }
  g.offset = fit_growth(g.fall, g.offset_cells, o);
  if (has_axis) {
    GrowthOptions y = o;
    y.ceiling = yaw_ceiling;
    g.yaw = fit_growth(g.fall, g.yaw_degrees, y);
  } else {
    g.yaw.reason = "the bodies have no axis";
  }
  return g;
}

nlohmann::json to_json(const GrowthFit& f) {
  nlohmann::json j = {{"ok", f.ok}, {"rows", f.rows}, {"reference", f.reference}};
  if (!f.ok) {
    j["reason"] = f.reason;
    return j;
  }
  j["sigma_per_deq"] = f.sigma;
  j["e_folding_deq"] = f.sigma != 0 ? nlohmann::json(1 / f.sigma) : nlohmann::json(nullptr);
  j["r2"] = f.r2;
  j["window"] = {{"from_deq", f.from},
                 {"to_deq", f.to},
                 {"amplitude_from", f.amplitude_from},
                 {"amplitude_to", f.amplitude_to},
                 {"chosen_by", f.growing ? "growth" : "fixed (no growth past the start factor)"}};
  return j;
}

}  // namespace settler::analysis
