// The two labels of a point of the phase diagram as types, each with its one written form:
// a falling pattern (Table C1's row 1..10, or none decided) and a contact regime (Figure 20b's
// four, or none decided). Everything that stores, reads, compares or shows a label goes
// through these, so "unclassified" and the regime names are spelled in this file alone
// (scripts/check-layers.sh refuses them as literals elsewhere).
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/enum_names.hpp"

namespace settler::analysis {

// The one spelling of a label not decided (a pattern or a contact regime).
inline constexpr const char* kUnclassified = "unclassified";

// Figure 20b's four contact regimes, with their one name table.
enum class ContactRegime { enduring, multiple, single, none };
inline const EnumNames<ContactRegime>& enum_names(ContactRegime) {
  static const EnumNames<ContactRegime> t{{ContactRegime::enduring, "enduring"},
                                          {ContactRegime::multiple, "multiple"},
                                          {ContactRegime::single, "single"},
                                          {ContactRegime::none, "none"}};
  return t;
}

// A falling pattern: a row of Table C1 (1..10) or none decided. Written as the row's number,
// or kUnclassified.
class Pattern {
 public:
  static constexpr int kRows = 10;
  Pattern() = default;  // not decided
  // Row 1..10; anything else is refused (std::invalid_argument).
  static Pattern row(int number);
  bool classified() const { return number_ > 0; }
  int number() const { return number_; }  // 1..10; 0 when not decided
  std::string text() const;               // "3", or kUnclassified
  friend bool operator==(Pattern, Pattern) = default;

 private:
  int number_ = 0;
};

// A contact regime or none decided.
using ContactLabel = std::optional<ContactRegime>;
std::string text_of(const ContactLabel& c);  // the regime's name, or kUnclassified

// The written forms: a pattern as 1..10 or "unclassified", a contact regime as its name or
// "unclassified". Reading refuses anything else (std::invalid_argument naming `field`); a
// missing or null value reads as not decided.
nlohmann::json to_json(Pattern p);
nlohmann::json to_json(const ContactLabel& c);
Pattern pattern_from_json(const nlohmann::json& v, const std::string& field = "pattern");
ContactLabel contact_from_json(const nlohmann::json& v,
                               const std::string& field = "contact_regime");
// The same from text, as a CSV cell holds them ("" not decided).
Pattern pattern_from_text(const std::string& s, const std::string& field = "pattern");
ContactLabel contact_from_text(const std::string& s, const std::string& field = "contact_regime");

}  // namespace settler::analysis
