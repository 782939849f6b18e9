// Field snapshots in HDF5 with an XDMF index beside them, so ParaView opens a run directly.
//
// Each snapshot is one file <prefix>_<step>.h5 holding velocity (3 components), pressure
// (p = cs^2 drho, paper eq 2.4), vorticity (curl of u, central differences) and the fluid mask,
// as float32 on the cell centres; the whole volume and/or planar slices. <prefix>.xmf lists all
// snapshots as temporal collections (one for the volume, one per slice) on rectilinear grids
// with explicit coordinates. The bodies' surfaces at the snapshot's time go into the same file
// (/bodies/<name>: triangles, points, and per point the body's id, velocity and angular
// velocity), indexed as one temporal collection of triangle meshes per body, so ParaView shows
// the disks inside the flow. Every file is written to a temporary name and renamed, so a crash
// never leaves a half-written snapshot or index behind.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "body/surface_mesh.hpp"
#include "lattice/fluid_lattice.hpp"

namespace settler::io {

struct SliceSpec {
  int axis = 0;   // 0: plane of constant x, 1: y, 2: z
  int index = 0;  // cell index along that axis (0-based)
  std::string name() const;
};

// Curl of the velocity on the cell centres: central differences inside, one-sided at borders.
std::vector<double> vorticity(const lattice::MacroFields& m);  // interleaved wx, wy, wz

// A body at a snapshot's time: its surface in lattice coordinates and its motion.
struct BodySnapshot {
  std::string name;
  int id = 0;
  body::SurfaceMesh surface;
  body::Vec3 velocity = body::Vec3::Zero(), angular_velocity = body::Vec3::Zero();
};

class FieldSeriesWriter {
 public:
  // dx converts the coordinates written to their unit (lattice units by default); set_grid
  // places the lattice in the scene's cells.
  FieldSeriesWriter(std::filesystem::path dir, std::string prefix, bool volume,
                    std::vector<SliceSpec> slices, double dx = 1.0);

  // Writes one snapshot and rewrites the XDMF index; returns the HDF5 path.
  // Every snapshot must hold the same bodies, with meshes of the same size (the index lists
  // them for every snapshot, those adopted on a resume included).
  std::filesystem::path write(const lattice::MacroFields& m, std::uint64_t step, double time,
                              const std::vector<BodySnapshot>& bodies = {});

  std::filesystem::path index_path() const { return dir_ / (prefix_ + ".xmf"); }

  // A run resumed at `step`: the snapshots already in the directory up to that step join the
  // index again (time = step), so the next write lists the whole series. Later ones are left
  // to be overwritten by the resumed run, which recomputes them bit for bit.
  void adopt_existing(std::uint64_t step);
  // The bodies every snapshot holds (a resumed run's adopted snapshots are indexed with them).
  void expect_bodies(const std::vector<BodySnapshot>& bodies);
  // Where the next snapshots' lattice lies in the scene's cells: its cell (i, j, k) spans
  // origin + cell * [i, i + 1) (a refined run's coarse level: cell 2; its fine level, a window
  // that follows the bodies: its origin at each snapshot). Each file holds its coordinates, so
  // a window that moves between snapshots is drawn where it was. Default: origin 0, cell 1.
  void set_grid(const std::array<double, 3>& origin, double cell);
  std::size_t snapshots() const { return entries_.size(); }

 private:
  struct Entry {
    std::string file;
    std::uint64_t step;
    double time;
    bool bodies = true;  // holds /bodies (snapshots written before the surfaces did not)
    // Its lattice's cells (a refined run's window grows with the bodies' spread); all 0 for an
    // adopted snapshot whose file says neither (snapshot_shape in the .cpp): the index then gives
    // it the shape of the write that rewrites the index.
    lattice::GridShape shape{};
  };
  struct BodyGrid {
    std::string name;
    std::size_t points, triangles;
  };
  void write_index(const lattice::GridShape& shape) const;

  std::filesystem::path dir_;
  std::string prefix_;
  bool volume_;
  std::vector<SliceSpec> slices_;
  double dx_;
  std::array<double, 3> origin_{0, 0, 0};
  double cell_ = 1;
  std::vector<Entry> entries_;
  std::vector<BodyGrid> bodies_;  // as the first write (or the run's scene) gave them
};

}  // namespace settler::io
