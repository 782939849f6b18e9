// Linear-time route matching (see route_pattern.hpp).
#include "route_pattern.hpp"

#include <stdexcept>

namespace settler::web {

namespace {

std::vector<std::string_view> split(std::string_view path) {
  std::vector<std::string_view> parts;
  std::size_t at = 1;  // past the leading '/'
  while (true) {
    const std::size_t slash = path.find('/', at);
    parts.push_back(path.substr(at, slash == std::string_view::npos ? slash : slash - at));
    if (slash == std::string_view::npos) return parts;
    at = slash + 1;
  }
}

bool is_placeholder(std::string_view s) {
  return s.size() >= 2 && s.front() == '{' && s.back() == '}';
}

}  // namespace

RoutePattern::RoutePattern(std::string_view pattern) : text_(pattern) {
  if (pattern.empty() || pattern.front() != '/')
    throw std::invalid_argument("route pattern must start with '/': " + text_);
  const auto parts = split(pattern);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Segment s;
    if (is_placeholder(parts[i])) {
      const bool rest = parts[i].size() > 5 && parts[i].substr(parts[i].size() - 4) == "...}";
      if (rest && i + 1 != parts.size())
        throw std::invalid_argument("route pattern: {name...} must come last: " + text_);
      s.kind = rest ? Segment::kRest : Segment::kOne;
    } else {
      if (parts[i].find_first_of("{}") != std::string_view::npos)
        throw std::invalid_argument("route pattern: a placeholder must be a whole segment: " +
                                    text_);
      s.literal = std::string(parts[i]);
    }
    segments_.push_back(std::move(s));
  }
}

std::optional<std::vector<std::string>> RoutePattern::match(std::string_view path) const {
  if (path.empty() || path.front() != '/') return std::nullopt;
  std::vector<std::string> captures{std::string(path)};
  std::size_t at = 1;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (at > path.size()) return std::nullopt;  // the path ended a segment early
    if (s.kind == Segment::kRest) {
      if (at == path.size()) return std::nullopt;
      captures.emplace_back(path.substr(at));
      return captures;
    }
    const std::size_t slash = path.find('/', at);
    const std::size_t end = slash == std::string_view::npos ? path.size() : slash;
    const std::string_view part = path.substr(at, end - at);
    if (s.kind == Segment::kOne) {
      if (part.empty()) return std::nullopt;
      captures.emplace_back(part);
    } else if (part != s.literal) {
      return std::nullopt;
    }
    const bool last = i + 1 == segments_.size();
    if (last) return slash == std::string_view::npos ? std::optional(captures) : std::nullopt;
    if (slash == std::string_view::npos) return std::nullopt;
    at = slash + 1;
  }
  return std::nullopt;
}

}  // namespace settler::web
