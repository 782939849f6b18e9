// Table C1 and Figure 20b as rules over the features (see classifier.hpp).
#include "analysis/classifier.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

namespace settler::analysis {

namespace {

constexpr double kProvisionalConfidence = 0.45;  // the most a provisional decision gets

// 0.5 at the threshold, rising to 1 at a factor of 3 from it (either side).
double margin(double x, double threshold) {
  if (!(x > 0) || !(threshold > 0)) return 1.0;
  return 0.5 + 0.5 * std::min(1.0, std::abs(std::log(x / threshold)) / std::log(3.0));
}

struct Row {
  int number;
  const char* dynamics;
  const char* motion;
  ContactRegime contact;
  const char* orientation;  // "any" for tumbling
  const char* description;
};

// Appendix C, Table C1. Pattern 2's motion is "transitional" in the table; Figure 20a draws it
// in regime I (planar), and so does this table.
constexpr std::array<Row, 10> kTable{{
    {1, "steady", "planar", ContactRegime::enduring, "vertical",
     "Steady falling with enduring disk-disk contact"},
    {2, "periodic", "planar", ContactRegime::multiple, "vertical",
     "Periodic swinging with intermittent disk-disk contacts"},
    {3, "periodic", "3d", ContactRegime::multiple, "vertical",
     "Three-dimensional oscillating with intermittent contacts"},
    {4, "steady", "planar", ContactRegime::single, "vertical",
     "Separation after a single collision and steady falling with major axes of the disks "
     "aligned vertically"},
    {5, "chaotic", "3d", ContactRegime::single, "vertical",
     "Separation after a single collision and chaotic three-dimensional oscillating with the "
     "major axes aligned almost vertically"},
    {6, "chaotic", "3d", ContactRegime::none, "vertical",
     "Falling without disk-disk contact and three-dimensional oscillating with the major axes "
     "aligned almost vertically"},
    {7, "steady", "planar", ContactRegime::single, "horizontal",
     "Separation after a single collision and steady falling with major axes aligned "
     "horizontally"},
    {8, "steady", "planar", ContactRegime::single, "mixed",
     "Separation after a single collision and steady falling with no preferential alignment of "
     "the major axes"},
    {9, "chaotic", "3d", ContactRegime::none, "horizontal",
     "Falling without disk-disk contact and three-dimensional oscillating with the major axes "
     "aligned almost horizontally"},
    {10, "tumbling", "3d", ContactRegime::none, "any", "Tumbling without disk-disk contact"},
}};

Decision unclassified(std::string why) {
  return {kUnclassified, 0, std::move(why), false};
}

// A best guess where the run is too short to be sure (not settled, a slow drift, a contact
// still lasting, disks still closing in): below 0.5 always, nearer 0.5 the closer the run is
// to settling (closeness 1 at the threshold).
Decision provisional(std::string value, double closeness, std::string why) {
  const double c = kProvisionalConfidence * std::clamp(closeness, 0.1, 1.0);
  return {std::move(value), c, "provisional: " + std::move(why), true};
}

Decision dynamics(const Features& f, const Thresholds& t) {
  if (f.window_rows < std::size_t(t.min_window_rows))
    return unclassified(fmt::format("too short: {} rows after the transient (need {})",
                                    f.window_rows, t.min_window_rows));
  if (f.window_fall < t.min_window_fall)
    return unclassified(fmt::format(
        "too short: the leading disk fell {:.1f} d_eq after the transient (need {:.0f}); run "
        "longer",
        f.window_fall, t.min_window_fall));
  const auto turner = std::max_element(f.bodies.begin(), f.bodies.end(),
                                       [](auto& a, auto& b) { return a.net_turns < b.net_turns; });
  if (turner->net_turns >= t.tumble_turns)
    return {"tumbling", margin(turner->net_turns, t.tumble_turns),
            fmt::format("the {} disk's axis turned {:.2f} times net in the window", turner->name,
                        turner->net_turns)};
  // Steady: every disk's settled swing and path slope small, and not drifting.
  double steady = 1, worst_angle = 0, worst_slope = 0;
  bool is_steady = true;
  for (const auto& b : f.bodies) {
    const double angle = std::max({b.theta_amplitude, b.phi_amplitude, b.angle_drift});
    const double slope = std::max(b.slope_amplitude, b.slope_drift);
    worst_angle = std::max(worst_angle, angle);
    worst_slope = std::max(worst_slope, slope);
    is_steady = is_steady && angle < t.steady_angle && slope < t.steady_slope;
  }
  steady = std::min(margin(worst_angle, t.steady_angle), margin(worst_slope, t.steady_slope));
  if (is_steady)
    return {"steady", steady,
            fmt::format("settled swing {:.2f} deg (< {}) and path slope {:.3f} (< {})", worst_angle,
                        t.steady_angle, worst_slope, t.steady_slope)};
  // Not steady: the disk that swings most decides between periodic and chaotic.
  const auto swinger = std::max_element(f.bodies.begin(), f.bodies.end(), [](auto& a, auto& b) {
    return std::max(a.theta_amplitude, a.phi_amplitude) <
           std::max(b.theta_amplitude, b.phi_amplitude);
  });
  const auto& s = *swinger;
  if (s.cycles < t.min_cycles) {
    // Too few cycles to call it an oscillation. Settled amplitudes below the steady limits
    // mean it is a drift towards (or away from) a steady fall; else a swing not yet counted.
    bool small = true;
    for (const auto& b : f.bodies)
      small = small && std::max(b.theta_amplitude, b.phi_amplitude) < t.steady_angle &&
              b.slope_amplitude < t.steady_slope;
    const char* guess = small                                ? "steady"
                        : s.peak_fraction >= t.periodic_peak ? "periodic"
                                                             : "chaotic";
    return provisional(
        guess, double(s.cycles) / t.min_cycles,
        fmt::format("a slow drift, not an oscillation: the {} disk's strongest variation of {} "
                    "has {} cycle(s) in the window (need {} to call it periodic or chaotic); "
                    "{} by its amplitudes; run longer",
                    s.name, s.swing_signal, s.cycles, t.min_cycles, guess));
  }
  if (s.peak_fraction >= t.periodic_peak) {
    if (s.amplitude_change > t.unsettled_change)
      return provisional(
          "periodic", t.unsettled_change / s.amplitude_change,
          fmt::format("not settled: the {} disk's swing amplitude changes by {:.0f} % between "
                      "the halves of the window (limit {:.0f} %); run longer",
                      s.name, 100 * s.amplitude_change, 100 * t.unsettled_change));
    return {"periodic",
            std::min(margin(s.peak_fraction, t.periodic_peak),
                     margin(std::max(s.amplitude_change, 1e-3), t.unsettled_change)),
            fmt::format("the {} disk's {} has {:.0f} % of its power in one line, {} cycles of "
                        "{:.1f} d_eq",
                        s.name, s.swing_signal, 100 * s.peak_fraction, s.cycles, s.cycle_fall)};
  }
  return {"chaotic", margin(s.peak_fraction, t.periodic_peak),
          fmt::format("the {} disk's {} spreads its power: {:.0f} % in the strongest line (< "
                      "{:.0f} %)",
                      s.name, s.swing_signal, 100 * s.peak_fraction, 100 * t.periodic_peak)};
}

// The yaw the planarity test counts, and what it leaves out: a disk whose axis lies near
// horizontal turns about the vertical through phi, a neutral direction, so its phi is not
// counted; the reason says so, since the phi plot beside it shows the turn (issue 40).
std::string uncounted_phi(const Features& f) {
  std::string s;
  for (const auto& b : f.bodies)
    if (b.phi_is_yaw)
      s += fmt::format(
          "; phi of the {} disk not counted (its axis {:.0f} deg from the vertical, "
          "where phi turns it about the vertical)",
          b.name, b.tilt_mean);
  return s;
}

Decision motion(const Features& f, const Thresholds& t) {
  double yaw = 0, drift = 0;
  for (const auto& b : f.bodies) yaw = std::max(yaw, b.phi_max), drift = std::max(drift, b.x_range);
  const double c = std::min(margin(std::max(yaw, 1e-3), t.planar_yaw),
                            margin(std::max(drift, 1e-4), t.planar_drift));
  const std::string left_out = uncounted_phi(f);
  if (yaw < t.planar_yaw && drift < t.planar_drift)
    return {"planar", c,
            fmt::format("|phi| <= {:.1f} deg (< {}){} and X* range {:.2f} d_eq (< {})", yaw,
                        t.planar_yaw, left_out, drift, t.planar_drift)};
  return {"3d", yaw >= t.planar_yaw ? margin(yaw, t.planar_yaw) : margin(drift, t.planar_drift),
          fmt::format("|phi| up to {:.1f} deg (limit {}){}, X* range {:.2f} d_eq (limit {})", yaw,
                      t.planar_yaw, left_out, drift, t.planar_drift)};
}

Decision contact_from_episodes(const Features& f, const Thresholds& t);

Decision contact(const Features& f, const Thresholds& t) {
  const auto& c = f.contact;
  if (f.rows < 2) return unclassified("too short: no trajectory rows");
  Decision d = contact_from_episodes(f, t);
  if (!c.logged && d.value != kUnclassified) {
    // Sampled at output rows only (an older trajectory): a brief contact may have been missed.
    d.confidence = std::min(d.confidence, 0.75);
    d.why +=
        " (episodes sampled at output rows: contacts shorter than the output interval may "
        "be missed)";
  }
  return d;
}

Decision contact_from_episodes(const Features& f, const Thresholds& t) {
  const auto& c = f.contact;
  const bool closing = c.closing_rate > t.closing_rate && c.d_star_end < t.closing_distance;
  const int n = int(c.contacts.size());
  if (c.at_end) {
    // Confidence: 0.5 at the threshold, 1 when the contact covers the whole window.
    const double covered =
        (c.last_window_fraction - t.enduring_fraction) / std::max(1e-9, 1 - t.enduring_fraction);
    if (c.last_window_fraction >= t.enduring_fraction)
      return {name_of(ContactRegime::enduring), 0.5 + 0.5 * std::min(1.0, covered),
              fmt::format("in contact to the end, over {:.0f} % of the window (>= {:.0f} %)",
                          100 * c.last_window_fraction, 100 * t.enduring_fraction)};
    if (c.last_fall >= t.late_contact_fall)
      return provisional(
          n >= 2 ? name_of(ContactRegime::multiple) : name_of(ContactRegime::enduring),
          c.last_window_fraction / t.enduring_fraction,
          fmt::format("a contact began at Y* = {:.1f} and lasts to the end ({:.1f} d_eq, {:.0f} % "
                      "of the window, {} contact(s) in all): run longer to tell enduring from "
                      "intermittent",
                      c.contacts.back().y_first, c.last_fall, 100 * c.last_window_fraction, n));
  }
  if (n >= 2)
    return {name_of(ContactRegime::multiple), n >= 3 ? 1.0 : 0.75,
            fmt::format("{} separate contacts ({} episodes logged)", n, c.raw_episodes)};
  if (closing)
    return provisional(
        n == 1 ? name_of(ContactRegime::single) : name_of(ContactRegime::none),
        t.closing_rate / c.closing_rate,
        fmt::format("the disks still close in at the end (dD*/dY* = {:.4f}, D* = {:.2f}) after {} "
                    "contact(s): run longer",
                    -c.closing_rate, c.d_star_end, n));
  if (n == 1)
    return {name_of(ContactRegime::single), c.closing_rate > 0 ? 0.75 : 1.0,
            fmt::format("one contact at Y* = {:.1f}..{:.1f}, then apart (D* = {:.2f} at the end)",
                        c.contacts[0].y_first, c.contacts[0].y_last, c.d_star_end)};
  return {name_of(ContactRegime::none), c.closing_rate > 0 ? 0.75 : 1.0,
          fmt::format("never within the lubrication range; D* >= {:.2f}", c.d_star_min)};
}

Decision orientation(const Features& f, const Thresholds& t) {
  int vertical = 0;
  double c = 1;
  std::string tilts;
  for (const auto& b : f.bodies) {
    vertical += b.tilt_mean < t.axis_vertical;
    c = std::min(c, margin(std::max(b.tilt_mean, 1e-3), t.axis_vertical));
    tilts += fmt::format("{}{} {:.0f} deg", tilts.empty() ? "" : ", ", b.name, b.tilt_mean);
  }
  const int n = int(f.bodies.size());
  const char* v = vertical == n ? "vertical" : vertical == 0 ? "horizontal" : "mixed";
  return {v, c,
          fmt::format("mean tilt of the axes from the vertical: {} (boundary {} deg)", tilts,
                      t.axis_vertical)};
}

}  // namespace

std::string pattern_description(int p) {
  for (const auto& r : kTable)
    if (r.number == p) return r.description;
  return kUnclassified;
}

namespace {

// Which of a run's decisions a row of Table C1 disagrees with.
std::vector<const Decision*> disagreements(const Classification& c, const Row& r) {
  std::vector<const Decision*> d;
  if (c.dynamics.value != r.dynamics) d.push_back(&c.dynamics);
  if (c.motion.value != r.motion) d.push_back(&c.motion);
  if (c.contact.value != name_of(r.contact)) d.push_back(&c.contact);
  if (std::string(r.orientation) != "any" && c.orientation.value != r.orientation)
    d.push_back(&c.orientation);
  return d;
}

const char* decision_name(const Classification& c, const Decision* d) {
  return d == &c.dynamics  ? "dynamics"
         : d == &c.motion  ? "motion"
         : d == &c.contact ? "contact"
                           : "orientation";
}

// The row the run is nearest to: the one whose disagreeing decisions the run is least sure
// of (the least summed confidence to overturn), then the fewest, then the lowest number.
void label_with_nearest_row(Classification& c, std::vector<std::string>& why) {
  const Row* best = nullptr;
  double best_cost = 1e300;
  std::size_t best_count = 99;
  for (const auto& r : kTable) {
    const auto d = disagreements(c, r);
    double cost = 0;
    for (const auto* x : d) cost += x->confidence;
    if (cost < best_cost - 1e-12 || (std::abs(cost - best_cost) <= 1e-12 && d.size() < best_count))
      best = &r, best_cost = cost, best_count = d.size();
  }
  c.pattern = Pattern::row(best->number);
  c.pattern_name = best->description;
  const auto d = disagreements(c, *best);
  double agreeing = 1, overturned = 1;
  for (const Decision* x : {&c.dynamics, &c.motion, &c.contact, &c.orientation}) {
    if (std::find(d.begin(), d.end(), x) == d.end())
      agreeing = std::min(agreeing, x->confidence);
    else
      overturned *= 1 - x->confidence;
  }
  // A row that is matched exactly: the weakest decision's confidence. One that is not: below
  // 0.5, lower the surer the decisions it overturns.
  c.pattern_confidence =
      d.empty() ? agreeing : std::max(0.05, std::min(0.45, agreeing * overturned));
  if (d.empty()) return;
  std::string names;
  for (const auto* x : d) {
    c.disagreeing.push_back(decision_name(c, x));
    names += fmt::format("{}{} {}", names.empty() ? "" : ", ", decision_name(c, x), x->value);
  }
  why.push_back(fmt::format(
      "no row of Table C1 has {} dynamics, {} motion, {} contact and {} axes: nearest is pattern "
      "{}, {} decision(s) apart (this run's {})",
      c.dynamics.value, c.motion.value, c.contact.value, c.orientation.value, best->number,
      d.size(), names));
}

}  // namespace

Classification classify(const Features& f, const Thresholds& t) {
  Classification c;
  c.dynamics = dynamics(f, t);
  c.motion = motion(f, t);
  c.contact = contact(f, t);
  c.orientation = orientation(f, t);
  c.contact_regime = contact_from_text(c.contact.value, "contact");
  c.contact_confidence = c.contact.confidence;
  c.pattern_name = kUnclassified;
  std::vector<std::string> why;
  if (c.contact.value == kUnclassified) why.push_back("contact: " + c.contact.why);
  if (c.dynamics.value == kUnclassified) why.push_back("dynamics: " + c.dynamics.why);
  c.settled = why.empty();
  for (const Decision* x : {&c.dynamics, &c.motion, &c.contact, &c.orientation})
    if (x->provisional) {
      c.settled = false;
      why.push_back(fmt::format("{}: {}", decision_name(c, x), x->why));
    }
  if (c.dynamics.value != kUnclassified && c.contact.value != kUnclassified)
    label_with_nearest_row(c, why);
  for (const auto& w : why) c.reason += (c.reason.empty() ? "" : "; ") + w;
  return c;
}

nlohmann::json to_json(const Classification& c) {
  using nlohmann::json;
  auto d = [](const Decision& x) {
    return json{{"value", x.value},
                {"confidence", x.confidence},
                {"why", x.why},
                {"provisional", x.provisional}};
  };
  return {
      {"pattern", to_json(c.pattern)},
      {"pattern_name", c.pattern_name},
      {"contact_regime", to_json(c.contact_regime)},
      {"confidence", {{"pattern", c.pattern_confidence}, {"contact_regime", c.contact_confidence}}},
      {"reason", c.reason},
      {"classifier_version", kClassifierVersion},
      {"settled", c.settled},
      {"nearest_row_disagrees_with", c.disagreeing},
      {"decisions",
       {{"dynamics", d(c.dynamics)},
        {"motion", d(c.motion)},
        {"contact", d(c.contact)},
        {"orientation", d(c.orientation)}}}};
}

}  // namespace settler::analysis
