// Reading a JSON document strictly: nlohmann's parser lets the last of two equal keys win
// silently, so `{"re": 50, "re": 500}` would run a point nobody wrote. Here a repeated key, a
// number outside double's range and invalid UTF-8 are refused, each naming where.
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

nlohmann::json parse_strict_json(std::string_view text);

}  // namespace settler::io
