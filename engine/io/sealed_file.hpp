// Whole-file checksums for files that are read back to continue work (checkpoints): the file
// is written with a 512-byte HDF5 user block at its start, which HDF5 ignores; sealing writes
// into it a magic line, the file's length and the XXH3-64 hash of every byte after the block.
// Verifying reads the file with plain reads and compares, so a damaged, truncated or foreign
// file is refused before libhdf5's parser ever sees it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace settler::io {

inline constexpr unsigned long kSealBlockBytes = 512;  // the HDF5 user block (a power of 2)

// Seals a closed file whose first kSealBlockBytes are free. Throws naming the file.
void seal_file(const std::filesystem::path& path);

// Nothing if the file is intact; otherwise why not ("truncated: 1234 of 5678 bytes", ...).
std::optional<std::string> verify_sealed_file(const std::filesystem::path& path);

}  // namespace settler::io
