// The classifier on synthetic runs: one built for each of Table C1's ten patterns and each
// contact regime of Figure 20b, the borderline cases it labels only provisionally (a slow
// drift, a swing that has not settled, disks still closing in, a contact still lasting), the
// nearest row where no row matches, and a run too short to label at all.
// The series are written as a run would leave them (Observables plus the contact episode log).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "analysis/classifier.hpp"
#include "analysis/signal.hpp"

using namespace settler;
using analysis::Observables;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kEvery = 50;        // steps per row
constexpr double kPerRow = 0.25;  // d_eq fallen per row

using Series = std::function<double(int body, double y)>;

struct Synthetic {
  int rows = 400;  // 100 d_eq of fall, the window the last 50
  Series theta = [](int, double) { return 5.0; };
  Series phi = [](int, double) { return 0.0; };
  Series z = [](int, double) { return 0.0; };
  Series x = [](int, double) { return 0.0; };
  std::function<double(double)> d_star = [](double) { return 1.0; };
  std::vector<std::pair<double, double>> contacts;  // Y* spans of disk-disk contact
  bool logged = true;
};

std::int64_t step_at(double y) {
  return std::int64_t(std::llround(y / kPerRow + 1) * kEvery);
}

analysis::Classification classify(const Synthetic& s, analysis::Features* out = nullptr) {
  Observables o;
  o.bodies.resize(2);
  o.bodies[0].name = "trailing";
  o.bodies[1].name = "leading";
  o.leading = 1;
  o.re_measured = 100;
  for (int i = 0; i < s.rows; ++i) {
    const double y = i * kPerRow;
    o.step.push_back(std::int64_t(i + 1) * kEvery);
    o.y_star.push_back(y);
    o.d_star.push_back(s.d_star(y));
    for (int b = 0; b < 2; ++b) {
      auto& bs = o.bodies[b];
      bs.theta.push_back(s.theta(b, y));
      bs.phi.push_back(s.phi(b, y));
      bs.z_star.push_back(s.z(b, y));
      bs.x_star.push_back(s.x(b, y));
      bs.omega_ratio.push_back(0);
      bs.fh_star.push_back(0);
      bs.fl_star.push_back(0);
    }
  }
  std::vector<io::ContactEpisode> episodes;
  for (const auto& [y0, y1] : s.contacts)
    episodes.push_back({0, 1, step_at(y0), step_at(y1), -1e-3, 0.5, true});
  const auto f = analysis::compute_features(o, episodes, s.logged, 1.0);
  if (out) *out = f;
  return analysis::classify(f);
}

// Broadband swing: seven incommensurate lines of equal weight (a chaotic signal's spectrum).
double broadband(double y, double amplitude, double phase = 0) {
  const double f[] = {0.09, 0.15, 0.23, 0.31, 0.43, 0.57, 0.71};  // cycles per d_eq
  double v = 0;
  for (int k = 0; k < 7; ++k) v += std::sin(2 * kPi * f[k] * y + 1.7 * k + phase);
  return amplitude * v / std::sqrt(3.5);
}

// The two disks separate after a contact (or never met): D* grows.
double separating(double y) {
  return 1.2 + 0.03 * y;
}

// The line angle (-90, 90] of an axis turned by psi degrees from the vertical in the y-z plane.
double line_angle(double psi) {
  double t = std::fmod(psi, 180.0);
  if (t > 90) t -= 180;
  if (t <= -90) t += 180;
  return t;
}

void expect_pattern(const analysis::Classification& c, int pattern, const char* regime) {
  EXPECT_EQ(c.pattern.number(), pattern)
      << c.reason << " | dynamics " << c.dynamics.value << " (" << c.dynamics.why << "), motion "
      << c.motion.value << " (" << c.motion.why << "), contact " << c.contact.value << " ("
      << c.contact.why << "), orientation " << c.orientation.value;
  EXPECT_EQ(text_of(c.contact_regime), regime) << c.contact.why;
  EXPECT_GE(c.pattern_confidence, 0.5);
  EXPECT_LE(c.pattern_confidence, 1.0);
  EXPECT_TRUE(c.reason.empty()) << c.reason;
}

Synthetic steady_enduring() {
  Synthetic s;
  s.theta = [](int b, double y) { return (b == 0 ? 25.0 : 4.0) + 0.1 * std::sin(y); };
  s.contacts = {{8.0, 99.75}};
  return s;
}

Synthetic periodic_multiple(bool three_d) {
  Synthetic s;
  s.theta = [](int b, double y) { return 25 * std::sin(2 * kPi * y / 8 + b * kPi / 2); };
  s.z = [](int b, double y) { return 0.3 * std::sin(2 * kPi * y / 8 + b * kPi / 2); };
  if (three_d) {
    s.phi = [](int b, double y) { return 20 * std::cos(2 * kPi * y / 8 + b * kPi / 2); };
    s.x = [](int b, double y) { return 0.4 * std::cos(2 * kPi * y / 8 + b * kPi / 2); };
  }
  s.d_star = [](double y) { return 1.0 + 0.1 * std::sin(2 * kPi * y / 8); };
  for (double y = 10; y < 99; y += 8) s.contacts.push_back({y, y + 0.5});
  return s;
}

Synthetic single_then_steady(double theta_trailing, double theta_leading) {
  Synthetic s;
  s.theta = [=](int b, double) { return b == 0 ? theta_trailing : theta_leading; };
  s.d_star = separating;
  s.contacts = {{5.0, 6.5}};
  return s;
}

Synthetic chaotic(bool contact, double mean_tilt) {
  Synthetic s;
  s.theta = [=](int b, double y) { return mean_tilt + broadband(y, mean_tilt > 45 ? 6 : 12, b); };
  s.phi = [](int b, double y) { return broadband(y, 10, 2.0 + b); };
  s.x = [](int b, double y) { return 0.05 * broadband(y, 10, 4.0 + b); };
  s.z = [](int b, double y) { return 0.05 * broadband(y, 10, 5.0 + b); };
  s.d_star = separating;
  if (contact) s.contacts = {{3.0, 4.0}};
  return s;
}

}  // namespace

TEST(Signal, AmplitudeDetrendAndSpectralPeakOfKnownSignals) {
  std::vector<double> line, sine, mixed;
  for (int i = 0; i < 200; ++i) {
    line.push_back(3 + 0.5 * i);
    sine.push_back(2.0 * std::sin(2 * kPi * 10 * i / 200.0) + 0.01 * i);
    mixed.push_back(broadband(i * 0.25, 1.0));
  }
  for (double r : analysis::detrend(line)) EXPECT_NEAR(r, 0, 1e-9);
  EXPECT_NEAR(analysis::amplitude(analysis::detrend(sine)), 2.0, 0.02);
  const auto p = analysis::dominant_peak(analysis::detrend(sine));
  EXPECT_EQ(p.cycles, 10);
  EXPECT_GT(p.fraction, 0.95);
  EXPECT_LT(analysis::dominant_peak(analysis::detrend(mixed)).fraction, 0.4);
  EXPECT_LT(analysis::amplitude_change(sine), 0.05);
  std::vector<double> growing;
  for (int i = 0; i < 200; ++i) growing.push_back((1 + i / 20.0) * std::sin(2 * kPi * i / 20.0));
  EXPECT_GT(analysis::amplitude_change(growing), 0.5);
}

TEST(Classifier, Pattern1SteadyWithEnduringContact) {
  expect_pattern(classify(steady_enduring()), 1, "enduring");
}

TEST(Classifier, Pattern2PlanarPeriodicSwingingWithIntermittentContacts) {
  expect_pattern(classify(periodic_multiple(false)), 2, "multiple");
}

TEST(Classifier, Pattern3ThreeDimensionalOscillationWithIntermittentContacts) {
  expect_pattern(classify(periodic_multiple(true)), 3, "multiple");
}

TEST(Classifier, Pattern4SingleCollisionThenSteadyAxesVertical) {
  expect_pattern(classify(single_then_steady(3, 2)), 4, "single");
}

TEST(Classifier, Pattern5SingleCollisionThenChaoticAxesNearlyVertical) {
  expect_pattern(classify(chaotic(true, 10)), 5, "single");
}

TEST(Classifier, Pattern6NoContactChaoticAxesNearlyVertical) {
  expect_pattern(classify(chaotic(false, 10)), 6, "none");
}

TEST(Classifier, Pattern7SingleCollisionThenSteadyAxesHorizontal) {
  expect_pattern(classify(single_then_steady(85, 88)), 7, "single");
}

TEST(Classifier, Pattern8SingleCollisionThenSteadyNoPreferredAlignment) {
  expect_pattern(classify(single_then_steady(5, 85)), 8, "single");
}

TEST(Classifier, Pattern9NoContactChaoticAxesNearlyHorizontal) {
  expect_pattern(classify(chaotic(false, 78)), 9, "none");
}

TEST(Classifier, Pattern10TumblingWithoutContact) {
  Synthetic s = chaotic(false, 10);
  s.theta = [](int b, double y) { return line_angle(36 * y + 40 * b); };  // a turn per 10 d_eq
  expect_pattern(classify(s), 10, "none");
  // In one plane the count is exact: 199 row intervals of the window at 9 degrees each.
  s.phi = [](int, double) { return 0.0; };
  analysis::Features f;
  classify(s, &f);
  EXPECT_NEAR(f.bodies[0].net_turns, 199 * 9 / 360.0, 1e-9);
}

TEST(Classifier, AnOscillationHasNoNetTurns) {
  analysis::Features f;
  classify(periodic_multiple(false), &f);
  EXPECT_LT(f.bodies[0].net_turns, 50 / 360.0);  // at most the swing's span of 50 degrees
  EXPECT_EQ(f.bodies[0].cycles, 6);              // 50 d_eq of window over 8 d_eq a cycle
  EXPECT_NEAR(f.bodies[0].theta_amplitude, 25, 1.0);
}

TEST(Classifier, BouncesWithinOneCollisionCountAsOneContact) {
  Synthetic s = single_then_steady(3, 2);
  s.contacts = {{5.0, 5.5}, {5.75, 6.0}, {6.25, 7.0}};  // rebounds closer than merge_fall
  analysis::Features f;
  const auto c = classify(s, &f);
  EXPECT_EQ(f.contact.raw_episodes, 3);
  ASSERT_EQ(f.contact.contacts.size(), 1u);
  EXPECT_EQ(f.contact.contacts[0].raw, 3);
  expect_pattern(c, 4, "single");
}

TEST(Classifier, ALateSecondContactMakesTheContactsMultiple) {
  Synthetic s = single_then_steady(3, 2);
  s.contacts.push_back({85.0, 85.5});
  const auto c = classify(s);
  EXPECT_EQ(text_of(c.contact_regime), "multiple") << c.contact.why;
  // Steady with multiple contacts is no row of Table C1: the nearest row overturns the
  // contact decision (1 and 4 both do, at equal cost: the lower number), below 0.5.
  EXPECT_EQ(c.pattern.number(), 1);
  EXPECT_EQ(c.disagreeing, std::vector<std::string>{"contact"});
  EXPECT_LT(c.pattern_confidence, 0.5);
  EXPECT_GT(c.pattern_confidence, 0);
  EXPECT_TRUE(c.settled);  // every decision made: exact or not, the run need not go on
  EXPECT_NE(c.reason.find("no row of Table C1"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("nearest is pattern 1"), std::string::npos) << c.reason;
}

TEST(Classifier, TheNearestRowOverturnsTheDecisionTheRunIsLeastSureOf) {
  // Periodic planar swinging without contact (the default campaign's case): rows 2
  // (multiple contacts) and 6 (chaotic 3d) are nearest by count; row 2 overturns one firm
  // contact decision, row 6 two; the contact decision is the one to give up.
  Synthetic s = periodic_multiple(false);
  s.contacts.clear();
  s.d_star = [](double y) { return 2.0 + 0.1 * std::sin(2 * kPi * y / 8); };
  const auto c = classify(s);
  ASSERT_EQ(c.dynamics.value, "periodic");
  ASSERT_EQ(c.contact.value, "none");
  EXPECT_EQ(c.pattern.number(), 2);
  EXPECT_EQ(c.disagreeing, std::vector<std::string>{"contact"});
  EXPECT_EQ(text_of(c.contact_regime), "none");  // the contact regime still stands on its own
  // Overturning a firm decision (confidence 1) leaves the least confidence there is.
  EXPECT_NEAR(c.pattern_confidence, 0.05, 1e-12);
}

TEST(Classifier, AnEdgewiseDisksTurnAboutTheVerticalIsNeitherASwingNorThreeDimensional) {
  // The trailing disk falls edgewise (axis horizontal) and slowly turns about the vertical by
  // 40 degrees: neutral for a disk. The pair stays steady and planar.
  Synthetic s = single_then_steady(85, 3);
  s.phi = [](int b, double y) { return b == 0 ? 40 * (y / 100) : 0.0; };
  analysis::Features f;
  const auto c = classify(s, &f);
  EXPECT_TRUE(f.bodies[0].phi_is_yaw);
  EXPECT_FALSE(f.bodies[1].phi_is_yaw);
  EXPECT_EQ(c.dynamics.value, "steady") << c.dynamics.why;
  EXPECT_EQ(c.motion.value, "planar") << c.motion.why;
  // The why line says the 40 deg of phi the plot shows were left out, and why: "|phi| up to
  // 0.0 deg" alone read as a contradiction of the plot beside it (issue 40).
  EXPECT_NE(c.motion.why.find("phi of the " + f.bodies[0].name + " disk not counted"),
            std::string::npos)
      << c.motion.why;
  EXPECT_EQ(c.motion.why.find("phi of the " + f.bodies[1].name + " disk not counted"),
            std::string::npos)
      << c.motion.why;
  expect_pattern(c, 8, "single");
  // The same turn of a disk whose axis is near vertical tilts it: not steady then.
  s.phi = [](int b, double y) { return b == 1 ? 40 * (y / 100) : 0.0; };
  EXPECT_NE(classify(s).dynamics.value, "steady");
}

TEST(Classifier, ADiskWobblingAboutTheHorizontalIsNotASwingOf180Degrees) {
  // The trailing disk falls edgewise, its axis in the y-z plane wobbling by 1 deg about the
  // horizontal: the rows' theta (in (-90, 90]) jumps between about +89 and -89 at every pass.
  // The classifier judges the swing on the sign-continuous axis, as the plots draw it: a wobble
  // of 1 deg, steady; version 1 read the jumps as a settled swing of ~180 deg.
  Synthetic s = single_then_steady(85, 3);
  s.theta = [](int b, double y) {
    if (b != 0) return 3.0;
    const double t = 90 + 1.0 * std::sin(2 * kPi * y / 8);
    return t > 90 ? t - 180 : t;
  };
  analysis::Features f;
  const auto c = classify(s, &f);
  EXPECT_LT(f.bodies[0].theta_amplitude, 3.0);
  EXPECT_LT(f.bodies[0].angle_drift, 3.0);
  EXPECT_EQ(c.dynamics.value, "steady") << c.dynamics.why;
}

// A provisional decision: a best guess below 0.5, the run not settled, the reason kept.
void expect_provisional(const analysis::Classification& c, const analysis::Decision& d,
                        const char* value, const char* why) {
  EXPECT_EQ(d.value, value) << d.why;
  EXPECT_TRUE(d.provisional);
  EXPECT_GT(d.confidence, 0);
  EXPECT_LT(d.confidence, 0.5);
  EXPECT_NE(d.why.find(why), std::string::npos) << d.why;
  EXPECT_NE(d.why.find("run longer"), std::string::npos) << d.why;
  EXPECT_FALSE(c.settled);
  EXPECT_GT(c.pattern.number(), 0);  // labelled all the same, with the nearest row
  EXPECT_LT(c.pattern_confidence, 0.5);
  EXPECT_NE(c.reason.find(why), std::string::npos) << c.reason;
}

TEST(Classifier, ASlowDriftThatIsNotPeriodicIsLabelledProvisionally) {
  Synthetic s = single_then_steady(3, 2);
  s.theta = [](int, double y) { return 5 + 20 * (y / 100) * (y / 100); };
  const auto c = classify(s);
  // The settled amplitude is small; the drift is what keeps it from steady.
  expect_provisional(c, c.dynamics, "steady", "slow drift");
  EXPECT_EQ(c.pattern.number(), 4);
  EXPECT_EQ(text_of(c.contact_regime), "single");  // the contact regime still stands on its own
}

TEST(Classifier, ASteadyObliqueDriftIsSteady) {
  // A constant lateral velocity (a straight, inclined path) is a steady fall, not a swing.
  Synthetic s = single_then_steady(3, 2);
  s.z = [](int, double y) { return 0.1 * y; };
  EXPECT_EQ(classify(s).dynamics.value, "steady");
}

TEST(Classifier, APeriodicSwingThatHasNotSettledIsLabelledProvisionally) {
  Synthetic s = periodic_multiple(false);
  s.theta = [](int b, double y) {
    return 2 * std::exp(y / 40) * std::sin(2 * kPi * y / 8 + b * kPi / 2);  // still growing
  };
  const auto c = classify(s);
  expect_provisional(c, c.dynamics, "periodic", "not settled");
  EXPECT_EQ(c.pattern.number(), 2);
  // Nearer the limit, nearer 0.5: a swing growing less between the halves.
  Synthetic slower = s;
  slower.theta = [](int b, double y) {
    return 2 * std::exp(y / 60) * std::sin(2 * kPi * y / 8 + b * kPi / 2);
  };
  const auto d = classify(slower);
  ASSERT_TRUE(d.dynamics.provisional) << d.dynamics.why;
  EXPECT_GT(d.dynamics.confidence, c.dynamics.confidence);
}

TEST(Classifier, ADecayingSwingThatHasDiedOutIsSteady) {
  Synthetic s = steady_enduring();
  s.theta = [](int b, double y) { return 10 + 30 * std::exp(-y / 8) * std::sin(y + b); };
  expect_pattern(classify(s), 1, "enduring");
}

TEST(Classifier, ARunTooShortToTellIsNotLabelled) {
  Synthetic s = steady_enduring();
  s.rows = 60;  // 15 d_eq in all, 7.5 after the transient
  s.contacts = {{2.0, 14.75}};
  const auto c = classify(s);
  EXPECT_EQ(c.pattern.number(), 0);
  EXPECT_NE(c.reason.find("too short"), std::string::npos) << c.reason;
  Synthetic tiny = steady_enduring();
  tiny.rows = 1;
  tiny.contacts.clear();
  const auto t = classify(tiny);
  EXPECT_EQ(t.pattern.number(), 0);
  EXPECT_EQ(text_of(t.contact_regime), "unclassified");
  EXPECT_FALSE(t.settled);
  EXPECT_FALSE(c.settled);
}

TEST(Classifier, DisksStillClosingInAreContactFreeOnlyProvisionally) {
  Synthetic s = chaotic(false, 10);
  s.d_star = [](double y) { return 4.0 - 0.025 * y; };  // 1.5 at the end and closing
  const auto c = classify(s);
  expect_provisional(c, c.contact, "none", "close in");
  EXPECT_LT(c.contact_confidence, 0.5);
  EXPECT_EQ(c.pattern.number(), 6);
}

TEST(Classifier, AContactThatBeganLateAndLastsIsEnduringOnlyProvisionally) {
  Synthetic s = steady_enduring();
  s.contacts = {{70.0, 99.75}};  // 30 d_eq: more than late_contact_fall, 60 % of the window
  const auto c = classify(s);
  expect_provisional(c, c.contact, "enduring", "lasts to the end");
  EXPECT_NEAR(c.contact.confidence, 0.45 * 0.6 / 0.8, 0.02);  // 60 % of the 80 % it needs
  EXPECT_EQ(c.pattern.number(), 1);
  // After earlier contacts, a lasting one is more likely one more of them.
  s.contacts = {{20.0, 21.0}, {70.0, 99.75}};
  const auto m = classify(s);
  expect_provisional(m, m.contact, "multiple", "lasts to the end");
}

TEST(Classifier, AShortContactAtTheEndAfterSeveralIsIntermittent) {
  Synthetic s = periodic_multiple(false);
  s.contacts.push_back({99.5, 99.75});
  EXPECT_EQ(text_of(classify(s).contact_regime), "multiple");
}

TEST(Classifier, EpisodesSampledAtOutputRowsSayCanMissContactsAndCapTheConfidence) {
  Synthetic s = steady_enduring();
  const auto logged = classify(s);
  s.logged = false;
  const auto c = classify(s);
  EXPECT_EQ(text_of(c.contact_regime), "enduring");
  EXPECT_LE(c.contact_confidence, 0.75);
  EXPECT_LT(c.contact_confidence, logged.contact_confidence);
  EXPECT_NE(c.contact.why.find("may be missed"), std::string::npos) << c.contact.why;
}

TEST(Classifier, ConfidenceFallsTowardsAThreshold) {
  const analysis::Thresholds t;
  Synthetic far = single_then_steady(3, 2), near = far;
  near.theta = [&](int b, double y) {
    return 3.0 + (b == 0 ? 0.9 * t.steady_angle * std::sin(2 * kPi * y / 8) : 0.0);
  };
  const auto a = classify(far), b = classify(near);
  ASSERT_EQ(a.dynamics.value, "steady");
  ASSERT_EQ(b.dynamics.value, "steady");
  EXPECT_GT(a.dynamics.confidence, b.dynamics.confidence);
  EXPECT_LT(b.dynamics.confidence, 0.6);
}

TEST(Classifier, TheLabelsAndReasonsReachTheJson) {
  const auto j = analysis::to_json(classify(periodic_multiple(false)));
  EXPECT_EQ(j["pattern"], 2);
  EXPECT_EQ(j["contact_regime"], "multiple");
  EXPECT_EQ(j["decisions"]["dynamics"]["value"], "periodic");
  EXPECT_EQ(j["decisions"]["dynamics"]["provisional"], false);
  EXPECT_EQ(j["settled"], true);
  EXPECT_TRUE(j["nearest_row_disagrees_with"].empty());
  Synthetic short_run;
  short_run.rows = 10;
  const auto u = analysis::to_json(classify(short_run));
  EXPECT_EQ(u["pattern"], "unclassified");
  EXPECT_FALSE(u["reason"].get<std::string>().empty());
  EXPECT_EQ(analysis::pattern_description(10), "Tumbling without disk-disk contact");
}
