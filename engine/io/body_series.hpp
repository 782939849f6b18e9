// The bodies alone, as ParaView plays them: every trajectory row's surfaces from trajectory.h5.
//
// For runs without field snapshots (a campaign's jobs), `bodies.h5` holds, per body, the surface
// mesh's triangles once and its points at every trajectory row (rows x points x 3, lattice
// coordinates), and `trajectory.xmf` lists them as one temporal collection of triangle meshes per
// body, each time step a hyperslab of the points. Written with the trajectory at the end of a run
// (and when it drains), to a temporary name and renamed.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "body/shape.hpp"
#include "io/trajectory.hpp"

namespace settler::io {

// The shift that brings `position` into [0, period) along each axis with a period (> 0).
body::Vec3 into_period(const body::Vec3& position, const std::array<double, 3>& period);

// shapes[i] is the shape of trajectory body i; period: the domain's length along its periodic
// axes (0 elsewhere), so that each surface is drawn inside the domain. Writes dir/bodies.h5 and
// dir/trajectory.xmf.
void write_body_series(const Trajectory& trajectory, const std::vector<const body::Shape*>& shapes,
                       const std::filesystem::path& dir, const std::array<double, 3>& period = {});

}  // namespace settler::io
