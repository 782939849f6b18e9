// Reading a JSON document strictly: nlohmann's parser lets the last of two equal keys win
// silently, so `{"re": 50, "re": 500}` would run a point nobody wrote. Here a repeated key, a
// number outside double's range, invalid UTF-8 and nesting deeper than kMaxJsonDepth are refused,
// each naming where. (The depth limit: a body of 100 000 nested objects crashed the daemon in a
// recursive copy after parsing, issue 38; no document settler reads is deeper than ~6.)
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace settler::io {

// Thrown for a document that is not accepted; `field` is the JSON path of the problem
// ("fidelity.deq", "re[1]") when there is one, "" for a syntax error.
struct JsonDocumentError : std::invalid_argument {
  JsonDocumentError(const std::string& message, std::string field)
      : std::invalid_argument(message), field(std::move(field)) {}
  std::string field;
};

inline constexpr std::size_t kMaxJsonDepth = 64;

nlohmann::json parse_strict_json(std::string_view text);

}  // namespace settler::io
