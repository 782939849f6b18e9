// HDF5 helpers (see hdf5_util.hpp).
#include "io/hdf5_util.hpp"

#include <algorithm>

#include <stdexcept>

#include <fmt/format.h>

namespace settler::io::h5 {

namespace fs = std::filesystem;

void check(herr_t status, const fs::path& path, const char* what) {
  if (status < 0)
    throw std::runtime_error(fmt::format("HDF5: cannot {} in {}", what, path.string()));
}

void write_dataset(hid_t file, const fs::path& path, const std::string& name,
                   const std::vector<hsize_t>& dims, const void* data, hid_t file_type,
                   hid_t mem_type, bool checksummed) {
  Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  Handle plist{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(plist.id, 1);
  Handle create{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  hsize_t elements = 1;
  for (hsize_t d : dims) elements *= d;
  if (checksummed && elements > 0) {
    std::vector<hsize_t> chunk(dims);
    for (std::size_t i = 0; i + 1 < chunk.size(); ++i) chunk[i] = 1;
    chunk.back() = std::min<hsize_t>(dims.back(), hsize_t(1) << 20);
    H5Pset_chunk(create.id, int(chunk.size()), chunk.data());
    H5Pset_fletcher32(create.id);
  }
  Handle set{H5Dcreate2(file, name.c_str(), file_type, space.id, plist.id, create.id, H5P_DEFAULT),
             H5Dclose};
  if (set.id < 0)
    throw std::runtime_error(fmt::format("HDF5: cannot create {} in {}", name, path.string()));
  check(H5Dwrite(set.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path,
        ("write " + name).c_str());
}

void write_attribute(hid_t obj, const char* name, double value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attr{H5Acreate2(obj, name, H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value);
}

void write_string_attribute(hid_t obj, const char* name, const std::string& value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, value.size() + 1);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attr{H5Acreate2(obj, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  H5Awrite(attr.id, type.id, value.c_str());
}

std::vector<double> read_doubles(hid_t file, const fs::path& path, const std::string& name,
                                 std::vector<hsize_t>* dims_out) {
  Handle set{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0)
    throw std::runtime_error(fmt::format("HDF5: no dataset {} in {}", name, path.string()));
  Handle space{H5Dget_space(set.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(std::max(rank, 0));
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<double> out(n);
  if (n > 0)
    check(H5Dread(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path,
          ("read " + name).c_str());
  if (dims_out) *dims_out = dims;
  return out;
}

}  // namespace settler::io::h5
