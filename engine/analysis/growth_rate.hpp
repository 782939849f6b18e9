// The growth rate of a run's out-of-plane motion (issue 35): released in a plane with a small
// seed out of it (a tilt or an x offset), does the motion leave the plane, and how fast?
//
// A signal (the bodies' largest distance from the release plane, in cells, or their largest
// |yaw|, in degrees) is first made an amplitude A: its largest value over the last `envelope`
// d_eq of fall (so an oscillation, a swinging or a zigzag, counts by its envelope; a monotonic
// growth is unchanged; a decay lags, which flattens its fitted rate by a few per cent). A is fitted
// as A0 exp(sigma Y*) against the fall Y* in d_eq, by least squares on ln A, over a window chosen
// from A itself:
//   - after the release transient (Y* >= transient), from where A first reaches start_factor
//     times its value at the transient's end, to where it first reaches the ceiling (0.1 cells,
//     2 degrees: still linear) or the run ends: a growing signal;
//   - where A never reaches start_factor times that value: from the transient's end to the run's
//     end (or the ceiling), so a decaying or neutral signal gives sigma <= 0.
// sigma > 0 is an instability, 1 / sigma the fall over which it grows by e.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/observables.hpp"

namespace settler::analysis {

struct GrowthOptions {
  double transient = 5;      // d_eq of fall before a window may open
  double envelope = 10;      // d_eq: the amplitude is the signal's maximum over this much fall
  double start_factor = 10;  // growth over the transient's end level that opens the window
  double ceiling = 0.1;      // signal level that closes it (signal units)
  int min_rows = 5;          // fewer rows in the window: no fit
};

struct GrowthFit {
  bool ok = false;
  std::string reason;       // why there is no fit, when !ok
  bool growing = false;     // the window opened on growth (else the fixed window)
  double sigma = 0;         // per d_eq of fall
  double r2 = 0;            // of the fit of ln A (1: a pure exponential)
  double from = 0, to = 0;  // the window, in d_eq of fall
  double amplitude_from = 0, amplitude_to = 0;  // A at the window's ends
  double reference = 0;                         // A at the transient's end
  int rows = 0;
};

// fall (d_eq, increasing) and signal (>= 0) of equal length.
GrowthFit fit_growth(const std::vector<double>& fall, const std::vector<double>& amplitude,
                     const GrowthOptions& o);

// Both signals of a run: the largest |x - plane_x| over its bodies (cells; ceiling o.ceiling)
// and the largest |yaw| (degrees; ceiling yaw_ceiling). Bodies without an axis (spheres) have
// no yaw: pass has_axis false.
struct OutOfPlaneGrowth {
  GrowthFit offset, yaw;
  std::vector<double> fall, offset_cells, yaw_degrees;  // the signals fitted
};
OutOfPlaneGrowth out_of_plane_growth(const Observables& obs, double plane_x, bool has_axis,
                                     const GrowthOptions& o, double yaw_ceiling = 2);

nlohmann::json to_json(const GrowthFit& f);

}  // namespace settler::analysis
