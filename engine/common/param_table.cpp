// The checks behind the parameter tables' keys, and their words (see param_table.hpp).
#include "common/param_table.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace settler::params {

double Units::to_lattice(Quantity q, double x) const {
  if (!si) return x;
  switch (q) {
    case Quantity::none:
      return x;
    case Quantity::length:
      return x / dx;
    case Quantity::position:  // SI x = 0 is the face of the box, lattice 0 (cell i: [i, i+1])
      return x / dx;
    case Quantity::velocity:
      return x * dt / dx;
    case Quantity::rate:
      return x * dt;
    case Quantity::acceleration:
      return x * dt * dt / dx;
    case Quantity::density:
      return x / rho;
  }
  return x;
}

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

std::string Range::allowed() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string text;
  if (has_lo && has_hi && !lo_open && !hi_open)
    text = fmt::format("{:g} to {:g}", lo, hi);
  else if (has_lo && has_hi)
    text = fmt::format("{:g} {} x {} {:g}", lo, lo_open ? "<" : "<=", hi_open ? "<" : "<=", hi);
  else if (has_lo)
    text = fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
  else if (has_hi)
    text = fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
  else
    text = "a finite number";
  return unit.empty() ? text : text + " " + unit;
}

void Range::add_to(json& s) const {
  if (std::isfinite(lo)) s[lo_open ? "exclusiveMinimum" : "minimum"] = lo;
  if (std::isfinite(hi)) s[hi_open ? "exclusiveMaximum" : "maximum"] = hi;
}

std::string field_of(const std::string& path) {
  const auto at = path.find_first_of(".[");
  if (at == std::string::npos) return "";
  return path.substr(path[at] == '.' ? at + 1 : at);
}

void refuse(const std::string& path, const std::string& what) {
  const auto at = path.find_first_of(".[");
  throw FieldError(field_of(path), what, ErrorKind::invalid,
                   at == std::string::npos ? path : path.substr(0, at));
}

double read_number(const json& v, const std::string& path, const Range& r) {
  if (!v.is_number()) refuse(path, "must be a number");
  const double x = v.get<double>();
  if (!r.contains(x)) refuse(path, fmt::format("{} (allowed: {})", v.dump(), r.allowed()));
  if (std::fpclassify(x) == FP_SUBNORMAL)
    refuse(path, fmt::format("{} is below the smallest normal double (write 0)", v.dump()));
  return x;
}

// A whole number: 2 and 2.0 are, 1.5 is refused (never truncated).
std::int64_t read_integer(const json& v, const std::string& path, std::int64_t lo,
                          std::int64_t hi) {
  if (!v.is_number()) refuse(path, "must be an integer");
  const double x = v.get<double>();
  if (!v.is_number_integer() && (!std::isfinite(x) || x != std::floor(x)))
    refuse(path, fmt::format("must be an integer, not {}", v.dump()));
  if (x < double(lo) || x > double(hi) ||
      (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(hi)))
    refuse(path, fmt::format("{} (allowed: {} to {})", v.dump(), lo, hi));
  const std::int64_t n = v.is_number_unsigned()  ? std::int64_t(v.get<std::uint64_t>())
                         : v.is_number_integer() ? v.get<std::int64_t>()
                                                 : std::int64_t(x);
  if (n < lo || n > hi) refuse(path, fmt::format("{} (allowed: {} to {})", v.dump(), lo, hi));
  return n;
}

bool read_boolean(const json& v, const std::string& path) {
  if (!v.is_boolean()) refuse(path, "must be true or false");
  return v.get<bool>();
}

std::string read_text(const json& v, const std::string& path,
                      const std::vector<std::string>& choices) {
  if (!v.is_string()) refuse(path, "must be a string");
  const auto s = v.get<std::string>();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    refuse(path, fmt::format("'{}' (allowed: {})", s, list));
  }
  return s;
}

Eigen::Vector3d read_vec3(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    refuse(path, "must be an array of three numbers");
  Eigen::Vector3d out(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!out.allFinite()) refuse(path, "must be finite");
  return out;
}

void only_keys(const json& v, const std::string& path, const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : v.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::vector<std::string> sorted = allowed;
      std::sort(sorted.begin(), sorted.end());
      std::string list;
      for (const auto& a : sorted) list += (list.empty() ? "" : ", ") + a;
      refuse(path + "." + key, "unknown field (allowed here: " + list + ")");
    }
}

}  // namespace settler::params
