// libFuzzer harness: the checkpoint reader. At start a real checkpoint of a tiny simulation is
// written; each input is either edits to that file (first byte even: pairs of a 24-bit offset
// and a byte, then an optional truncation) or, first byte odd, a whole file of its own. The
// result must be refused by the seal before HDF5 parses it, or (no edit) restored intact.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "run/checkpoint.hpp"
#include "scene/simulation.hpp"

namespace {

namespace fs = std::filesystem;
fs::path dir;
std::string original;

settler::scene::Scene tiny() {
  settler::scene::Scene s;
  s.name = "fuzz";
  s.shape = {8, 8, 8};
  s.viscosity = 0.1;
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // In memory where there is a tmpfs: the harness writes a file per input.
  const fs::path base =
      fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  dir = base / ("settler-fuzz-checkpoint-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  settler::scene::Simulation<float> sim(tiny());
  for (int i = 0; i < 3; ++i) sim.step();
  settler::run::write_checkpoint(dir / "original.h5", sim, 3);
  std::ifstream in(dir / "original.h5", std::ios::binary);
  original.assign(std::istreambuf_iterator<char>(in), {});
  std::atexit([] { fs::remove_all(dir); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string file = original;
  bool edited = false;
  if (size > 0 && (data[0] & 1)) {
    file.assign(reinterpret_cast<const char*>(data + 1), size - 1);
    edited = true;
  } else {
    std::size_t k = 1;
    for (; k + 4 <= size; k += 4) {
      const std::size_t at =
          (std::size_t(data[k]) << 16 | std::size_t(data[k + 1]) << 8 | data[k + 2]) %
          (file.size() + 1);
      if (at < file.size() && file[at] != char(data[k + 3]))
        file[at] = char(data[k + 3]), edited = true;
    }
    if (k < size && data[k] > 0) {  // a truncation by up to 255 * 256 bytes
      file.resize(file.size() - std::min(file.size(), std::size_t(data[k]) * 256));
      edited = true;
    }
  }
  const fs::path path = dir / "input.h5";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(file.data(), std::streamsize(file.size()));
  }
  const auto problem = settler::run::checkpoint_problem(path);
  if (problem) return 0;  // refused before HDF5 saw it
  if (edited && file != original) {
    std::fprintf(stderr, "a changed checkpoint passed verification\n");
    std::abort();
  }
  // The unchanged file restores (once: building a simulation costs milliseconds, and the same
  // file gives no new coverage).
  static bool restored = false;
  if (!restored) {
    settler::scene::Simulation<float> sim(tiny());
    if (settler::run::read_checkpoint(path, sim) != 3) std::abort();
    restored = true;
  }
  return 0;
}
