// The mean over whole cycles (analysis/signal.hpp): a window that ends part-way through a cycle
// biases the plain mean of an oscillation; the whole-cycle mean removes that bias, is not split
// by ripples, and falls back to the plain mean with block errors when nothing oscillates.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/signal.hpp"

using settler::analysis::whole_cycle_mean;

namespace {

// 1 + a sin(2 pi i / period + phase), n samples.
std::vector<double> sine(std::size_t n, double period, double a, double phase) {
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i)
    y[i] = 1 + a * std::sin(2 * std::numbers::pi * double(i) / period + phase);
  return y;
}

double plain_mean(const std::vector<double>& y) {
  double s = 0;
  for (double v : y) s += v;
  return s / double(y.size());
}

}  // namespace

TEST(WholeCycleMean, RemovesThePartCycleBiasOfAWindow) {
  // 5.4 cycles starting at a trough: the last 0.4 cycle puts the plain mean 1.7e-3 low.
  const auto y = sine(5400, 1000, 0.1, -std::numbers::pi / 2);
  const auto r = whole_cycle_mean(y);
  EXPECT_EQ(r.cycles, 5);  // upward crossings a quarter cycle in and every cycle after
  EXPECT_NEAR(r.period, 1000, 1);
  EXPECT_GT(std::abs(plain_mean(y) - 1), 1e-3);
  EXPECT_LT(std::abs(r.mean - 1), 1e-5);
  EXPECT_LT(r.sem, 1e-5);  // identical cycles
  ASSERT_EQ(r.cycle_means.size(), 5u);
  EXPECT_EQ(r.end - r.begin, 5000u);
}

TEST(WholeCycleMean, RipplesDoNotSplitACycle) {
  auto y = sine(5400, 1000, 0.1, 0.3);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] += 0.01 * std::sin(2 * std::numbers::pi * i / 7.0);
  EXPECT_EQ(whole_cycle_mean(y).cycles, 4);
  EXPECT_GT(whole_cycle_mean(y, 0.0).cycles, 10);  // with no hysteresis the ripple counts
  EXPECT_LT(std::abs(whole_cycle_mean(y).mean - 1), 5e-4);
}

TEST(WholeCycleMean, TheErrorIsThatOfTheCyclesMeans) {
  // Cycles whose means differ: the error is their standard error, not zero.
  std::vector<double> y;
  std::mt19937 rng(3);
  std::normal_distribution<double> offset(0, 0.01);
  for (int c = 0; c < 9; ++c) {
    const double o = offset(rng);
    for (int i = 0; i < 500; ++i)
      y.push_back(1 + o + 0.1 * std::sin(2 * std::numbers::pi * i / 500.0));
  }
  const auto r = whole_cycle_mean(y);
  ASSERT_GE(r.cycles, 7);
  double m = 0, ss = 0;
  for (double v : r.cycle_means) m += v;
  m /= r.cycle_means.size();
  for (double v : r.cycle_means) ss += (v - m) * (v - m);
  const double expected = std::sqrt(ss / (r.cycle_means.size() - 1) / r.cycle_means.size());
  EXPECT_NEAR(r.sem, expected, 1e-12);
  EXPECT_GT(r.sem, 1e-3);
}

TEST(WholeCycleMean, ASteadySignalIsAveragedWholeWithBlockErrors) {
  std::vector<double> y(4000);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = 2 + 1e-4 * double(i) / y.size();  // a slow trend
  const auto r = whole_cycle_mean(y);
  EXPECT_EQ(r.cycles, 0);
  EXPECT_DOUBLE_EQ(r.mean, plain_mean(y));
  EXPECT_EQ(r.begin, 0u);
  EXPECT_EQ(r.end, y.size());
  EXPECT_GT(r.sem, 0);  // the four blocks' means differ by the trend
  EXPECT_LT(r.sem, 1e-4);
  EXPECT_EQ(whole_cycle_mean({}).cycles, 0);
}
