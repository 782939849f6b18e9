// Command-line flags generated from a parameter table (params::Section), the way a LAMMPS fix
// parses its own arguments: each key becomes --key-name (a boolean key a flag), with the
// table's description, default and choices in --help, and its value is read by the table's own
// reader after parsing, so a flag's range and words are the documents' (`settler scene
// two-disk --deq 3` is refused as `sweep.fidelity.deq: 3` is). Used by `scene two-disk`.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/param_table.hpp"

namespace settler::cli {

template <class T>
class TableFlags {
 public:
  // Adds a flag for every key of `table` that reads; `required` keys must be given; `aliases`
  // gives a key's flag names in CLI11's form ("--preset,--fidelity").
  void add(CLI::App* app, const params::Section<T>& table, const T& defaults,
           const std::set<std::string>& required = {},
           const std::map<std::string, std::string>& aliases = {}) {
    tables_.push_back(&table);
    for (const auto& p : table.params()) {
      if (!p.read) continue;
      std::string name = "--" + p.key;
      for (char& c : name)
        if (c == '_') c = '-';
      if (const auto a = aliases.find(p.key); a != aliases.end()) name = a->second;
      const nlohmann::json schema = p.schema(defaults);
      std::string help = schema.value("description", "");
      const auto given = given_;
      const std::string key = p.key;
      CLI::Option* o = nullptr;
      if (schema.value("type", "") == "boolean") {
        o = app->add_flag_callback(
            name, [given, key] { (*given)[key] = "true"; }, help);
      } else {
        o = app->add_option_function<std::string>(
            name, [given, key](const std::string& v) { (*given)[key] = v; }, help);
        if (schema.contains("enum")) {
          std::vector<std::string> choices;  // in the table's order
          for (const auto& c : schema["enum"]) choices.push_back(c.get<std::string>());
          o->check(CLI::IsMember(choices));
        }
        const std::string type = schema.value("type", "");
        if (type == "number" || type == "integer") {
          std::string t = type == "number" ? "FLOAT" : "INT";
          auto bound = [&](const char* a, const char* b) -> std::string {
            return schema.contains(a)   ? schema[a].dump()
                   : schema.contains(b) ? schema[b].dump()
                                        : "";
          };
          const std::string lo = bound("minimum", "exclusiveMinimum");
          const std::string hi = bound("maximum", "exclusiveMaximum");
          if (!lo.empty() && !hi.empty()) t += " in [" + lo + ", " + hi + "]";
          o->type_name(t);
        } else if (!schema.contains("enum")) {
          o->type_name("TEXT");
        }
        if (schema.contains("default") && !required.count(p.key))
          o->default_str(schema["default"].is_string() ? schema["default"].get<std::string>()
                                                       : schema["default"].dump());
      }
      if (required.count(p.key)) o->required();
      types_[p.key] = schema.contains("enum") ? "string" : schema.value("type", "string");
      names_[p.key] = name.substr(0, name.find(','));
    }
  }

  // Reads the given flags into `out`, in the tables' order (a preset before the keys beside it).
  void apply(T& out) const {
    for (const auto* table : tables_)
      for (const auto& p : table->params()) {
        const auto v = given_->find(p.key);
        if (v == given_->end()) continue;
        p.read(value(p.key, v->second), names_.at(p.key), out, {});
      }
  }

  bool given(const std::string& key) const { return given_->count(key) > 0; }

 private:
  nlohmann::json value(const std::string& key, const std::string& text) const {
    const std::string& type = types_.at(key);
    if (type == "boolean") return true;
    if (type == "number" || type == "integer") {
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0')
        throw CLI::ValidationError(names_.at(key), "'" + text + "' is not a number");
      if (type == "integer") {
        const long long n = std::strtoll(text.c_str(), &end, 10);
        if (*end != '\0' || double(n) != x)
          throw CLI::ValidationError(names_.at(key), "'" + text + "' is not a whole number");
        return n;
      }
      return x;
    }
    return text;
  }

  std::vector<const params::Section<T>*> tables_;
  std::shared_ptr<std::map<std::string, std::string>> given_ =
      std::make_shared<std::map<std::string, std::string>>();
  std::map<std::string, std::string> types_, names_;
};

}  // namespace settler::cli
