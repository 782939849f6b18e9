// Collision operators and their parameters: BGK, TRT, MRT (d'Humieres 2002) and recursive
// regularized (rr: Malaspinas 2015, Coreixas et al. 2017; collision_rr.hpp), incompressible
// form (paper eqs 2.3-2.5: rho0 = 1, the populations carry only delta-rho), Guo forcing (eq 2.2).
//
// Viscosity enters through tau: nu = cs^2 (tau - 1/2). The rates of the other moments are
// documented in docs/FLUID_ENGINE.md; all are validated here so that a bad value is refused with a
// message instead of producing garbage later.
#pragma once

#include <string>

#include "common/enum_names.hpp"
namespace settler::lattice {

enum class CollisionKind { bgk, trt, mrt, rr };

inline const EnumNames<CollisionKind>& enum_names(CollisionKind) {
  static const EnumNames<CollisionKind> t{{CollisionKind::bgk, "bgk"},
                                          {CollisionKind::trt, "trt"},
                                          {CollisionKind::mrt, "mrt"},
                                          {CollisionKind::rr, "rr"}};
  return t;
}

// Relaxation rates of the non-hydrodynamic moments of d'Humieres et al. (2002), table 1 of the
// D3Q19 model: energy e, energy square epsilon, heat flux q, the fourth-order pi moments and
// the third-order m moments. The stress moments relax with 1/tau. rr relaxes the trace of its
// stress at s_e, so that both operators have one bulk viscosity.
struct MrtRates {
  double s_e = 1.19;
  double s_eps = 1.4;
  double s_q = 1.2;
  double s_pi = 1.4;
  double s_m = 1.98;
};

struct CollisionConfig {
  CollisionKind kind = CollisionKind::mrt;
  double tau = 0.8;
  // TRT "magic" parameter Lambda = (1/lambda+ - 1/2)(1/lambda- - 1/2). 3/16 puts half-way
  // bounce-back walls exactly mid-link for Poiseuille flow, independent of tau.
  double trt_magic = 3.0 / 16.0;
  MrtRates mrt;
  // When set, s_q is derived from tau so that MRT has the same wall property (Lambda = 3/16).
  bool mrt_magic_q = false;
};

// Throws std::invalid_argument naming the field and the allowed range.
void validate(const CollisionConfig& c);

double viscosity_from_tau(double tau);
double tau_from_viscosity(double nu);

// Rates in the form the kernels use, precision-independent.
struct TrtRates {
  double plus, minus;
};
TrtRates trt_rates(const CollisionConfig& c);
MrtRates effective_mrt_rates(const CollisionConfig& c);  // applies mrt_magic_q

}  // namespace settler::lattice
