// Body surfaces along the trajectory, with their XDMF index (see body_series.hpp).
#include "io/body_series.hpp"
#include "io/run_directory.hpp"

#include <hdf5.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "body/surface_mesh.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_util.hpp"

namespace settler::io {

namespace fs = std::filesystem;

body::Vec3 into_period(const body::Vec3& position, const std::array<double, 3>& period) {
  body::Vec3 shift = body::Vec3::Zero();
  for (int a = 0; a < 3; ++a)
    if (period[a] > 0) shift[a] = -period[a] * std::floor(position[a] / period[a]);
  return shift;
}

void write_body_series(const Trajectory& trajectory, const std::vector<const body::Shape*>& shapes,
                       const fs::path& dir, const std::array<double, 3>& period) {
  const auto& names = trajectory.names();
  if (shapes.size() != names.size())
    throw std::invalid_argument(
        fmt::format("body series: {} shapes for {} bodies", shapes.size(), names.size()));
  for (const auto& rows : trajectory.bodies())
    if (rows.empty()) return;  // nothing recorded yet
  std::vector<body::SurfaceMesh> meshes;
  // 32 segments: a sphere of 482 points, a disk of 66, per row (the series holds every row).
  for (const auto* s : shapes) meshes.push_back(body::surface_mesh(*s, 32));
  const fs::path h5 = RunDirectory{dir}.bodies();
  write_atomically(h5, [&](const fs::path& tmp) {
    h5::Handle file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    if (file.id < 0) throw std::runtime_error(fmt::format("HDF5: cannot create {}", tmp.string()));
    for (std::size_t b = 0; b < names.size(); ++b) {
      const auto& rows = trajectory.bodies()[b];
      const auto& mesh = meshes[b];
      std::vector<float> points;
      points.reserve(rows.size() * mesh.points.size() * 3);
      for (const auto& row : rows) {
        const body::Mat3 R = row.pose.orientation.normalized().toRotationMatrix();
        const body::Vec3 shift = into_period(row.pose.position, period);
        for (const auto& p : mesh.points) {
          const body::Vec3 w = row.pose.position + shift + R * p;
          for (int a = 0; a < 3; ++a) points.push_back(float(w[a]));
        }
      }
      std::vector<std::int32_t> triangles;
      for (const auto& t : mesh.triangles)
        for (int v : t) triangles.push_back(v);
      const std::string g = "/bodies/" + names[b];
      h5::write_dataset(file.id, tmp, g + "/points",
                        {hsize_t(rows.size()), hsize_t(mesh.points.size()), 3}, points.data(),
                        H5T_IEEE_F32LE, H5T_NATIVE_FLOAT);
      h5::write_dataset(file.id, tmp, g + "/triangles", {hsize_t(mesh.triangles.size()), 3},
                        triangles.data(), H5T_STD_I32LE, H5T_NATIVE_INT32);
    }
    h5::check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), tmp, "flush");
  });

  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  for (std::size_t b = 0; b < names.size(); ++b) {
    const auto& rows = trajectory.bodies()[b];
    const std::size_t np = meshes[b].points.size(), nt = meshes[b].triangles.size();
    x += fmt::format(
        "    <Grid Name=\"body_{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        names[b]);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      x += fmt::format("      <Grid Name=\"body_{}_{}\" GridType=\"Uniform\">\n", names[b],
                       rows[r].step);
      x += fmt::format("        <Time Value=\"{}\"/>\n", rows[r].step);
      x += fmt::format(
          "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\"><DataItem "
          "Dimensions=\"{} 3\" NumberType=\"Int\" Precision=\"4\" "
          "Format=\"HDF\">bodies.h5:/bodies/{}/triangles</DataItem></Topology>\n",
          nt, nt, names[b]);
      x += fmt::format(
          "        <Geometry GeometryType=\"XYZ\"><DataItem ItemType=\"HyperSlab\" "
          "Dimensions=\"{} 3\" Type=\"HyperSlab\"><DataItem Dimensions=\"3 3\" "
          "Format=\"XML\">{} 0 0 1 1 1 1 {} 3</DataItem><DataItem Dimensions=\"{} {} 3\" "
          "NumberType=\"Float\" Precision=\"4\" "
          "Format=\"HDF\">bodies.h5:/bodies/{}/points</DataItem></DataItem></Geometry>\n",
          np, r, np, rows.size(), np, names[b]);
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  }
  x += "  </Domain>\n</Xdmf>\n";
  write_atomically(RunDirectory{dir}.trajectory_index(), x);
}

}  // namespace settler::io
