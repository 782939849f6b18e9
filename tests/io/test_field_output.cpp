// HDF5 field snapshots and the XDMF index: contents read back through the HDF5 API, an exact
// vorticity, atomic writes, bad requests refused.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/field_output.hpp"

using namespace settler;
namespace fs = std::filesystem;

namespace {

// Solid-body rotation u = Omega x (r - c): its curl is 2 Omega everywhere, and central (and
// one-sided) differences of a linear field are exact.
lattice::MacroFields rotation(const lattice::GridShape& s, const lattice::Vec3& om) {
  lattice::MacroFields m;
  m.shape = s;
  const std::size_t n = s.cells();
  m.drho.resize(n), m.ux.resize(n), m.uy.resize(n), m.uz.resize(n), m.fluid.assign(n, 1);
  for (int z = 0; z < s.nz; ++z)
    for (int y = 0; y < s.ny; ++y)
      for (int x = 0; x < s.nx; ++x) {
        const std::size_t i = m.index(x, y, z);
        const double rx = x - 3.0, ry = y - 2.0, rz = z - 1.0;
        m.ux[i] = om[1] * rz - om[2] * ry;
        m.uy[i] = om[2] * rx - om[0] * rz;
        m.uz[i] = om[0] * ry - om[1] * rx;
        m.drho[i] = 0.001 * x;
      }
  return m;
}

std::vector<hsize_t> dims_of(hid_t file, const char* name) {
  hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  hid_t s = H5Dget_space(d);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(s));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s), H5Dclose(d);
  return dims;
}

std::vector<float> read_floats(hid_t file, const char* name) {
  const auto dims = dims_of(file, name);
  std::size_t n = 1;
  for (auto v : dims) n *= v;
  std::vector<float> out(n);
  hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Dclose(d);
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("settler_test_" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Vorticity, SolidBodyRotationIsTwiceOmega) {
  const lattice::Vec3 om{0.01, -0.02, 0.03};
  const auto m = rotation({7, 5, 4}, om);
  const auto w = io::vorticity(m);
  for (std::size_t i = 0; i < m.shape.cells(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w[3 * i + c], 2 * om[c], 1e-15);
}

TEST(FieldSeries, WritesVolumeAndSlicesThatReadBack) {
  const auto dir = fresh_dir("fields");
  const lattice::GridShape s{8, 6, 5};
  const auto m = rotation(s, {0.0, 0.0, 0.01});
  io::FieldSeriesWriter writer(dir, "fields", true, {{0, 3}, {2, 2}});
  const auto p1 = writer.write(m, 10, 10.0);
  writer.write(m, 20, 20.0);
  ASSERT_TRUE(fs::exists(p1));

  hid_t f = H5Fopen(p1.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(dims_of(f, "/volume/velocity"), (std::vector<hsize_t>{5, 6, 8, 3}));
  EXPECT_EQ(dims_of(f, "/volume/pressure"), (std::vector<hsize_t>{5, 6, 8}));
  EXPECT_EQ(dims_of(f, "/slice_x3/vorticity"), (std::vector<hsize_t>{5, 6, 1, 3}));
  EXPECT_EQ(dims_of(f, "/slice_z2/velocity"), (std::vector<hsize_t>{1, 6, 8, 3}));
  const auto vel = read_floats(f, "/volume/velocity");
  const std::size_t k = m.index(5, 4, 2);
  EXPECT_FLOAT_EQ(vel[3 * k + 0], float(m.ux[k]));
  EXPECT_FLOAT_EQ(vel[3 * k + 1], float(m.uy[k]));
  const auto p = read_floats(f, "/volume/pressure");
  EXPECT_FLOAT_EQ(p[k], float(m.drho[k] / 3.0));
  const auto vort = read_floats(f, "/slice_x3/vorticity");
  for (std::size_t i = 0; i < vort.size() / 3; ++i) EXPECT_NEAR(vort[3 * i + 2], 0.02, 1e-7);
  const auto x = read_floats(f, "/volume/x");
  ASSERT_EQ(x.size(), 8u);
  EXPECT_FLOAT_EQ(x.front(), 0.5f);
  EXPECT_FLOAT_EQ(x.back(), 7.5f);
  const auto zs = read_floats(f, "/slice_z2/z");
  ASSERT_EQ(zs.size(), 1u);
  EXPECT_FLOAT_EQ(zs[0], 2.5f);
  H5Fclose(f);

  // The index lists both snapshots for the volume and each slice, and nothing temporary stays.
  std::ifstream in(writer.index_path());
  std::stringstream xmf;
  xmf << in.rdbuf();
  const std::string text = xmf.str();
  for (const char* needle : {"Name=\"volume\"", "Name=\"slice_x3\"", "Name=\"slice_z2\"",
                             "fields_000000010.h5:/volume/velocity",
                             "fields_000000020.h5:/slice_z2/pressure", "<Time Value=\"20\"/>"})
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().extension(), e.path().extension() == ".xmf" ? ".xmf" : ".h5") << e.path();

  // An independent reader (h5dump from hdf5-tools) opens the file.
  const std::string cmd = "h5dump -H " + p1.string() + " > /dev/null 2>&1";
  if (std::system("command -v h5dump > /dev/null 2>&1") == 0) {
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
}

// Issue 36: a refined run's levels are placed in the scene's cells: the coarse level by its
// cells of 2, the fine window by its origin at each snapshot (it moves with the bodies).
TEST(FieldSeries, ALatticePlacedByItsOriginAndCellWritesThoseCoordinates) {
  const auto dir = fresh_dir("fields-placed");
  const lattice::GridShape s{4, 3, 2};
  const auto m = rotation(s, {0.0, 0.0, 0.01});
  io::FieldSeriesWriter writer(dir, "coarse", true, {{1, 2}});
  writer.set_grid({10, -4, 30}, 2);
  const auto first = writer.write(m, 2, 2.0);
  writer.set_grid({12, -4, 30}, 2);  // moved by a cell of 2 along x
  const auto second = writer.write(m, 4, 4.0);
  hid_t f = H5Fopen(first.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(read_floats(f, "/volume/x"), (std::vector<float>{11, 13, 15, 17}));
  EXPECT_EQ(read_floats(f, "/volume/y"), (std::vector<float>{-3, -1, 1}));
  EXPECT_EQ(read_floats(f, "/slice_y2/y"), (std::vector<float>{1}));
  EXPECT_EQ(read_floats(f, "/volume/z"), (std::vector<float>{31, 33}));
  H5Fclose(f);
  f = H5Fopen(second.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(read_floats(f, "/volume/x").front(), 13.0f);
  H5Fclose(f);
}

TEST(FieldSeries, RefusesBadRequests) {
  const auto dir = fresh_dir("fields_bad");
  const auto m = rotation({4, 4, 4}, {0, 0, 0.01});
  EXPECT_THROW(io::FieldSeriesWriter(dir, "f", false, {}), std::invalid_argument);
  io::FieldSeriesWriter w(dir, "f", false, {{1, 9}});
  try {
    w.write(m, 0, 0.0);
    ADD_FAILURE() << "slice outside the grid accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slice_y9"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "f.xmf"));
  // A directory that cannot be created (a regular file stands in its way).
  const auto blocker = fresh_dir("fields_blocker");
  std::ofstream(blocker.string()) << "x";
  EXPECT_THROW(io::FieldSeriesWriter(blocker / "sub", "f", true, {}), std::runtime_error);
  fs::remove(blocker);
}

// A run resumed across the upgrade that added the bodies' surfaces: its older snapshots hold no
// /bodies, and the index must not point ParaView at datasets that are not there.
TEST(FieldSeries, AdoptedSnapshotsWithoutBodiesAreIndexedWithoutThem) {
  const auto dir = fresh_dir("fields-adopt");
  const lattice::GridShape s{8, 6, 5};
  const auto m = rotation(s, {0.0, 0.0, 0.01});
  {
    io::FieldSeriesWriter before(dir, "fields", false, {{2, 2}});
    before.write(m, 10, 10.0);  // as the code before the surfaces wrote it
    before.write(m, 20, 20.0);
  }
  io::BodySnapshot ball{"ball", 0, body::surface_mesh(body::Sphere(3.0), 8), {}, {}};
  io::FieldSeriesWriter after(dir, "fields", false, {{2, 2}});
  after.expect_bodies({ball});
  after.adopt_existing(20);
  after.write(m, 30, 30.0, {ball});
  std::ifstream in(after.index_path());
  const std::string xmf((std::istreambuf_iterator<char>(in)), {});
  const std::string bodies = xmf.substr(xmf.find("Name=\"body_ball\""));
  EXPECT_EQ(bodies.find("fields_000000010.h5"), std::string::npos);
  EXPECT_EQ(bodies.find("fields_000000020.h5"), std::string::npos);
  EXPECT_NE(bodies.find("fields_000000030.h5:/bodies/ball/points"), std::string::npos);
  EXPECT_NE(xmf.find("fields_000000010.h5:/slice_z2/velocity"), std::string::npos);
}

namespace settler {
namespace {

// A series whose grid changes (a refined run's window that grows): each snapshot is indexed at
// its own size, the adopted ones of a resume too, also when their files predate the nx, ny, nz
// attributes (the size is then read from their coordinates).
TEST(FieldSeries, EachSnapshotIsIndexedAtItsOwnGridAcrossAResume) {
  const auto dir = fresh_dir("fields-grown");
  const lattice::GridShape small{8, 6, 5}, large{12, 6, 7};
  {
    io::FieldSeriesWriter before(dir, "fields", true, {});
    before.write(rotation(small, {0.0, 0.0, 0.01}), 10, 10.0);
    before.write(rotation(small, {0.0, 0.0, 0.01}), 20, 20.0);
  }
  // The snapshot at 20 as an older build wrote it: without the attributes.
  {
    const auto f = (dir / "fields_000000020.h5").string();
    const hid_t h = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(h, 0);
    for (const char* a : {"nx", "ny", "nz"}) EXPECT_GE(H5Adelete(h, a), 0) << a;
    H5Fclose(h);
  }
  io::FieldSeriesWriter after(dir, "fields", true, {});
  after.adopt_existing(20);
  after.write(rotation(large, {0.0, 0.0, 0.01}), 30, 30.0);
  std::ifstream in(after.index_path());
  const std::string xmf((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::string> dims;
  const std::string topo = "<Topology TopologyType=\"3DRectMesh\" Dimensions=\"";
  for (std::size_t at = 0; (at = xmf.find(topo, at)) != std::string::npos;) {
    at += topo.size();
    dims.push_back(xmf.substr(at, xmf.find('"', at) - at));
  }
  ASSERT_EQ(dims.size(), 3u) << xmf;
  EXPECT_EQ(dims[0], "5 6 8");   // z y x
  EXPECT_EQ(dims[1], "5 6 8");   // read from its coordinates
  EXPECT_EQ(dims[2], "7 6 12");  // the grown grid
}

}  // namespace
}  // namespace settler
