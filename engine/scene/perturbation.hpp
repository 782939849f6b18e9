// A seeded perturbation of the release (issue 17): whether the bodies leave their plane of
// release becomes a property of the physics, reproducible from the seed, not of round-off in
// the contact search. Each free body i draws two numbers u_i, v_i uniform in [-1, 1] from
// (seed, i) with splitmix64 (portable: no library distribution), then
//   its axis (body z) is turned towards +x by u_i * tilt degrees (about axis x x-hat: out of
//     the y-z plane the paper releases in; an axis along x is left alone), and
//   its centre moves along x by v_i * offset of its volume-equivalent diameters.
// Zero tilt and offset leave the release exactly as given, whatever the seed. Scene documents
// default to none; the two-disk builder and sweeps to a tilt of 0.5 degrees (below the 2 deg
// the paper's Figure 12 shows phi fluctuating by), seed 1.
#pragma once

#include <cstddef>
#include <cstdint>

#include "body/rigid_body.hpp"
#include "common/param_table.hpp"

namespace settler::scene {

struct ReleasePerturbation {
  double tilt = 0;    // degrees
  double offset = 0;  // volume-equivalent diameters
  std::int64_t seed = 1;
  bool any() const { return tilt != 0 || offset != 0; }
};

// The two-disk builder's and sweeps' default: a 0.5 deg tilt, seed 1 (scene documents: none).
inline constexpr ReleasePerturbation kDefaultReleasePerturbation{0.5, 0, 1};

// The keys "tilt", "offset", "seed": one table for scene documents and sweeps.
const params::Section<ReleasePerturbation>& perturbation_table();

// Body `index`'s release with the perturbation; deq: its volume-equivalent diameter.
body::Pose perturbed_release(const body::Pose& release, const ReleasePerturbation& p,
                             std::size_t index, double deq);

}  // namespace settler::scene
