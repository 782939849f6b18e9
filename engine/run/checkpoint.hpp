// Checkpoints of a running simulation: one HDF5 file with the fluid exactly as it is in memory
// (the 19 population arrays in their storage precision, the fluid mask, the step count), every
// body's pose and velocities, and the memory of each effect (the force averaging's last force,
// the impulse reservoir, the coupler's last geometry, the contact normals) plus the lattice
// time, so that a run resumed from it continues bit for bit. Written to a temporary name and
// renamed: a crash leaves the previous checkpoint intact. Every dataset carries HDF5's Fletcher-32
// checksum and the whole file a seal (io/sealed_file.hpp) that is verified before HDF5 opens it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "scene/simulation.hpp"

namespace settler::run {

// A checkpoint that is not what was written: damaged, truncated, or without a seal.
struct CheckpointDamaged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Nothing if the checkpoint at `path` verifies; otherwise why not.
std::optional<std::string> checkpoint_problem(const std::filesystem::path& path);

// The identity of the scene a checkpoint was written for (under the seal): the hash of its
// canonical JSON less every value a default scene has (so a key added later, at its default,
// leaves the identity of a scene written before it as it was), as result.json's scene_hash. A
// job's checkpoint copied into another job's directory was resumed there and stored with the
// wrong labels (issue 38); checkpoints written before it carry none (nothing).
std::string scene_identity(const scene::Scene& s);
std::string scene_identity_of(const nlohmann::json& written);  // of a written scene document
std::optional<std::string> checkpoint_scene(const std::filesystem::path& path);

template <class T>
void write_checkpoint(const std::filesystem::path& path, scene::Simulation<T>& sim,
                      std::int64_t step);

// Restores into a simulation built from the same scene; returns the step it was taken at.
// Throws CheckpointDamaged if the file fails verification (before HDF5 reads any of it), and
// std::runtime_error naming the file and what does not match otherwise.
template <class T>
std::int64_t read_checkpoint(const std::filesystem::path& path, scene::Simulation<T>& sim);

}  // namespace settler::run
