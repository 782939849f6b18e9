// What a refined fall must show against the uniform one (tests/refine/): both healthy, the box
// moved, speed and drag within 1 %, and no force jump at a move beyond the step-to-step ripple.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>

#include "refined_bodies.hpp"

namespace settler::testing {

// The falls' lattice: float, MRT, tau 0.6 at the bodies.
inline validation::CaseOptions fall_options() {
  validation::CaseOptions o;
  o.tau = 0.6;
  o.precision = lattice::Precision::single;
  return o;
}

inline void expect_falls_as_on_the_uniform_lattice(const validation::RefinedFall& r) {
  ASSERT_TRUE(r.uniform.health.empty()) << r.uniform.health;
  ASSERT_TRUE(r.refined.health.empty()) << r.refined.health;
  EXPECT_GE(r.refined.moves.size(), 5u);
  EXPECT_LT(r.rel_speed, 0.01) << r.speed_refined << " against " << r.speed_uniform;
  EXPECT_LT(r.rel_drag, 0.01) << r.drag_refined << " against " << r.drag_uniform;
  EXPECT_LE(r.jump_at_moves, std::max(r.ripple, r.uniform_ripple));
}

}  // namespace settler::testing
