// The fluid-lattice keys that scene documents and sweep documents share ("fidelity": collision,
// precision), declared once and bound to each document's own struct.
#pragma once

#include "common/param_table.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::scene {

template <class T, class Collision, class Precision>
void declare_lattice_keys(params::Section<T>& s, Collision collision, Precision precision) {
  s.choice("collision", collision,
           "the collision operator: single (bgk), two (trt) or multiple (mrt) relaxation times")
      .choice("precision", precision,
              "the number format the populations are stored and computed in");
}

}  // namespace settler::scene
