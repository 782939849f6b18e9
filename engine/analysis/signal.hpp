// Statistics of one sampled signal that the classifier's features are made of: a straight-line
// trend and what is left around it, its amplitude, and where its power sits in frequency.
// Samples are taken as evenly spaced (trajectory rows are every output.trajectory_every steps).
#pragma once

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

}  // namespace settler::analysis
