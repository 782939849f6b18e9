// The labels' written forms (see labels.hpp).
#include "analysis/labels.hpp"

#include <fmt/format.h>

#include "common/field_error.hpp"

namespace settler::analysis {

using nlohmann::json;

Pattern Pattern::row(int number) {
  if (number < 1 || number > kRows)
    throw FieldError("pattern", fmt::format("{} is not a row of Table C1 (1..{})", number, kRows));
  Pattern p;
  p.number_ = number;
  return p;
}

std::string Pattern::text() const {
  return classified() ? std::to_string(number_) : std::string(kUnclassified);
}

std::string text_of(const ContactLabel& c) {
  return c ? name_of(*c) : std::string(kUnclassified);
}

json to_json(Pattern p) {
  return p.classified() ? json(p.number()) : json(kUnclassified);
}

json to_json(const ContactLabel& c) {
  return text_of(c);
}

Pattern pattern_from_json(const json& v, const std::string& field) {
  if (v.is_null() || (v.is_string() && v == kUnclassified)) return {};
  if (v.is_number_integer() || (v.is_number() && v.get<double>() == int(v.get<double>()))) {
    const int n = int(v.get<double>());
    if (n >= 1 && n <= Pattern::kRows) return Pattern::row(n);
  }
  throw FieldError(field, fmt::format("{} is not a pattern (1..{} or {})", v.dump(), Pattern::kRows,
                                      kUnclassified));
}

ContactLabel contact_from_json(const json& v, const std::string& field) {
  if (v.is_null()) return std::nullopt;
  if (!v.is_string()) throw FieldError(field, fmt::format("{} is not a contact regime", v.dump()));
  return contact_from_text(v.get<std::string>(), field);
}

Pattern pattern_from_text(const std::string& s, const std::string& field) {
  if (s.empty() || s == kUnclassified) return {};
  int n = 0;
  std::size_t used = 0;
  try {
    n = std::stoi(s, &used);
  } catch (const std::logic_error&) {  // not a number, or out of int's range
    used = 0;
  }
  if (used == 0 || used != s.size() || n < 1 || n > Pattern::kRows)
    throw FieldError(field, fmt::format("'{}' is not a pattern (1..{} or {})", s, Pattern::kRows,
                                        kUnclassified));
  return Pattern::row(n);
}

ContactLabel contact_from_text(const std::string& s, const std::string& field) {
  if (s.empty() || s == kUnclassified) return std::nullopt;
  return enum_from_name<ContactRegime>(s, field);
}

}  // namespace settler::analysis
