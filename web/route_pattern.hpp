// Route patterns matched in linear time. A pattern is a path whose segments are literal text,
// `{name}` (one whole segment, non-empty, no '/') or, last, `{name...}` (the rest of the path,
// non-empty, '/' allowed). It replaced std::regex, whose recursive matcher overflowed the stack
// of a server thread on a long path segment (issue 38): client input never reaches a
// backtracking matcher here, and a match costs one pass over the path.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace settler::web {

class RoutePattern {
 public:
  // Throws std::invalid_argument for a malformed pattern (a programming error).
  explicit RoutePattern(std::string_view pattern);

  // The captures ([0] the whole path, then one per placeholder), or nothing when `path` does not
  // match the pattern whole.
  std::optional<std::vector<std::string>> match(std::string_view path) const;

  const std::string& text() const { return text_; }

 private:
  struct Segment {
    enum Kind { kLiteral, kOne, kRest } kind = kLiteral;
    std::string literal;
  };
  std::string text_;
  std::vector<Segment> segments_;  // split at '/', the leading one dropped
};

}  // namespace settler::web
