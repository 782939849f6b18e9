// Sealed files (see sealed_file.hpp). XXH3 (Debian's libxxhash) hashes at memory speed, so a
// 1 GB checkpoint costs about a tenth of a second to seal or verify.
#include "io/sealed_file.hpp"

#include <xxhash.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace settler::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "settler sealed file v1";

// The hash of everything after the block, and how many bytes the file has.
std::pair<XXH64_hash_t, std::uint64_t> hash_after_block(std::ifstream& in) {
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  in.seekg(std::streamoff(kSealBlockBytes));
  const std::size_t chunk = 256 * 1024;
  std::unique_ptr<char[]> buf(new char[chunk]);  // not zeroed: it is overwritten by each read
  std::uint64_t total = kSealBlockBytes;
  while (in) {
    in.read(buf.get(), std::streamsize(chunk));
    const auto n = std::size_t(in.gcount());
    if (n == 0) break;
    XXH3_64bits_update(st, buf.get(), n);
    total += n;
  }
  const XXH64_hash_t h = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return {h, total};
}

}  // namespace

void seal_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read to seal it", path.string()));
  const auto [hash, bytes] = hash_after_block(in);
  in.close();
  std::string header = fmt::format("{}\nbytes {}\nxxh3-64 {:016x}\n", kMagic, bytes, hash);
  header.resize(kSealBlockBytes, '\0');
  std::fstream out(path, std::ios::binary | std::ios::in | std::ios::out);
  out.write(header.data(), std::streamsize(header.size()));
  out.flush();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write its seal", path.string()));
}

std::optional<std::string> verify_sealed_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be read";
  std::string header(kSealBlockBytes, '\0');
  in.read(header.data(), std::streamsize(header.size()));
  if (in.gcount() != std::streamsize(kSealBlockBytes)) return "shorter than its seal";
  unsigned long long bytes = 0, hash = 0;
  char magic[64] = {};
  if (std::sscanf(header.c_str(), "%63[^\n]\nbytes %llu\nxxh3-64 %llx\n", magic, &bytes, &hash) !=
          3 ||
      std::strcmp(magic, kMagic) != 0)
    return "no seal (not written by this version of settler, or its first block is damaged)";
  // Every byte of the block is part of the seal: the padding must be as written too.
  std::string expected = fmt::format("{}\nbytes {}\nxxh3-64 {:016x}\n", kMagic, bytes, hash);
  expected.resize(kSealBlockBytes, '\0');
  if (expected != header) return "its seal block is damaged";
  const auto [actual, total] = hash_after_block(in);
  if (total != bytes)
    return fmt::format("truncated or extended: {} bytes, sealed with {}", total, bytes);
  if (actual != hash)
    return fmt::format("its contents changed after it was written (hash {:016x}, sealed {:016x})",
                       actual, hash);
  return std::nullopt;
}

}  // namespace settler::io
