// Parameter tables (issue 18): each key of a JSON document section is declared once, bound to the
// member of the struct it fills, with its type, its range or enum names, and its description.
// Reading (with messages that name the key's path and what is allowed), writing, and the JSON
// Schema (schema/*.schema.json is generated from these tables, and a test keeps the committed
// files equal to them) all come from that one declaration; a key's default is the struct
// member's initial value, so it too is written once.
//
//   Section<Contacts> contacts("Near-contact forces.");
//   contacts.boolean("lubrication", &Contacts::lubrication, "the lubrication correction")
//           .number("restitution", &Contacts::restitution, Range::above(0).up_to(1), "e_d");
//
// A key that needs its own reading (an orientation that is a quaternion or an axis and an angle)
// is declared with `custom`, giving its schema and its reader and writer.
#pragma once

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/enum_names.hpp"
#include "common/field_error.hpp"

namespace settler::params {

using nlohmann::json;

// What a number measures, for documents written in SI units (converted to lattice units on
// reading, paper Appendix B); `none` for numbers that have no unit or are always in lattice units.
enum class Quantity { none, length, position, velocity, rate, acceleration, density };

// The units of the document being read: identity for lattice documents.
struct Units {
  bool si = false;
  double dx = 1, dt = 1, rho = 1;  // metres per cell, seconds per step, fluid kg/m^3
  double to_lattice(Quantity q, double x) const;
};

// The values a number may take, with the words shown in messages and the schema.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string unit;  // after the values: "cells per step", "m^2/s"

  static Range any() { return {}; }
  static Range between(double lo, double hi) { return {lo, hi, false, false, ""}; }
  static Range above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, false, ""};
  }
  Range up_to(double h) const { return Range{lo, h, lo_open, false, unit}; }
  Range in(std::string u) const { return Range{lo, hi, lo_open, hi_open, std::move(u)}; }

  bool contains(double x) const;
  std::string allowed() const;  // "0.001 to 1 cells per step", "> 0", "0 < x <= 1"
  void add_to(json& schema) const;
};

// Refuses with a FieldError: `path` is "DOCUMENT.FIELD..." ("scene.fidelity.collision"); the
// error's field is the part after the document's name.
[[noreturn]] void refuse(const std::string& path, const std::string& what);
std::string field_of(const std::string& path);  // "scene.fidelity.x" -> "fidelity.x"

// The checks behind each kind of key, shared by the tables.
double read_number(const json& v, const std::string& path, const Range& r);
std::int64_t read_integer(const json& v, const std::string& path, std::int64_t lo, std::int64_t hi);
bool read_boolean(const json& v, const std::string& path);
std::string read_text(const json& v, const std::string& path,
                      const std::vector<std::string>& choices = {});
Eigen::Vector3d read_vec3(const json& v, const std::string& path);
// Refuses every key of `v` not in `allowed`, naming the ones allowed.
void only_keys(const json& v, const std::string& path, const std::vector<std::string>& allowed);

template <class T>
struct Param {
  using Reader = std::function<void(const json&, const std::string&, T&, const Units&)>;
  using Writer = std::function<json(const T&)>;
  using Schema = std::function<json(const T&)>;
  Param(std::string k, bool req, Reader r, Writer w, Schema s)
      : key(std::move(k)),
        required(req),
        read(std::move(r)),
        write(std::move(w)),
        schema(std::move(s)) {}

  std::string key;
  bool required = false;
  // Reads the key's value into the struct; null: the section's owner reads it itself.
  std::function<void(const json& value, const std::string& path, T&, const Units&)> read;
  std::function<json(const T&)> write;            // null: not written
  std::function<json(const T& defaults)> schema;  // the key's JSON Schema
  // Tags read by the owners of documents built from several tables (a two-disk job's identity,
  // scene/two_disk_knobs.hpp): whether the key is part of the identity; whether it is a
  // fidelity knob (left out when one point is compared across fidelities); and the value a
  // record written before the key existed is read as, frozen, which is also the value that
  // leaves the key out of the identity, so adding a knob moves no stored key.
  bool identity = true;
  bool fidelity = false;
  std::optional<json> baseline;
};

template <class T>
class Section {
 public:
  explicit Section(std::string description = "") : description_(std::move(description)) {}

  // Each builder binds the key to what `at` reaches in the struct: a member pointer
  // (&Contacts::restitution) or a generic lambda for a deeper member
  // ([](auto& b) -> auto& { return b.initial.position; }).
  template <class A>
  Section& number(const char* key, A at, Range r, std::string description,
                  Quantity q = Quantity::none) {
    using M = std::decay_t<decltype(std::invoke(at, std::declval<T&>()))>;
    return add({key, false,
                [at, r, q](const json& v, const std::string& path, T& t, const Units& u) {
                  std::invoke(at, t) = M(u.to_lattice(q, read_number(v, path, r)));
                },
                [at](const T& t) { return json(std::invoke(at, t)); },
                [at, r, description](const T& d) {
                  json s = {{"type", "number"}, {"default", std::invoke(at, d)}};
                  r.add_to(s);
                  const std::string words = description.empty() ? r.unit
                                            : r.unit.empty()    ? description
                                                                : description + " (" + r.unit + ")";
                  if (!words.empty()) s["description"] = words;
                  return s;
                }});
  }

  template <class A>
  Section& integer(const char* key, A at, std::int64_t lo, std::int64_t hi,
                   std::string description) {
    using I = std::decay_t<decltype(std::invoke(at, std::declval<T&>()))>;
    return add({key, false,
                [at, lo, hi](const json& v, const std::string& path, T& t, const Units&) {
                  std::invoke(at, t) = I(read_integer(v, path, lo, hi));
                },
                [at](const T& t) { return json(std::invoke(at, t)); },
                [at, lo, hi, description](const T& d) {
                  json s = {{"type", "integer"}, {"minimum", lo}, {"default", std::invoke(at, d)}};
                  if (hi < (std::int64_t(1) << 40)) s["maximum"] = hi;
                  if (!description.empty()) s["description"] = description;
                  return s;
                }});
  }

  template <class A>
  Section& boolean(const char* key, A at, std::string description) {
    return add({key, false,
                [at](const json& v, const std::string& path, T& t, const Units&) {
                  std::invoke(at, t) = read_boolean(v, path);
                },
                [at](const T& t) { return json(bool(std::invoke(at, t))); },
                [at, description](const T& d) {
                  json s = {{"type", "boolean"}, {"default", bool(std::invoke(at, d))}};
                  if (!description.empty()) s["description"] = description;
                  return s;
                }});
  }

  // A string; `choices` given: one of them (for names that are not an enum's).
  template <class A>
  Section& text(const char* key, A at, std::string description,
                std::vector<std::string> choices = {}) {
    return add({key, false,
                [at, choices](const json& v, const std::string& path, T& t, const Units&) {
                  std::invoke(at, t) = read_text(v, path, choices);
                },
                [at](const T& t) { return json(std::invoke(at, t)); },
                [at, description, choices](const T& d) {
                  json s = choices.empty() ? json{{"type", "string"}} : json{{"enum", choices}};
                  if (!choices.empty()) s["default"] = std::invoke(at, d);
                  if (!description.empty()) s["description"] = description;
                  return s;
                }});
  }

  // An enum, by the names of its one table (common/enum_names.hpp).
  template <class A>
  Section& choice(const char* key, A at, std::string description) {
    using E = std::decay_t<decltype(std::invoke(at, std::declval<T&>()))>;
    return add(
        {key, false,
         [at](const json& v, const std::string& path, T& t, const Units&) {
           const std::string name = read_text(v, path);
           const auto e = enum_names(E{}).find(name);
           if (!e) refuse(path, fmt::format("'{}' (allowed: {})", name, enum_names(E{}).list()));
           std::invoke(at, t) = *e;
         },
         [at](const T& t) { return json(name_of(std::invoke(at, t))); },
         [at, description](const T& d) {
           json s = {{"enum", enum_names(E{}).names()}, {"default", name_of(std::invoke(at, d))}};
           if (!description.empty()) s["description"] = description;
           return s;
         }});
  }

  template <class A>
  Section& vec3(const char* key, A at, std::string description, Quantity q = Quantity::none) {
    return add({key, false,
                [at, q](const json& v, const std::string& path, T& t, const Units& u) {
                  const Eigen::Vector3d x = read_vec3(v, path);
                  for (int k = 0; k < 3; ++k) std::invoke(at, t)[k] = u.to_lattice(q, x[k]);
                },
                [at](const T& t) {
                  const auto& v = std::invoke(at, t);
                  return json::array({v.x(), v.y(), v.z()});
                },
                [at, description](const T& d) {
                  const auto& v = std::invoke(at, d);
                  json s = {{"type", "array"},
                            {"items", {{"type", "number"}}},
                            {"minItems", 3},
                            {"maxItems", 3},
                            {"default", json::array({v.x(), v.y(), v.z()})}};
                  if (!description.empty()) s["description"] = description;
                  return s;
                }});
  }

  // A nested object read by its own table, into what `at` reaches (a member, or the struct
  // itself: a group of keys of T under one name, as "run": {"steps"}).
  template <class U, class A>
  Section& object(const char* key, A at, const Section<U>& sub) {
    return add({key, false,
                [at, &sub](const json& v, const std::string& path, T& t, const Units& u) {
                  sub.read(v, path, std::invoke(at, t), u);
                },
                [at, &sub](const T& t) { return sub.write(std::invoke(at, t)); },
                [at, &sub](const T& d) { return sub.schema(std::invoke(at, d)); }});
  }
  Section& group(const char* key, const Section<T>& sub) {
    return object(
        key, [](auto& t) -> auto& { return t; }, sub);
  }

  Section& custom(Param<T> p) { return add(std::move(p)); }

  // Tags of the key declared last, or of the key `select` names (Param's tags).
  Section& select(const std::string& key) {
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].key == key) return cursor_ = i, *this;
    throw std::logic_error("no key " + key + " to tag");
  }
  Section& fidelity_knob() { return last().fidelity = true, *this; }
  Section& not_identity() { return last().identity = false, *this; }
  Section& baseline(json v) { return last().baseline = std::move(v), *this; }
  // Runs `after` on the struct each time the key is read (a key that, given, turns off a rule
  // that would otherwise choose its value).
  Section& after_read(std::function<void(T&)> after) {
    Param<T>& p = last();
    p.read = [r = p.read, after](const json& v, const std::string& path, T& t, const Units& u) {
      r(v, path, t, u);
      after(t);
    };
    return *this;
  }

  // Every key of `sub` (with its tags) as a key of this section, reaching the struct `sub`
  // fills through `at`: the sweep's top-level release keys fill its base job's parameters.
  template <class U, class A>
  Section& lift(const Section<U>& sub, A at) {
    for (const Param<U>& p : sub.params()) {
      Param<T> q{p.key, p.required, nullptr, nullptr, nullptr};
      q.identity = p.identity, q.fidelity = p.fidelity, q.baseline = p.baseline;
      if (p.read)
        q.read = [r = p.read, at](const json& v, const std::string& path, T& t, const Units& u) {
          r(v, path, std::invoke(at, t), u);
        };
      if (p.write) q.write = [w = p.write, at](const T& t) { return w(std::invoke(at, t)); };
      q.schema = [sc = p.schema, at](const T& d) { return sc(std::invoke(at, d)); };
      add(std::move(q));
    }
    return *this;
  }

  // Merges `extra` into the key's schema (a null value removes that schema key).
  Section& describe(const std::string& key, json extra) {
    for (auto& p : params_)
      if (p.key == key)
        p.schema = [inner = p.schema, extra](const T& d) {
          json s = inner(d);
          for (const auto& [k, v] : extra.items())
            if (v.is_null())
              s.erase(k);
            else
              s[k] = v;
          return s;
        };
    return *this;
  }

  // The key must be given (a message "missing" names it).
  Section& require(const std::string& key) {
    for (auto& p : params_)
      if (p.key == key) p.required = true;
    return *this;
  }

  // Reads `j` (the section's JSON, at `path`) into `out`, which holds the defaults: keys
  // absent keep them. Refuses keys the table does not declare, and missing required ones.
  void read(const json& j, const std::string& path, T& out, const Units& u = {}) const {
    if (!j.is_object()) refuse(path, "must be an object");
    only_keys(j, path, keys());
    for (const auto& p : params_) {
      const std::string at = path + "." + p.key;
      if (!j.contains(p.key)) {
        if (p.required) refuse(at, "missing");
        continue;
      }
      if (p.read) p.read(j.at(p.key), at, out, u);
    }
  }

  json write(const T& v) const {
    json j = json::object();
    for (const auto& p : params_)
      if (p.write)
        if (json w = p.write(v); !w.is_null()) j[p.key] = std::move(w);  // null: not written
    return j;
  }

  json schema(const T& defaults = T{}) const {
    json props = json::object();
    json required = json::array();
    for (const auto& p : params_) {
      props[p.key] = p.schema(defaults);
      if (p.required) {
        required.push_back(p.key);
        props[p.key].erase("default");
      }
    }
    json s = {{"type", "object"}, {"additionalProperties", false}, {"properties", props}};
    if (!required.empty()) s["required"] = required;
    if (!description_.empty()) s["description"] = description_;
    return s;
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& p : params_) out.push_back(p.key);
    return out;
  }
  const std::vector<Param<T>>& params() const { return params_; }

 private:
  Section& add(Param<T> p) {
    params_.push_back(std::move(p));
    cursor_ = params_.size() - 1;
    return *this;
  }
  Param<T>& last() {
    if (params_.empty()) throw std::logic_error("a tag before any key");
    return params_[cursor_];
  }
  std::string description_;
  std::vector<Param<T>> params_;
  std::size_t cursor_ = 0;  // the key tags apply to
};

}  // namespace settler::params
