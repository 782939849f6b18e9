// The fluid demo: a 3D lid-driven cavity, run with progress and written as HDF5/XDMF fields.
// `settler demo` runs it: it exercises walls, a moving wall, the sweep, the health checks and the
// field output on a small grid that finishes in seconds.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "lattice/collision.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::demo {

struct CavityOptions {
  int size = 48;            // cells per edge
  double reynolds = 100;    // lid velocity x size / viscosity
  double lid_speed = 0.05;  // lattice units (Mach 0.087)
  long steps = 0;           // 0: ten lid passages, 10 size / lid_speed
  int snapshots = 5;        // field files written over the run (plus the initial state)
  lattice::CollisionKind collision = lattice::CollisionKind::mrt;
  lattice::Precision precision = lattice::Precision::double_;
  std::filesystem::path out = "runs/demo";
};

struct CavityResult {
  long steps = 0;
  double seconds = 0, mlups = 0, tau = 0, max_speed = 0;
  std::filesystem::path index;  // the XDMF file
  int snapshots = 0;
};

// Throws std::invalid_argument (bad options, naming the flag) or std::runtime_error
// (divergence, with the step and the cell). progress(line) is called about once a second.
CavityResult run_cavity(const CavityOptions& o,
                        const std::function<void(const std::string&)>& progress);

}  // namespace settler::demo
