// HDF5 field snapshots and their XDMF index (see field_output.hpp).
#include "io/field_output.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_util.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::io {

namespace fs = std::filesystem;

std::string SliceSpec::name() const {
  static const char axes[] = {'x', 'y', 'z'};
  return fmt::format("slice_{}{}", axes[axis], index);
}

std::vector<double> vorticity(const lattice::MacroFields& m) {
  const auto& s = m.shape;
  const int n[3] = {s.nx, s.ny, s.nz};
  std::vector<double> w(3 * s.cells(), 0.0);
  const std::vector<double>* u[3] = {&m.ux, &m.uy, &m.uz};
  // d u_c / d x_a at (x, y, z)
  auto grad = [&](int c, int a, int x, int y, int z) {
    int p[3] = {x, y, z}, q[3] = {x, y, z};
    if (n[a] == 1) return 0.0;
    double h = 2.0;
    if (p[a] + 1 < n[a])
      ++p[a];
    else
      h = 1.0;
    if (q[a] - 1 >= 0)
      --q[a];
    else
      h = 1.0;
    return ((*u[c])[m.index(p[0], p[1], p[2])] - (*u[c])[m.index(q[0], q[1], q[2])]) / h;
  };
#pragma omp parallel for collapse(2) schedule(static)
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        const std::size_t i = m.index(x, y, z);
        w[3 * i + 0] = grad(2, 1, x, y, z) - grad(1, 2, x, y, z);
        w[3 * i + 1] = grad(0, 2, x, y, z) - grad(2, 0, x, y, z);
        w[3 * i + 2] = grad(1, 0, x, y, z) - grad(0, 1, x, y, z);
      }
  return w;
}

namespace {

using h5::check;
using H5 = h5::Handle;

void write_dataset(hid_t file, const fs::path& path, const std::string& name,
                   const std::vector<hsize_t>& dims, const std::vector<float>& data,
                   hid_t file_type = H5T_IEEE_F32LE, hid_t mem_type = H5T_NATIVE_FLOAT,
                   const void* raw = nullptr) {
  h5::write_dataset(file, path, name, dims, raw ? raw : data.data(), file_type, mem_type);
}

using h5::write_attribute;

// Extent of a region: the volume, or a slice of thickness one.
struct Region {
  int lo[3], hi[3];                      // inclusive lo, exclusive hi per axis
  std::array<hsize_t, 3> dims() const {  // z, y, x
    return {hsize_t(hi[2] - lo[2]), hsize_t(hi[1] - lo[1]), hsize_t(hi[0] - lo[0])};
  }
};

Region region_of(const lattice::GridShape& s, const SliceSpec* slice) {
  Region r{{0, 0, 0}, {s.nx, s.ny, s.nz}};
  if (slice) {
    r.lo[slice->axis] = slice->index;
    r.hi[slice->axis] = slice->index + 1;
  }
  return r;
}

// Coordinates of cell centres: (origin + (i + 1/2) cell) dx.
struct Placement {
  std::array<double, 3> origin;
  double cell, dx;
};

void write_region(hid_t file, const fs::path& path, const std::string& group,
                  const lattice::MacroFields& m, const std::vector<double>& w, const Region& r,
                  const Placement& at) {
  const auto d = r.dims();
  const std::size_t cells = d[0] * d[1] * d[2];
  std::vector<float> vel(3 * cells), vort(3 * cells), p(cells);
  std::vector<std::uint8_t> fluid(cells);
  std::size_t k = 0;
  for (int z = r.lo[2]; z < r.hi[2]; ++z)
    for (int y = r.lo[1]; y < r.hi[1]; ++y)
      for (int x = r.lo[0]; x < r.hi[0]; ++x, ++k) {
        const std::size_t i = m.index(x, y, z);
        vel[3 * k] = float(m.ux[i]), vel[3 * k + 1] = float(m.uy[i]),
                vel[3 * k + 2] = float(m.uz[i]);
        for (int c = 0; c < 3; ++c) vort[3 * k + c] = float(w[3 * i + c]);
        p[k] = float(lattice::d3q19::kCs2 * m.drho[i]);
        fluid[k] = m.fluid[i];
      }
  const std::vector<hsize_t> scalar = {d[0], d[1], d[2]}, vector = {d[0], d[1], d[2], 3};
  write_dataset(file, path, group + "/velocity", vector, vel);
  write_dataset(file, path, group + "/vorticity", vector, vort);
  write_dataset(file, path, group + "/pressure", scalar, p);
  write_dataset(file, path, group + "/fluid", scalar, {}, H5T_STD_U8LE, H5T_NATIVE_UINT8,
                fluid.data());
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    std::vector<float> c;
    for (int i = r.lo[a]; i < r.hi[a]; ++i)
      c.push_back(float((at.origin[a] + (i + 0.5) * at.cell) * at.dx));
    write_dataset(file, path, group + "/" + axes[a], {hsize_t(c.size())}, c);
  }
}

}  // namespace

FieldSeriesWriter::FieldSeriesWriter(fs::path dir, std::string prefix, bool volume,
                                     std::vector<SliceSpec> slices, double dx)
    : dir_(std::move(dir)),
      prefix_(std::move(prefix)),
      volume_(volume),
      slices_(std::move(slices)),
      dx_(dx) {
  if (!volume_ && slices_.empty())
    throw std::invalid_argument("output.fields: neither the volume nor any slice was requested");
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot create {}: {}", dir_.string(), ec.message()));
}

namespace {

void write_body(hid_t file, const fs::path& path, const BodySnapshot& b, double dx) {
  const std::string g = "/bodies/" + b.name;
  const std::size_t np = b.surface.points.size(), nt = b.surface.triangles.size();
  std::vector<float> points, velocity, omega;
  std::vector<std::int32_t> triangles, id(np, b.id);
  for (const auto& p : b.surface.points)
    for (int a = 0; a < 3; ++a) {
      points.push_back(float(p[a] * dx));
      velocity.push_back(float(b.velocity[a]));
      omega.push_back(float(b.angular_velocity[a]));
    }
  for (const auto& t : b.surface.triangles)
    for (int v : t) triangles.push_back(v);
  write_dataset(file, path, g + "/points", {np, 3}, points);
  write_dataset(file, path, g + "/velocity", {np, 3}, velocity);
  write_dataset(file, path, g + "/angular_velocity", {np, 3}, omega);
  write_dataset(file, path, g + "/triangles", {nt, 3}, {}, H5T_STD_I32LE, H5T_NATIVE_INT32,
                triangles.data());
  write_dataset(file, path, g + "/id", {np}, {}, H5T_STD_I32LE, H5T_NATIVE_INT32, id.data());
}

}  // namespace

fs::path FieldSeriesWriter::write(const lattice::MacroFields& m, std::uint64_t step, double time,
                                  const std::vector<BodySnapshot>& bodies) {
  if (entries_.empty() && bodies_.empty())
    for (const auto& b : bodies)
      bodies_.push_back({b.name, b.surface.points.size(), b.surface.triangles.size()});
  bool same = bodies.size() == bodies_.size();
  for (std::size_t i = 0; same && i < bodies.size(); ++i)
    same = bodies[i].name == bodies_[i].name &&
           bodies[i].surface.points.size() == bodies_[i].points &&
           bodies[i].surface.triangles.size() == bodies_[i].triangles;
  if (!same)
    throw std::invalid_argument(
        "field snapshots: the bodies differ from those of the series' first snapshot");
  for (const auto& s : slices_) {
    const int n[3] = {m.shape.nx, m.shape.ny, m.shape.nz};
    if (s.axis < 0 || s.axis > 2 || s.index < 0 || s.index >= n[s.axis])
      throw std::invalid_argument(fmt::format("output.slices: {} is outside the {} x {} x {} grid",
                                              s.name(), n[0], n[1], n[2]));
  }
  const std::string name = fmt::format("{}_{:09d}.h5", prefix_, step);
  const fs::path final_path = dir_ / name;
  write_atomically(final_path, [&](const fs::path& tmp) {
    H5 file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    if (file.id < 0) throw std::runtime_error(fmt::format("HDF5: cannot create {}", tmp.string()));
    write_attribute(file.id, "step", double(step));
    write_attribute(file.id, "time", time);
    write_attribute(file.id, "nx", double(m.shape.nx));
    write_attribute(file.id, "ny", double(m.shape.ny));
    write_attribute(file.id, "nz", double(m.shape.nz));
    const auto w = vorticity(m);
    const Placement at{origin_, cell_, dx_};
    if (volume_) write_region(file.id, tmp, "/volume", m, w, region_of(m.shape, nullptr), at);
    for (const auto& s : slices_)
      write_region(file.id, tmp, fmt::format("/{}", s.name()), m, w, region_of(m.shape, &s), at);
    for (const auto& b : bodies) write_body(file.id, tmp, b, dx_);
    check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), tmp, "flush");
  });
  entries_.push_back({name, step, time, !bodies.empty(), m.shape});
  write_index(m.shape);
  return final_path;
}

void FieldSeriesWriter::set_grid(const std::array<double, 3>& origin, double cell) {
  origin_ = origin;
  cell_ = cell;
}

void FieldSeriesWriter::write_index(const lattice::GridShape& shape) const {
  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  auto collection = [&](const std::string& group, const SliceSpec* slice) {
    x += fmt::format("    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                     group);
    for (const auto& e : entries_) {
      const auto d = region_of(e.shape.nx > 0 ? e.shape : shape, slice).dims();
      auto item = [&](const std::string& dims, const char* type, int prec, const std::string& ds) {
        return fmt::format(
            "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
            "Format=\"HDF\">{}:/{}/{}"
            "</DataItem>",
            dims, type, prec, e.file, group, ds);
      };
      const std::string s3 = fmt::format("{} {} {}", d[0], d[1], d[2]);
      const std::string v3 = s3 + " 3";
      x += fmt::format("      <Grid Name=\"{}_{}\" GridType=\"Uniform\">\n", group, e.step);
      x += fmt::format("        <Time Value=\"{}\"/>\n", e.time);
      x += fmt::format("        <Topology TopologyType=\"3DRectMesh\" Dimensions=\"{}\"/>\n", s3);
      x += "        <Geometry GeometryType=\"VXVYVZ\">\n";
      x += "          " + item(std::to_string(d[2]), "Float", 4, "x") + "\n";
      x += "          " + item(std::to_string(d[1]), "Float", 4, "y") + "\n";
      x += "          " + item(std::to_string(d[0]), "Float", 4, "z") + "\n";
      x += "        </Geometry>\n";
      for (const char* v : {"velocity", "vorticity"})
        x += fmt::format(
            "        <Attribute Name=\"{}\" AttributeType=\"Vector\" "
            "Center=\"Node\">{}</Attribute>\n",
            v, item(v3, "Float", 4, v));
      x += fmt::format(
          "        <Attribute Name=\"pressure\" AttributeType=\"Scalar\" "
          "Center=\"Node\">{}</Attribute>\n",
          item(s3, "Float", 4, "pressure"));
      x += fmt::format(
          "        <Attribute Name=\"fluid\" AttributeType=\"Scalar\" "
          "Center=\"Node\">{}</Attribute>\n",
          item(s3, "UChar", 1, "fluid"));
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  };
  if (volume_) collection("volume", nullptr);
  for (const auto& s : slices_) collection(s.name(), &s);
  for (const auto& b : bodies_) {
    x += fmt::format(
        "    <Grid Name=\"body_{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        b.name);
    for (const auto& e : entries_) {
      if (!e.bodies) continue;
      const auto item = [&](const std::string& dims, const char* type, int prec, const char* ds) {
        return fmt::format(
            "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
            "Format=\"HDF\">{}:/bodies/{}/{}</DataItem>",
            dims, type, prec, e.file, b.name, ds);
      };
      const std::string p3 = fmt::format("{} 3", b.points);
      x += fmt::format("      <Grid Name=\"body_{}_{}\" GridType=\"Uniform\">\n", b.name, e.step);
      x += fmt::format("        <Time Value=\"{}\"/>\n", e.time);
      x += fmt::format(
          "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">{}</Topology>\n",
          b.triangles, item(fmt::format("{} 3", b.triangles), "Int", 4, "triangles"));
      x += "        <Geometry GeometryType=\"XYZ\">" + item(p3, "Float", 4, "points") +
           "</Geometry>\n";
      x += fmt::format(
          "        <Attribute Name=\"body_id\" AttributeType=\"Scalar\" "
          "Center=\"Node\">{}</Attribute>\n",
          item(std::to_string(b.points), "Int", 4, "id"));
      for (const char* v : {"velocity", "angular_velocity"})
        x += fmt::format(
            "        <Attribute Name=\"{}\" AttributeType=\"Vector\" "
            "Center=\"Node\">{}</Attribute>\n",
            v, item(p3, "Float", 4, v));
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  }
  x += "  </Domain>\n</Xdmf>\n";
  write_atomically(index_path(), x);
}

void FieldSeriesWriter::expect_bodies(const std::vector<BodySnapshot>& bodies) {
  bodies_.clear();
  for (const auto& b : bodies)
    bodies_.push_back({b.name, b.surface.points.size(), b.surface.triangles.size()});
}

// The grid a snapshot was written on: its nx, ny, nz attributes, or, in a file written before
// it had them, the longest coordinate axis of its volume and slices (a slice's own axis is one
// cell, and only that slice's collection needs it); all 0 if neither says.
namespace {

lattice::GridShape snapshot_shape(hid_t f, bool volume, const std::vector<SliceSpec>& slices) {
  lattice::GridShape shape{};
  int* n[3] = {&shape.nx, &shape.ny, &shape.nz};
  const char* names[3] = {"nx", "ny", "nz"};
  std::vector<std::string> groups;
  if (volume) groups.push_back("volume");
  for (const auto& sl : slices) groups.push_back(sl.name());
  for (int a = 0; a < 3; ++a) {
    double v = 0;
    if (H5Aexists(f, names[a]) > 0) {
      const hid_t at = H5Aopen(f, names[a], H5P_DEFAULT);
      if (at >= 0 && H5Aread(at, H5T_NATIVE_DOUBLE, &v) >= 0) *n[a] = int(v);
      if (at >= 0) H5Aclose(at);
      continue;
    }
    const char* axis = a == 0 ? "x" : (a == 1 ? "y" : "z");
    for (const auto& g : groups) {
      const std::string path = "/" + g + "/" + axis;
      if (H5Lexists(f, ("/" + g).c_str(), H5P_DEFAULT) <= 0 ||
          H5Lexists(f, path.c_str(), H5P_DEFAULT) <= 0)
        continue;
      const hid_t set = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
      if (set < 0) continue;
      const hid_t space = H5Dget_space(set);
      const hssize_t points = space >= 0 ? H5Sget_simple_extent_npoints(space) : 0;
      if (space >= 0) H5Sclose(space);
      H5Dclose(set);
      *n[a] = std::max(*n[a], int(points));
    }
  }
  if (shape.nx <= 0 || shape.ny <= 0 || shape.nz <= 0) shape = {};
  return shape;
}

}  // namespace

void FieldSeriesWriter::adopt_existing(std::uint64_t step) {
  entries_.clear();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir_, ec)) return;
  const std::string head = prefix_ + "_";
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() != head.size() + 9 + 3 || name.compare(0, head.size(), head) != 0 ||
        name.compare(name.size() - 3, 3, ".h5") != 0)
      continue;
    const std::string digits = name.substr(head.size(), 9);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    const std::uint64_t k = std::stoull(digits);
    if (k > step) continue;
    // A snapshot from before the body surfaces existed is listed without them.
    bool has_bodies = false;
    lattice::GridShape shape{};
    const hid_t f = H5Fopen(e.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f >= 0) {
      has_bodies = H5Lexists(f, "bodies", H5P_DEFAULT) > 0;
      shape = snapshot_shape(f, volume_, slices_);
      H5Fclose(f);
    }
    entries_.push_back({name, k, double(k), has_bodies, shape});
  }
  std::sort(entries_.begin(), entries_.end(),
            [](const Entry& a, const Entry& b) { return a.step < b.step; });
}

}  // namespace settler::io
