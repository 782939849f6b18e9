// Checkpoint files (see checkpoint.hpp).
#include "run/checkpoint.hpp"

#include <cstring>

#include "common/hash.hpp"
#include "io/atomic_file.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "io/hdf5_util.hpp"
#include "io/sealed_file.hpp"

namespace settler::run {

namespace fs = std::filesystem;
namespace h5 = io::h5;

namespace {

// 16-bit populations are kept as their codes (FP16S's codes are its IEEE bits), with the format in
// the attribute "half_format".
template <class T>
hid_t native() {
  if constexpr (lattice::is_half_v<T>) return H5T_NATIVE_UINT16;
  return sizeof(T) == 4 ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE;
}
template <class T>
hid_t stored() {
  if constexpr (lattice::is_half_v<T>) return H5T_STD_U16LE;
  return sizeof(T) == 4 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
}
// 0: IEEE float or double; 1: FP16S (2 was FP16C, removed: such a checkpoint is refused).
template <class T>
double half_format() {
  if constexpr (lattice::is_half_v<T>) return 1;
  return 0;
}

double read_attribute(hid_t obj, const fs::path& path, const char* name) {
  h5::Handle attr{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
  double v = 0;
  if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_DOUBLE, &v) < 0)
    throw std::runtime_error(
        fmt::format("{}: no attribute {} (not a settler checkpoint?)", path.string(), name));
  return v;
}

template <class X>
void read_exact(hid_t file, const fs::path& path, const std::string& name, hid_t mem_type, X* out,
                std::size_t n) {
  h5::Handle set{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) throw std::runtime_error(fmt::format("{}: no {}", path.string(), name));
  h5::Handle space{H5Dget_space(set.id), H5Sclose};
  if (H5Sget_simple_extent_npoints(space.id) != hssize_t(n))
    throw std::runtime_error(fmt::format(
        "{}: {} has another size than this scene's (a different scene?)", path.string(), name));
  h5::check(H5Dread(set.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), path,
            ("read " + name).c_str());
}

}  // namespace

std::optional<std::string> checkpoint_problem(const fs::path& path) {
  return io::verify_sealed_file(path);
}

namespace {

// `doc` without the object keys whose value is the baseline's at the same place.
nlohmann::json without_baseline(const nlohmann::json& doc, const nlohmann::json& baseline) {
  if (!doc.is_object() || !baseline.is_object()) return doc;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [k, v] : doc.items()) {
    const auto b = baseline.find(k);
    if (b == baseline.end()) {
      out[k] = v;
    } else if (v != *b) {
      nlohmann::json inner = without_baseline(v, *b);
      if (!(inner.is_object() && inner.empty())) out[k] = std::move(inner);
    }
  }
  return out;
}

}  // namespace

std::string scene_identity_of(const nlohmann::json& written) {
  static const nlohmann::json baseline = scene::to_json(scene::Scene{});
  return fnv1a64_hex(without_baseline(written, baseline).dump());
}

std::string scene_identity(const scene::Scene& s) {
  return scene_identity_of(scene::to_json(s));
}

std::optional<std::string> checkpoint_scene(const fs::path& path) {
  const h5::Quiet quiet;
  h5::Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0 || H5Aexists(file.id, "scene_hash") <= 0) return std::nullopt;
  h5::Handle attr{H5Aopen(file.id, "scene_hash", H5P_DEFAULT), H5Aclose};
  if (attr.id < 0) return std::string("(unreadable)");
  h5::Handle type{H5Aget_type(attr.id), H5Tclose};
  const std::size_t n = type.id < 0 ? 0 : H5Tget_size(type.id);
  if (n == 0 || n > 256) return std::string("(unreadable)");
  std::string text(n, '\0');
  if (H5Aread(attr.id, type.id, text.data()) < 0) return std::string("(unreadable)");
  text.resize(std::strlen(text.c_str()));
  return text;
}

template <class T>
void write_checkpoint(const fs::path& path, scene::Simulation<T>& sim, std::int64_t step) {
  const h5::Quiet quiet;
  io::write_atomically(path, [&](const fs::path& tmp) {
    {
      // The user block holds the whole-file seal (io/sealed_file.hpp).
      h5::Handle create{H5Pcreate(H5P_FILE_CREATE), H5Pclose};
      H5Pset_userblock(create.id, io::kSealBlockBytes);
      h5::Handle file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, create.id, H5P_DEFAULT), H5Fclose};
      if (file.id < 0)
        throw std::runtime_error(fmt::format("HDF5: cannot create {}", tmp.string()));
      auto& fluid = sim.fluid();
      h5::write_attribute(file.id, "step", double(step));
      h5::write_attribute(file.id, "lattice_steps", double(fluid.steps()));
      h5::write_attribute(file.id, "precision_bytes", double(sizeof(T)));
      h5::write_attribute(file.id, "half_format", half_format<T>());
      h5::write_string_attribute(file.id, "scene_hash", scene_identity(sim.scene()));
      const std::vector<hsize_t> dims{hsize_t(fluid.raw_elements())};
      for (int q = 0; q < lattice::d3q19::kQ; ++q)
        h5::write_dataset(file.id, tmp, fmt::format("/fluid/f{:02d}", q), dims, fluid.raw_array(q),
                          stored<T>(), native<T>());
      h5::write_dataset(file.id, tmp, "/fluid/mask", {hsize_t(fluid.raw_fluid_bytes())},
                        fluid.raw_fluid_bits(), H5T_STD_U8LE, H5T_NATIVE_UINT8, true);
      if (auto* levels = sim.levels()) {
        // A refined run: /fluid is its finest level, /coarse the coarse one.
        auto& coarse = levels->coarse();
        h5::write_attribute(file.id, "coarse_lattice_steps", double(coarse.steps()));
        const std::vector<hsize_t> cdims{hsize_t(coarse.raw_elements())};
        for (int q = 0; q < lattice::d3q19::kQ; ++q)
          h5::write_dataset(file.id, tmp, fmt::format("/coarse/f{:02d}", q), cdims,
                            coarse.raw_array(q), stored<T>(), native<T>());
        h5::write_dataset(file.id, tmp, "/coarse/mask", {hsize_t(coarse.raw_fluid_bytes())},
                          coarse.raw_fluid_bits(), H5T_STD_U8LE, H5T_NATIVE_UINT8, true);
        // The box, whose size sets the fine level's (it grows with the bodies' spread).
        const auto& b = levels->box();
        const std::vector<double> box{double(b.lo[0]), double(b.lo[1]), double(b.lo[2]),
                                      double(b.hi[0]), double(b.hi[1]), double(b.hi[2])};
        h5::write_dataset(file.id, tmp, "/coarse/box", {hsize_t(box.size())}, box.data(),
                          H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, true);
      }
      std::vector<double> poses;
      for (const auto& b : sim.bodies()) {
        const auto row = body::to_row(b.pose());
        poses.insert(poses.end(), row.begin(), row.end());
      }
      h5::write_dataset(file.id, tmp, "/bodies/poses", {hsize_t(poses.size())}, poses.data(),
                        H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, true);
      scene::State state;
      sim.loop().save(state);
      for (const auto& [key, values] : state)
        h5::write_dataset(file.id, tmp, "/state/" + key, {hsize_t(values.size())}, values.data(),
                          H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, true);
      h5::check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), tmp, "flush");
    }  // closed before the seal is written over its user block
    io::seal_file(tmp);
  });
}

namespace {

// Every dataset under /state, by its path below /state.
herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

template <class T>
std::int64_t read_checkpoint(const fs::path& path, scene::Simulation<T>& sim) {
  if (const auto why = io::verify_sealed_file(path))
    throw CheckpointDamaged(fmt::format("{}: fails verification: {}", path.string(), *why));
  const h5::Quiet quiet;
  h5::Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0)
    throw std::runtime_error(fmt::format("cannot open {} as a checkpoint", path.string()));
  const double format =
      H5Aexists(file.id, "half_format") > 0 ? read_attribute(file.id, path, "half_format") : 0;
  if (read_attribute(file.id, path, "precision_bytes") != double(sizeof(T)) ||
      format != half_format<T>())
    throw std::runtime_error(
        fmt::format("{}: written in another precision than the scene's", path.string()));
  const auto step = std::int64_t(read_attribute(file.id, path, "step"));
  if (auto* levels = sim.levels(); levels && H5Lexists(file.id, "/coarse", H5P_DEFAULT) > 0 &&
                                   H5Lexists(file.id, "/coarse/box", H5P_DEFAULT) > 0) {
    // A box that grew: the fine level is built at its size before its populations are read
    // (what the resize puts in it is overwritten; the masks come from the checkpoint too).
    std::vector<double> box(6);
    read_exact(file.id, path, "/coarse/box", H5T_NATIVE_DOUBLE, box.data(), box.size());
    refine::RefinedBox b;
    for (int a = 0; a < 3; ++a) b.lo[a] = int(box[a]), b.hi[a] = int(box[3 + a]);
    const auto& now = levels->box();
    for (int a = 0; a < 3; ++a)
      if (b.hi[a] - b.lo[a] != now.hi[a] - now.lo[a]) {
        levels->resize_box(b);
        break;
      }
  }
  auto& fluid = sim.fluid();
  for (int q = 0; q < lattice::d3q19::kQ; ++q)
    read_exact(file.id, path, fmt::format("/fluid/f{:02d}", q), native<T>(), fluid.raw_array(q),
               fluid.raw_elements());
  read_exact(file.id, path, "/fluid/mask", H5T_NATIVE_UINT8, fluid.raw_fluid_bits(),
             fluid.raw_fluid_bytes());
  fluid.restore_raw_steps(std::uint64_t(read_attribute(file.id, path, "lattice_steps")));
  if (auto* levels = sim.levels()) {
    auto& coarse = levels->coarse();
    for (int q = 0; q < lattice::d3q19::kQ; ++q)
      read_exact(file.id, path, fmt::format("/coarse/f{:02d}", q), native<T>(), coarse.raw_array(q),
                 coarse.raw_elements());
    read_exact(file.id, path, "/coarse/mask", H5T_NATIVE_UINT8, coarse.raw_fluid_bits(),
               coarse.raw_fluid_bytes());
    coarse.restore_raw_steps(std::uint64_t(read_attribute(file.id, path, "coarse_lattice_steps")));
  }
  std::vector<double> poses(13 * sim.bodies().size());
  read_exact(file.id, path, "/bodies/poses", H5T_NATIVE_DOUBLE, poses.data(), poses.size());
  for (std::size_t b = 0; b < sim.bodies().size(); ++b)
    sim.bodies()[b].restore_pose(body::pose_from_row(&poses[13 * b]));
  std::vector<std::string> keys;
  h5::Handle group{H5Gopen2(file.id, "/state", H5P_DEFAULT), H5Gclose};
  if (group.id < 0) throw std::runtime_error(fmt::format("{}: no /state", path.string()));
  H5Ovisit2(group.id, H5_INDEX_NAME, H5_ITER_INC, collect, &keys, H5O_INFO_BASIC);
  scene::State state;
  for (const auto& key : keys) state[key] = h5::read_doubles(group.id, path, key);
  sim.loop().restore(state);
  return step;
}

template void write_checkpoint<float>(const fs::path&, scene::Simulation<float>&, std::int64_t);
template void write_checkpoint<double>(const fs::path&, scene::Simulation<double>&, std::int64_t);
template std::int64_t read_checkpoint<float>(const fs::path&, scene::Simulation<float>&);
template std::int64_t read_checkpoint<double>(const fs::path&, scene::Simulation<double>&);
template void write_checkpoint<lattice::Fp16s>(const fs::path&, scene::Simulation<lattice::Fp16s>&,
                                               std::int64_t);
template std::int64_t read_checkpoint<lattice::Fp16s>(const fs::path&,
                                                      scene::Simulation<lattice::Fp16s>&);

}  // namespace settler::run
