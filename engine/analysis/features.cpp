// Features of a two-disk run (see features.hpp).
#include "analysis/features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/signal.hpp"
#include "body/rigid_body.hpp"

namespace settler::analysis {

using body::Vec3;

namespace {

constexpr double kDeg = 180 / std::numbers::pi;

template <class V>
V slice(const V& v, std::size_t from) {
  return V(v.begin() + std::ptrdiff_t(from), v.end());
}

// Axis from pitch and yaw (the inverse of observables' definitions).
Vec3 axis_of(double theta, double phi) {
  const double t = theta / kDeg, p = phi / kDeg;
  return Vec3(std::sin(p), std::cos(p) * std::cos(t), std::cos(p) * std::sin(t));
}

// Change of the least-squares line of y over its span.
double trend_change(const std::vector<double>& y) {
  if (y.size() < 2) return 0;
  const auto r = detrend(y);
  return std::abs((y.back() - r.back()) - (y.front() - r.front()));
}

// Y* at a step, by linear interpolation of the rows.
double fall_at(const Observables& o, std::int64_t step) {
  const auto& s = o.step;
  if (s.empty()) return 0;
  if (step <= s.front()) return o.y_star.front();
  if (step >= s.back()) return o.y_star.back();
  const auto it = std::lower_bound(s.begin(), s.end(), step);
  const std::size_t i = std::size_t(it - s.begin());
  const double w = double(step - s[i - 1]) / double(s[i] - s[i - 1]);
  return o.y_star[i - 1] + w * (o.y_star[i] - o.y_star[i - 1]);
}

BodyFeatures body_features(const Observables& o, const BodySeries& b, std::size_t w0,
                           const Thresholds& t) {
  BodyFeatures f;
  f.name = b.name;
  const auto theta_row = slice(b.theta, w0), phi_row = slice(b.phi, w0);
  const std::size_t n = theta_row.size();
  // Net rotation: the axis is a line, so it is made sign-continuous first; the summed cross
  // products of successive axes cancel for an oscillation and add up for a tumble.
  // The angles the swing is judged on are that continuous axis' too: the rows' theta jumps
  // from +90 to -90 deg (and phi changes sign) where the axis passes the horizontal, which read
  // as a swing of 180 deg for a disk that only wobbles about it (issue 40; the plots break
  // their lines there instead).
  std::vector<double> theta(n), phi(n);
  Vec3 prev = axis_of(theta_row[0], phi_row[0]), turn = Vec3::Zero();
  double tilt = 0, ratio = 0, xmin = 1e300, xmax = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 a = axis_of(theta_row[i], phi_row[i]);
    if (a.dot(prev) < 0) a = -a;
    phi[i] = std::atan2(a.x(), std::hypot(a.y(), a.z())) * kDeg;
    theta[i] = std::atan2(a.z(), a.y()) * kDeg;
    if (i > 0) theta[i] -= 360 * std::round((theta[i] - theta[i - 1]) / 360);
    if (i > 0) {
      const Vec3 c = prev.cross(a);
      const double s = c.norm();
      if (s > 0) turn += c / s * std::atan2(s, prev.dot(a));
    }
    prev = a;
    tilt += std::acos(std::min(1.0, std::abs(a.y()))) * kDeg;
    ratio += b.omega_ratio[w0 + i];
    xmin = std::min(xmin, b.x_star[w0 + i]);
    xmax = std::max(xmax, b.x_star[w0 + i]);
  }
  // Only rotation about horizontal axes flips a disk end over end; a swing in two planes at
  // once (a cone about the vertical) accumulates rotation about the vertical instead.
  f.net_turns = std::hypot(turn.x(), turn.z()) / (2 * std::numbers::pi);
  f.tilt_mean = tilt / double(n);
  f.omega_ratio = ratio / double(n);
  f.x_range = xmax - xmin;
  // With its axis near horizontal (edgewise) a disk's phi turns it about the vertical: for an
  // axisymmetric body a neutral direction, so neither unsteadiness nor a swing. Its steadiness
  // is judged on the tilt (theta) and the path, its planarity on the path (X* range) alone.
  f.phi_is_yaw = f.tilt_mean >= t.axis_vertical;
  const std::vector<double> no_phi(n, 0.0);
  const auto& phi_used = f.phi_is_yaw ? no_phi : phi;
  for (double p : phi_used) f.phi_max = std::max(f.phi_max, std::abs(p));
  // Path slopes: lateral displacement per fall, by central differences.
  std::vector<double> sz(n, 0.0), sx(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = w0 + i, lo = j > w0 ? j - 1 : j, hi = j + 1 < o.y_star.size() ? j + 1 : j;
    const double dy = o.y_star[hi] - o.y_star[lo];
    if (std::abs(dy) > 1e-12) {
      sz[i] = (b.z_star[hi] - b.z_star[lo]) / dy;
      sx[i] = (b.x_star[hi] - b.x_star[lo]) / dy;
    }
  }
  f.theta_amplitude = settled_amplitude(theta);
  f.phi_amplitude = settled_amplitude(phi_used);
  f.slope_amplitude = std::max(settled_amplitude(sz), settled_amplitude(sx));
  f.angle_drift = std::max(trend_change(theta), trend_change(phi_used));
  f.slope_drift = std::max(trend_change(sz), trend_change(sx));
  // The swing: pitch, or yaw where that moves more (and is not a neutral turn).
  const bool use_phi = amplitude(detrend(phi_used)) > amplitude(detrend(theta));
  f.swing_signal = use_phi ? "phi" : "theta";
  const auto& swing = use_phi ? phi_used : theta;
  const auto peak = dominant_peak(detrend(swing));
  f.peak_fraction = peak.fraction;
  f.cycles = peak.cycles;
  const double window_fall = o.y_star.back() - o.y_star[w0];
  f.cycle_fall = peak.cycles > 0 ? window_fall / peak.cycles : 0;
  f.amplitude_change = amplitude_change(swing);
  return f;
}

ContactFeatures contact_features(const Observables& o, const std::vector<io::ContactEpisode>& eps,
                                 bool logged, double weight, std::size_t w0, const Thresholds& t) {
  ContactFeatures c;
  c.logged = logged;
  const std::int64_t end = o.step.back(), start = o.step[w0];
  for (const auto& e : eps) {
    if (e.a < 0 || e.b < 0) {
      ++c.wall_episodes;
      continue;
    }
    ++c.raw_episodes;
    const double y0 = fall_at(o, e.first), y1 = fall_at(o, e.last);
    if (!c.contacts.empty() && y0 - c.contacts.back().y_last < t.merge_fall) {
      auto& m = c.contacts.back();
      m.last = std::max(m.last, e.last);
      m.y_last = std::max(m.y_last, y1);
      m.min_gap = std::min(m.min_gap, e.min_gap);
      m.peak_force = std::max(m.peak_force, e.peak_force / weight);
      m.solid = m.solid || e.solid;
      ++m.raw;
    } else {
      c.contacts.push_back({e.first, e.last, y0, y1, e.min_gap, e.peak_force / weight, e.solid, 1});
    }
    // Steps of the window in contact (raw episodes: the merged gaps are not contact).
    const std::int64_t lo = std::max(e.first, start), hi = std::min(e.last, end);
    if (hi >= lo) c.window_fraction += double(hi - lo + 1);
  }
  const double window_steps = double(end - start + 1);
  c.window_fraction /= window_steps;
  if (!c.contacts.empty()) {
    const auto& l = c.contacts.back();
    // "At the end": the last logged step, or within the last output interval of it.
    const std::int64_t interval = o.step.size() > 1 ? o.step[1] - o.step[0] : 1;
    c.at_end = l.last >= end - interval;
    c.last_fall = l.y_last - l.y_first;
    c.last_window_fraction =
        double(std::min(l.last, end) - std::max(l.first, start) + 1) / window_steps;
    c.last_window_fraction = std::max(0.0, c.last_window_fraction);
  }
  if (!o.d_star.empty()) {
    c.d_star_end = o.d_star.back();
    c.d_star_min = *std::min_element(o.d_star.begin(), o.d_star.end());
    // Closing rate over the last closing_window of fall (least squares of D* against Y*).
    const double y_end = o.y_star.back();
    double sy = 0, sd = 0, syy = 0, syd = 0;
    int n = 0;
    for (std::size_t i = 0; i < o.y_star.size(); ++i) {
      if (o.y_star[i] < y_end - t.closing_window) continue;
      sy += o.y_star[i], sd += o.d_star[i], syy += o.y_star[i] * o.y_star[i];
      syd += o.y_star[i] * o.d_star[i], ++n;
    }
    const double den = n * syy - sy * sy;
    if (n >= 3 && den > 0) c.closing_rate = -(n * syd - sy * sd) / den;
  }
  return c;
}

}  // namespace

std::vector<io::ContactEpisode> sampled_episodes(const io::Trajectory& t) {
  std::int64_t interval = 1;
  if (!t.bodies().empty() && t.bodies()[0].size() > 1)
    interval = t.bodies()[0][1].step - t.bodies()[0][0].step;
  std::vector<io::ContactEpisode> out;
  for (const auto& r : t.interactions()) io::add_to_episodes(out, r.record, r.step, interval);
  return out;
}

Features compute_features(const Observables& o, const std::vector<io::ContactEpisode>& episodes,
                          bool logged, double weight, const Thresholds& t) {
  if (o.bodies.size() != 2)
    throw std::invalid_argument("classify: a two-disk run is needed (this one has " +
                                std::to_string(o.bodies.size()) + " bodies)");
  if (!(weight > 0)) throw std::invalid_argument("classify: the buoyant weight must be positive");
  Features f;
  f.rows = o.step.size();
  f.re_measured = o.re_measured;
  if (f.rows < 2) return f;
  const std::size_t w0 = std::min(f.rows - 1, std::size_t(double(f.rows) * t.transient_fraction));
  f.window_rows = f.rows - w0;
  f.last_step = o.step.back();
  f.window_first_step = o.step[w0];
  f.total_fall = o.y_star.back() - o.y_star.front();
  f.window_fall = o.y_star.back() - o.y_star[w0];
  for (const auto& b : o.bodies) f.bodies.push_back(body_features(o, b, w0, t));
  f.contact = contact_features(o, episodes, logged, weight, w0, t);
  return f;
}

nlohmann::json to_json(const Features& f) {
  using nlohmann::json;
  json bodies = json::array();
  for (const auto& b : f.bodies)
    bodies.push_back({{"name", b.name},
                      {"theta_amplitude_deg", b.theta_amplitude},
                      {"phi_amplitude_deg", b.phi_amplitude},
                      {"slope_amplitude", b.slope_amplitude},
                      {"angle_drift_deg", b.angle_drift},
                      {"slope_drift", b.slope_drift},
                      {"swing_signal", b.swing_signal},
                      {"peak_fraction", b.peak_fraction},
                      {"cycles", b.cycles},
                      {"cycle_fall_deq", b.cycle_fall},
                      {"amplitude_change", b.amplitude_change},
                      {"net_turns", b.net_turns},
                      {"tilt_mean_deg", b.tilt_mean},
                      {"phi_max_deg", b.phi_max},
                      {"phi_is_yaw", b.phi_is_yaw},
                      {"x_range_deq", b.x_range},
                      {"omega_l_over_omega_d", b.omega_ratio}});
  json contacts = json::array();
  for (const auto& c : f.contact.contacts)
    contacts.push_back({{"first_step", c.first},
                        {"last_step", c.last},
                        {"y_first", c.y_first},
                        {"y_last", c.y_last},
                        {"min_gap_cells", c.min_gap},
                        {"peak_force_star", c.peak_force},
                        {"solid", c.solid},
                        {"raw_episodes", c.raw}});
  const auto& c = f.contact;
  return {{"rows", f.rows},
          {"window_rows", f.window_rows},
          {"window_first_step", f.window_first_step},
          {"last_step", f.last_step},
          {"total_fall_deq", f.total_fall},
          {"window_fall_deq", f.window_fall},
          {"re_measured", f.re_measured},
          {"bodies", bodies},
          {"contact",
           {{"logged", c.logged},
            {"raw_episodes", c.raw_episodes},
            {"contacts", contacts},
            {"wall_episodes", c.wall_episodes},
            {"window_fraction", c.window_fraction},
            {"at_end", c.at_end},
            {"last_fall_deq", c.last_fall},
            {"last_window_fraction", c.last_window_fraction},
            {"d_star_end", c.d_star_end},
            {"d_star_min", c.d_star_min},
            {"closing_rate", c.closing_rate}}}};
}

nlohmann::json to_json(const Thresholds& t) {
  return {{"transient_fraction", t.transient_fraction},
          {"min_window_rows", t.min_window_rows},
          {"min_window_fall", t.min_window_fall},
          {"min_cycles", t.min_cycles},
          {"steady_angle", t.steady_angle},
          {"steady_slope", t.steady_slope},
          {"periodic_peak", t.periodic_peak},
          {"unsettled_change", t.unsettled_change},
          {"tumble_turns", t.tumble_turns},
          {"planar_yaw", t.planar_yaw},
          {"planar_drift", t.planar_drift},
          {"axis_vertical", t.axis_vertical},
          {"merge_fall", t.merge_fall},
          {"enduring_fraction", t.enduring_fraction},
          {"late_contact_fall", t.late_contact_fall},
          {"closing_rate", t.closing_rate},
          {"closing_distance", t.closing_distance},
          {"closing_window", t.closing_window}};
}

}  // namespace settler::analysis
