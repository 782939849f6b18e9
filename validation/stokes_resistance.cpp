// Brenner's series (see stokes_resistance.hpp), summed until the terms no longer matter. The
// terms fall off like n^2 exp(-2 n alpha), alpha = acosh(h/a) ~ sqrt(2 gap/a), so a gap of
// 1e-4 a needs some 10^3 terms; hyperbolic functions of large arguments are taken in ratio
// form to stay finite.
#include "stokes_resistance.hpp"

#include <cmath>
#include <stdexcept>

namespace settler::validation {

namespace {

enum class Plane { rigid, free };

double lambda(Plane plane, double h_over_a) {
  if (!(h_over_a > 1)) throw std::invalid_argument("brenner: needs h/a > 1");
  const long double alpha = std::acosh(static_cast<long double>(h_over_a));
  const long double s1 = std::sinh(alpha), s2 = std::sinh(2 * alpha);
  long double sum = 0;
  for (int n = 1; n < 2000000; ++n) {
    const long double k = 2 * n + 1, x = k * alpha;
    const long double weight = (long double)n * (n + 1) / ((2.0L * n - 1) * (2.0L * n + 3));
    long double ratio;
    if (x < 40) {
      const long double sh = std::sinh(x), shh = std::sinh(x / 2), chh = std::cosh(x / 2);
      ratio = plane == Plane::rigid ? (2 * sh + k * s2) / (4 * shh * shh - k * k * s1 * s1)
                                    : (4 * chh * chh + k * k * s1 * s1) / (2 * sh - k * s2);
    } else {
      // sinh x ~ cosh x ~ e^x / 2 and 4 sinh^2(x/2) ~ 4 cosh^2(x/2) ~ e^x, to 1e-34 here: the
      // ratio is 1 + (the remaining terms) e^-x.
      const long double e = std::exp(-x);
      ratio = plane == Plane::rigid ? (1 + k * s2 * e) / (1 - (2 + k * k * s1 * s1) * e)
                                    : (1 + (2 + k * k * s1 * s1) * e) / (1 - k * s2 * e);
    }
    const long double term = weight * (ratio - 1);
    sum += term;
    if (x > 40 && std::fabs(term) < 1e-19L * std::fabs(sum)) break;
  }
  return static_cast<double>(4.0L / 3.0L * s1 * sum);
}

}  // namespace

double brenner_lambda_wall(double h_over_a) {
  return lambda(Plane::rigid, h_over_a);
}
double brenner_lambda_free(double h_over_a) {
  return lambda(Plane::free, h_over_a);
}

}  // namespace settler::validation
