// Signal statistics for the classifier (see signal.hpp).
#include "analysis/signal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace settler::analysis {

std::vector<double> detrend(const std::vector<double>& y) {
  const std::size_t n = y.size();
  if (n < 2) return std::vector<double>(n, 0.0);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = double(i);
    sx += x, sy += y[i], sxx += x * x, sxy += x * y[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double offset = (sy - slope * sx) / double(n);
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = y[i] - (offset + slope * double(i));
  return r;
}

double amplitude(const std::vector<double>& r) {
  if (r.empty()) return 0;
  double mean = 0, var = 0;
  for (double v : r) mean += v;
  mean /= double(r.size());
  for (double v : r) var += (v - mean) * (v - mean);
  return std::sqrt(2 * var / double(r.size()));
}

SpectralPeak dominant_peak(const std::vector<double>& r) {
  const std::size_t n = r.size();
  SpectralPeak p;
  if (n < 8) return p;
  // Direct DFT: windows hold a few hundred rows, so O(n^2) costs well under a millisecond.
  std::vector<double> w(n), power(n / 2 + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = r[i] * 0.5 * (1 - std::cos(2 * std::numbers::pi * double(i) / double(n - 1)));
  for (std::size_t k = 1; k <= n / 2; ++k) {
    double re = 0, im = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * double(k * i % n) / double(n);
      re += w[i] * std::cos(a), im -= w[i] * std::sin(a);
    }
    power[k] = re * re + im * im;
  }
  double total = 0;
  std::size_t best = 1;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    total += power[k];
    if (power[k] > power[best]) best = k;
  }
  if (!(total > 0)) return p;
  double near = 0;
  for (std::size_t k = best > 2 ? best - 2 : 1; k <= std::min(n / 2, best + 2); ++k)
    near += power[k];
  p.cycles = int(best);
  p.fraction = near / total;
  return p;
}

double amplitude_change(const std::vector<double>& y) {
  const std::size_t h = y.size() / 2;
  if (h < 4) return 0;
  const double a1 = amplitude(detrend({y.begin(), y.begin() + h}));
  const double a2 = amplitude(detrend({y.begin() + h, y.end()}));
  const double m = std::max(a1, a2);
  return m > 0 ? std::abs(a2 - a1) / m : 0.0;
}

double settled_amplitude(const std::vector<double>& y) {
  const std::size_t h = y.size() / 2;
  return amplitude(detrend({y.begin() + h, y.end()}));
}

namespace {
double mean_of(const std::vector<double>& y, std::size_t b, std::size_t e) {
  double s = 0;
  for (std::size_t i = b; i < e; ++i) s += y[i];
  return e > b ? s / double(e - b) : 0.0;
}
// Standard error of the mean of a set of (roughly independent) values.
double standard_error(const std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n < 2) return 0;
  const double m = mean_of(v, 0, n);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / double(n - 1) / double(n));
}
}  // namespace

CycleMean whole_cycle_mean(const std::vector<double>& y, double hysteresis) {
  CycleMean r;
  const std::size_t n = y.size();
  r.end = n;
  if (n == 0) return r;
  const double m = mean_of(y, 0, n);
  double ss = 0;
  for (double v : y) ss += (v - m) * (v - m);
  const double sd = std::sqrt(ss / double(n));
  std::vector<std::size_t> up;  // sample indices of the upward crossings
  bool low = false;
  for (std::size_t i = 1; i < n && sd > 0; ++i) {
    if (y[i] < m - hysteresis * sd) low = true;
    if (low && y[i - 1] < m && y[i] >= m) {
      up.push_back(i);
      low = false;
    }
  }
  if (up.size() >= 2) {
    r.begin = up.front();
    r.end = up.back();
    r.cycles = int(up.size()) - 1;
    r.period = double(r.end - r.begin) / r.cycles;
    r.mean = mean_of(y, r.begin, r.end);
    for (std::size_t k = 0; k + 1 < up.size(); ++k)
      r.cycle_means.push_back(mean_of(y, up[k], up[k + 1]));
  } else {
    r.mean = m;
  }
  if (r.cycles >= 2) {
    r.sem = standard_error(r.cycle_means);
  } else {
    std::vector<double> blocks;
    for (int b = 0; b < 4; ++b) blocks.push_back(mean_of(y, n * b / 4, n * (b + 1) / 4));
    r.sem = standard_error(blocks);
  }
  return r;
}

}  // namespace settler::analysis
