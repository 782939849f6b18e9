// Validation and derived rates of the collision operators (see collision.hpp).
#include "lattice/collision.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::lattice {

namespace {
void check_rate(const char* field, double s) {
  if (!std::isfinite(s) || s <= 0.0 || s >= 2.0)
    throw std::invalid_argument(
        fmt::format("collision.{}: relaxation rate {} is outside (0, 2)", field, s));
}
}  // namespace

void validate(const CollisionConfig& c) {
  if (!std::isfinite(c.tau) || c.tau <= 0.5)
    throw std::invalid_argument(fmt::format(
        "collision.tau: {} must be a finite number above 0.5 (tau = 0.5 is zero viscosity; "
        "raise the resolution or lower the Reynolds number)",
        c.tau));
  if (c.tau > 50.0)
    throw std::invalid_argument(fmt::format(
        "collision.tau: {} is above 50; the lattice Mach-number expansion breaks down there "
        "(lower the viscosity or raise the velocity scale)",
        c.tau));
  if (!std::isfinite(c.trt_magic) || c.trt_magic <= 0.0)
    throw std::invalid_argument(
        fmt::format("collision.trt_magic: {} must be a positive finite number", c.trt_magic));
  check_rate("mrt.s_e", c.mrt.s_e);
  check_rate("mrt.s_eps", c.mrt.s_eps);
  check_rate("mrt.s_q", c.mrt.s_q);
  check_rate("mrt.s_pi", c.mrt.s_pi);
  check_rate("mrt.s_m", c.mrt.s_m);
}

double viscosity_from_tau(double tau) {
  return (tau - 0.5) / 3.0;
}
double tau_from_viscosity(double nu) {
  return 3.0 * nu + 0.5;
}

TrtRates trt_rates(const CollisionConfig& c) {
  const double plus = 1.0 / c.tau;
  const double minus = 1.0 / (c.trt_magic / (c.tau - 0.5) + 0.5);
  return {plus, minus};
}

MrtRates effective_mrt_rates(const CollisionConfig& c) {
  MrtRates r = c.mrt;
  if (c.mrt_magic_q) r.s_q = 1.0 / (c.trt_magic / (c.tau - 0.5) + 0.5);
  return r;
}

}  // namespace settler::lattice
