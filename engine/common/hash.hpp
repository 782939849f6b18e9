// A short, stable name for a text: 16 hex digits of its 64-bit FNV-1a hash. A job's key (its
// parameters) and a result's scene_hash (the scene as run) are this.
#pragma once

#include <cstdint>
#include <string>

#include <fmt/format.h>

namespace settler {

inline std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

}  // namespace settler
