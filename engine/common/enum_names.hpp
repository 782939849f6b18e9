// One name table per enum that is read or written as text. Each such enum declares its names
// once, beside its definition, as a function `enum_names(E)` found by argument-dependent lookup:
//   inline const EnumNames<Motion>& enum_names(Motion) {
//     static const EnumNames<Motion> t{{Motion::free, "free"}, {Motion::fixed, "fixed"}};
//     return t;
//   }
// name_of(e), enum_from_name<E>(text, field) and the parameter tables (reading, writing, the
// JSON Schema's "enum") all use that one table, so a name cannot differ between them.
#pragma once

#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common/field_error.hpp"

namespace settler {

template <class E>
class EnumNames {
 public:
  EnumNames(std::initializer_list<std::pair<E, const char*>> names) : names_(names) {}

  // The value's name; a value left out of the table is a programming error.
  const char* name(E e) const {
    for (const auto& [v, n] : names_)
      if (v == e) return n;
    throw std::logic_error("an enum value has no name in its table");
  }
  std::optional<E> find(std::string_view text) const {
    for (const auto& [v, n] : names_)
      if (text == n) return v;
    return std::nullopt;
  }
  std::vector<E> values() const {
    std::vector<E> out;
    for (const auto& [v, n] : names_) out.push_back(v);
    return out;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [v, n] : names_) out.emplace_back(n);
    return out;
  }
  std::string list() const {  // "a, b, c": for messages
    std::string out;
    for (const auto& [v, n] : names_) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
  }

 private:
  std::vector<std::pair<E, const char*>> names_;
};

template <class E>
std::string name_of(E e) {
  return enum_names(e).name(e);
}

// The value named `text`; a FieldError "FIELD: 'text' (allowed: a, b, c)" if there is none.
template <class E>
E enum_from_name(std::string_view text, const std::string& field) {
  const auto& table = enum_names(E{});
  if (const auto v = table.find(text)) return *v;
  throw FieldError(field, fmt::format("'{}' (allowed: {})", text, table.list()));
}

}  // namespace settler
