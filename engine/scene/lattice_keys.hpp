// The fluid-lattice keys that scene documents and sweep documents share ("fidelity": collision,
// precision, interpolation), declared once and bound to each document's own struct.
#pragma once

#include "common/param_table.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::scene {

template <class T, class Collision, class Precision, class Interpolation>
void declare_lattice_keys(params::Section<T>& s, Collision collision, Precision precision,
                          Interpolation interpolation) {
  s.choice("collision", collision,
           "the collision operator: single (bgk), two (trt) or multiple (mrt) relaxation times, or "
           "recursive regularized (rr: every non-hydrodynamic moment reset each step); a two-disk "
           "point that does not give it runs rr above Re / d_eq 40, where MRT diverged "
           "(docs/ACCURACY.md)")
      .choice("precision", precision,
              "the number format the populations are stored and computed in")
      .choice("interpolation", interpolation,
              "the bodies' interpolated bounce-back: quadratic (the paper's eqs 2.9 and 2.11), "
              "linear (eqs 2.8 and 2.10: stable nearer tau 1/2 beside thin disks, "
              "docs/VALIDATION.md; what a two-disk point that does not give it runs above "
              "Re / d_eq 40) or simple (half-way)");
}

}  // namespace settler::scene
