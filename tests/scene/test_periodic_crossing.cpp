// A body crossing a periodic face sees the same fluid as anywhere else (issue 35). A box
// periodic in y is invariant under a shift by whole cells, so a disk sent down through it from
// y0 and from y0 - ny/2 must feel the same force and torque at every step, to round-off in
// double, although only one of them crosses the face y = 0 in the window. The refill used to
// leave out the neighbours across the face: the layer uncovered behind the disk's rear face in
// the top row was refilled from sideways neighbours only (the one its tilt favoured), which
// kicked a nearly broadside disk out of the plane at every crossing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scene/simulation.hpp"

using namespace settler;
using nlohmann::json;

namespace {

// A disk of diameter 8 falling broadside (axis along y, tilted by `tilt_deg` towards x), its
// centre at y0, moved down at 0.0413 cells a step by prescription.
scene::Scene falling_disk(double y0, double tilt_deg) {
  // The cylinder's axis is z in its own frame: turned onto y, then tilted about z.
  const double rad = M_PI / 180;
  const body::Quat q = body::Quat(Eigen::AngleAxisd(tilt_deg * rad, body::Vec3::UnitZ())) *
                       body::Quat(Eigen::AngleAxisd(-90 * rad, body::Vec3::UnitX()));
  return scene::scene_from_json(
      {{"settler_scene", 1},
       {"domain", {{"cells", {17, 32, 17}}}},
       {"fluid", {{"viscosity", 0.05}}},
       {"boundaries", {{"x_lo", "wall"}, {"x_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}}},
       {"fidelity", {{"precision", "double"}}},
       {"bodies", json::array({{{"name", "disk"},
                                {"shape", {{"diameter", 8.3}, {"length", 2}}},
                                {"density", 1.5},
                                {"position", {8.5, y0, 8.5}},
                                {"orientation", {q.w(), q.x(), q.y(), q.z()}},
                                {"velocity", {0, -0.0413, 0}},
                                {"motion", "prescribed"}}})},
       {"run", {{"steps", 10}}}});
}

struct Gap {
  double force = 0, torque = 0, scale = 0;
};

// Runs both and returns the largest difference of their hydrodynamic wrenches.
Gap wrench_difference(double tilt_deg, int steps) {
  scene::Simulation<double> near(falling_disk(4.31, tilt_deg)), far(falling_disk(20.31, tilt_deg));
  Gap g;
  for (int step = 1; step <= steps; ++step) {
    near.step();
    far.step();
    const auto& a = near.loop().world().hydro.at(0);
    const auto& b = far.loop().world().hydro.at(0);
    g.force = std::max(g.force, (a.force - b.force).norm());
    g.torque = std::max(g.torque, (a.torque - b.torque).norm());
    g.scale = std::max(g.scale, b.force.norm());
  }
  return g;
}

}  // namespace

// The near disk's front face (y0 - 1) passes the centres of row 0 at step 68 and its rear face
// at step 116 (where the old refill went wrong: 1e-3 of the drag); the far one stays clear of
// the face y = 0 for the 200 steps. The speed is such that no face lands exactly on a cell
// centre, where the rounding of the two positions would decide the covering.
TEST(PeriodicCrossing, ADiskThroughThePeriodicFaceFeelsWhatItWouldFeelAnywhere) {
  for (const double tilt : {0.0, 0.01}) {
    SCOPED_TRACE(tilt);
    const Gap g = wrench_difference(tilt, 200);
    EXPECT_GT(g.scale, 1e-3);             // the disk feels its drag
    EXPECT_LT(g.force, 1e-12 * g.scale);  // (about 1e-15 with the fix)
    EXPECT_LT(g.torque, 1e-12 * g.scale);
  }
}
