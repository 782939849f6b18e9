// Statistics of one sampled signal that the classifier's features are made of: a straight-line
// trend and what is left around it, its amplitude, and where its power sits in frequency.
// Samples are taken as evenly spaced (trajectory rows are every output.trajectory_every steps).
#pragma once

#include <cstddef>
#include <vector>

namespace settler::analysis {

// y minus its least-squares straight line over the sample index.
std::vector<double> detrend(const std::vector<double>& y);

// sqrt(2) x the standard deviation: the amplitude of a sinusoid, a robust size for others.
double amplitude(const std::vector<double>& residual);

struct SpectralPeak {
  int cycles = 0;       // frequency of the strongest line, in cycles over the whole signal
  double fraction = 0;  // share of the (non-constant) power within +-2 bins of that line
};

// The strongest line of the Hann-windowed spectrum of a detrended signal. A pure sinusoid with
// a few cycles or more gives fraction ~1; broadband (chaotic) signals give well under 0.5.
SpectralPeak dominant_peak(const std::vector<double>& residual);

// Relative change of the detrended amplitude from the first to the second half of y:
// |A2 - A1| / max(A1, A2), 0 for a settled oscillation, near 1 for one still growing or decaying.
double amplitude_change(const std::vector<double>& y);

// The amplitude of the detrended second half of y (the part of a window that is most settled).
double settled_amplitude(const std::vector<double>& y);

// The mean of an oscillating signal over whole cycles, and its error. A window's plain mean is
// off by up to amplitude / (pi x cycles) when the window ends part-way through a cycle; the
// mean from the first upward crossing of the plain mean to the last is not. A crossing counts
// once the signal has been below mean - hysteresis x its standard deviation since the last one,
// so ripples do not split a cycle.
struct CycleMean {
  double mean = 0;        // over whole cycles, or the whole window when cycles < 1
  double sem = 0;         // standard error: of the cycles' means, or of four blocks' if < 2
  int cycles = 0;         // whole cycles averaged (0: no oscillation found)
  double period = 0;      // mean cycle length in samples (0 when cycles = 0)
  std::size_t begin = 0;  // the samples averaged: [begin, end)
  std::size_t end = 0;
  std::vector<double> cycle_means;  // each whole cycle's mean, in order
};
CycleMean whole_cycle_mean(const std::vector<double>& y, double hysteresis = 0.3);

}  // namespace settler::analysis
