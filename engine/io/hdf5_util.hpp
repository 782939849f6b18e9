// Small HDF5 helpers shared by the field and trajectory writers: handles that close themselves,
// errors that name the file, whole-array datasets. (Files are written under a temporary name
// and renamed by io/atomic_file.hpp.)
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

namespace settler::io::h5 {

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// Silences HDF5's own error stack printing while alive: settler reports its own errors, which
// name the file and the operation.
class Quiet {
 public:
  Quiet() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  Quiet(const Quiet&) = delete;
  Quiet& operator=(const Quiet&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

void check(herr_t status, const std::filesystem::path& path, const char* what);

// A dataset of the given dimensions from a flat array (creating intermediate groups).
// checksummed: stored in chunks with HDF5's Fletcher-32 filter, which H5Dread verifies.
void write_dataset(hid_t file, const std::filesystem::path& path, const std::string& name,
                   const std::vector<hsize_t>& dims, const void* data, hid_t file_type,
                   hid_t mem_type, bool checksummed = false);
void write_attribute(hid_t obj, const char* name, double value);
void write_string_attribute(hid_t obj, const char* name, const std::string& value);

// Reads a whole dataset as doubles, with its dimensions.
std::vector<double> read_doubles(hid_t file, const std::filesystem::path& path,
                                 const std::string& name, std::vector<hsize_t>* dims = nullptr);

}  // namespace settler::io::h5
