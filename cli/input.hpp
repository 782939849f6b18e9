// What the verbs read from a user, read strictly: JSON documents (repeated keys, numbers past
// double's range and invalid UTF-8 refused, naming the file and the field) and whole-number
// options (never saturated or truncated: 99999999999999999999 is refused, not INT64_MAX).
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace settler::cli {

// Documents over this size are refused unread (a sweep of the largest grid is ~1 MB).
inline constexpr std::size_t kMaxDocumentBytes = 16u << 20;
nlohmann::json read_json_document(const std::string& path);

CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi);

}  // namespace settler::cli
