// The files of one run's directory, each named once (issue 39): what `settler run` writes
// there, and what the daemon, the classifier, the job pages and the report read back.
// scripts/check-layers.sh refuses the file names as literals elsewhere.
#pragma once

#include <filesystem>

namespace settler::io {

struct RunDirectory {
  std::filesystem::path dir;

  std::filesystem::path scene() const { return dir / "scene.json"; }  // the scene as run
  std::filesystem::path result() const { return dir / "result.json"; }
  std::filesystem::path trajectory() const { return dir / "trajectory.h5"; }
  std::filesystem::path trajectory_index() const { return dir / "trajectory.xmf"; }  // ParaView
  std::filesystem::path bodies() const { return dir / "bodies.h5"; }  // the surface meshes
  std::filesystem::path observables() const { return dir / "observables.csv"; }
  std::filesystem::path checkpoint() const { return dir / "checkpoint.h5"; }
  // A checkpoint the worker refused to resume from, kept aside for a post-mortem.
  std::filesystem::path refused_checkpoint() const { return dir / "checkpoint.h5.refused"; }
  std::filesystem::path progress() const { return dir / "progress.json"; }  // the worker's
};

}  // namespace settler::io
