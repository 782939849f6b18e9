// The growth-rate fit of issue 35 on synthetic signals whose rate is known: a pure exponential,
// one that saturates, one that swings while it grows, a decay, and the cases with no fit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/growth_rate.hpp"

using settler::analysis::fit_growth;
using settler::analysis::GrowthOptions;

namespace {

struct Signal {
  std::vector<double> fall, value;
};

template <class F>
Signal sampled(F f, double to = 60, double every = 0.25) {
  Signal s;
  for (double y = 0; y <= to; y += every) s.fall.push_back(y), s.value.push_back(f(y));
  return s;
}

}  // namespace

TEST(GrowthRate, APureExponentialGivesItsRateOverTheWindowOfGrowth) {
  const auto s = sampled([](double y) { return 1e-6 * std::exp(0.25 * y); });
  const auto f = fit_growth(s.fall, s.value, GrowthOptions{});
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_TRUE(f.growing);
  EXPECT_NEAR(f.sigma, 0.25, 1e-9);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  // Opens at 10x the level at 5 d_eq (fall 5 + ln 10 / 0.25 = 14.2), closes below 0.1.
  EXPECT_NEAR(f.from, 5 + std::log(10.0) / 0.25, 0.25);
  EXPECT_NEAR(f.to, std::log(0.1 / 1e-6) / 0.25, 0.25);
  EXPECT_LT(f.amplitude_to, 0.1);
}

TEST(GrowthRate, SaturationPastTheCeilingDoesNotBendTheFit) {
  // Grows at 0.2 per d_eq, saturates at one cell (logistic).
  const auto s = sampled([](double y) {
    const double e = 1e-5 * std::exp(0.2 * y);
    return e / (1 + e);
  });
  const auto f = fit_growth(s.fall, s.value, GrowthOptions{});
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.sigma, 0.2, 0.01);
  EXPECT_GT(f.r2, 0.999);
}

TEST(GrowthRate, AGrowingSwingIsFittedByItsEnvelope) {
  // |A sin| with a period of 6 d_eq: the envelope grows at 0.3, the signal passes through zero.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.02);
  const auto s = sampled([&](double y) {
    return std::abs(1e-7 * std::exp(0.3 * y) * std::sin(2 * M_PI * y / 6)) * (1 + noise(rng));
  });
  GrowthOptions o;
  o.envelope = 6;
  const auto f = fit_growth(s.fall, s.value, o);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_TRUE(f.growing);
  EXPECT_NEAR(f.sigma, 0.3, 0.03);
  // The raw signal (no envelope) fits far worse.
  o.envelope = 0;
  const auto raw = fit_growth(s.fall, s.value, o);
  ASSERT_TRUE(raw.ok);
  EXPECT_LT(raw.r2, f.r2);
}

TEST(GrowthRate, ADecayGivesANegativeRateOverTheFixedWindow) {
  const auto s = sampled([](double y) { return 0.05 * std::exp(-0.1 * y); });
  const auto f = fit_growth(s.fall, s.value, GrowthOptions{});
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_FALSE(f.growing);
  // The trailing envelope holds the start of a decay for its width: the rate is a little low.
  EXPECT_NEAR(f.sigma, -0.1, 0.005);
  EXPECT_NEAR(f.from, 5, 0.25);
  EXPECT_NEAR(f.to, 60, 0.25);
}

TEST(GrowthRate, NoFitIsClaimedWithoutTheRowsForOne) {
  // The run ends inside the transient.
  auto s = sampled([](double y) { return 1e-3 * y; }, 4);
  auto f = fit_growth(s.fall, s.value, GrowthOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("transient"), std::string::npos) << f.reason;
  // An exactly symmetric run: nothing out of the plane to fit.
  s = sampled([](double) { return 0.0; });
  f = fit_growth(s.fall, s.value, GrowthOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("zero"), std::string::npos) << f.reason;
  // Past the ceiling already when the window would open.
  s = sampled([](double) { return 0.5; });
  f = fit_growth(s.fall, s.value, GrowthOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("ceiling"), std::string::npos) << f.reason;
  // Lengths that differ are a caller's error.
  s.value.pop_back();
  EXPECT_THROW(fit_growth(s.fall, s.value, GrowthOptions{}), std::invalid_argument);
}
