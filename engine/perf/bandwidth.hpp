// Memory-bandwidth ceilings measured on the lattice's own arrays, for `settler bench lattice`.
//
// The fluid sweep is memory-bound, so its speed is judged against what the memory delivers to
// the same access pattern: 19 arrays, laid out as the kernel's (huge pages, staggered starts),
// each read and written back in place, swept row by row with the same thread decomposition.
// The in-place (AA) sweep moves exactly these bytes, plus its arithmetic and neighbour offsets.
#pragma once

#include <array>
#include <cstddef>

#include "lattice/d3q19.hpp"
#include "lattice/half.hpp"
#include "lattice/layout.hpp"

namespace settler::perf {

// One pass over the interior rows; returns the bytes moved. With kPrefetch the pass issues the
// same software prefetches as the sweep, so neither side has a trick the other lacks.
template <class T, bool kPrefetch>
double inplace19_pass(const std::array<T*, lattice::d3q19::kQ>& arrays,
                      const lattice::Layout& layout);

}  // namespace settler::perf
