// result.json to and from its type (see run_record.hpp): every key of the record is spelled here.
#include "run/run_record.hpp"

#include <fstream>
#include <set>

#include "common/field_error.hpp"
#include "io/atomic_file.hpp"
#include "io/run_directory.hpp"

namespace settler::run {

using nlohmann::json;

namespace {

// Takes the record's keys out of a copy of the document one by one, checking each one's type,
// so that what is left at the end is what this build does not know.
class KeyReader {
 public:
  explicit KeyReader(const json& j) : rest_(j) {
    if (!j.is_object()) throw FieldError("", "a run record is a JSON object");
  }

  std::optional<json> any(const char* key) {
    const auto it = rest_.find(key);
    if (it == rest_.end()) return std::nullopt;
    json v = std::move(*it);
    rest_.erase(it);
    return v;
  }
  // A value of the given kind. Null reads as absent: a key that is always written (null where
  // there is none) where `always_written`; else it is left among the unknown keys, so that it is
  // written back as it was (a number that was not finite is written null).
  template <class T>
  std::optional<T> typed(const char* key, bool always_written = false) {
    auto v = any(key);
    if (!v) return std::nullopt;
    if (v->is_null()) {
      if (!always_written) rest_[key] = nullptr;
      return std::nullopt;
    }
    if constexpr (std::is_same_v<T, std::string>) {
      if (!v->is_string()) throw FieldError(key, "expected a string");
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v->is_boolean()) throw FieldError(key, "expected true or false");
    } else if constexpr (std::is_integral_v<T>) {
      if (!v->is_number_integer()) throw FieldError(key, "expected an integer");
    } else {
      if (!v->is_number()) throw FieldError(key, "expected a number");
    }
    return v->get<T>();
  }
  std::optional<body::Vec3> vector(const char* key) {
    auto v = any(key);
    if (!v) return std::nullopt;
    if (!v->is_array() || v->size() != 3) throw FieldError(key, "expected three numbers");
    for (const auto& x : *v)
      if (!x.is_number() && !x.is_null()) throw FieldError(key, "expected three numbers");
    if (!(*v)[0].is_number() || !(*v)[1].is_number() || !(*v)[2].is_number()) {
      rest_[key] = std::move(*v);  // a vector that was not finite: kept as written
      return std::nullopt;
    }
    return body::Vec3((*v)[0].get<double>(), (*v)[1].get<double>(), (*v)[2].get<double>());
  }
  json rest() && { return std::move(rest_); }

 private:
  json rest_;
};

template <class T>
void put(json& j, const char* key, const std::optional<T>& v) {
  if (v) j[key] = *v;
}
void put(json& j, const char* key, const std::optional<body::Vec3>& v) {
  if (v) j[key] = {v->x(), v->y(), v->z()};
}
template <class T>
json or_null(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

// The classification's confidence for one label (null where it has none).
std::optional<double> confidence_of(const json& classification, const char* label) {
  const auto c = classification.find("confidence");
  if (c == classification.end() || !c->is_object()) return std::nullopt;
  const auto v = c->find(label);
  return v != c->end() && v->is_number() ? std::optional<double>(v->get<double>()) : std::nullopt;
}

// A label no table knows (another build's) reads as not decided.
analysis::Pattern lenient_pattern(const json& v) {
  try {
    return analysis::pattern_from_json(v);
  } catch (const std::invalid_argument&) {
    return {};
  }
}
analysis::ContactLabel lenient_contact(const json& v) {
  try {
    return analysis::contact_from_json(v);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

CodeVersion code_from_json(const json& j) {
  if (!j.is_object()) throw FieldError("code", "expected an object");
  CodeVersion c;
  c.other = j;
  for (auto [key, field] : {std::pair{"version", &c.version}, std::pair{"commit", &c.commit},
                            std::pair{"simd_target", &c.simd_target}}) {
    const auto v = j.find(key);
    if (v == j.end()) continue;
    if (!v->is_string()) throw FieldError(std::string("code.") + key, "expected a string");
    *field = v->get<std::string>();
    c.other.erase(key);
  }
  return c;
}

json code_to_json(const CodeVersion& c) {
  json j = c.other.is_object() ? c.other : json::object();
  put(j, "version", c.version);
  put(j, "commit", c.commit);
  put(j, "simd_target", c.simd_target);
  return j;
}

// The plain members, one line each: read and written through the same table, so the two
// cannot drift apart. `always` keys are written null where there is none.
struct StringKey {
  const char* key;
  std::optional<std::string> RunRecord::*member;
};
constexpr StringKey kStrings[] = {{"scene", &RunRecord::scene},
                                  {"scene_hash", &RunRecord::scene_hash},
                                  {"precision", &RunRecord::precision},
                                  {"re_method", &RunRecord::re_method}};
struct IntegerKey {
  const char* key;
  std::optional<std::int64_t> RunRecord::*member;
  bool always;
};
constexpr IntegerKey kIntegers[] = {{"steps", &RunRecord::steps, false},
                                    {"steps_requested", &RunRecord::steps_requested, false},
                                    {"cells", &RunRecord::cells, false},
                                    {"resumed_from", &RunRecord::resumed_from, true}};
struct NumberKey {
  const char* key;
  std::optional<double> RunRecord::*member;
  bool always;
};
constexpr NumberKey kNumbers[] = {{"seconds", &RunRecord::seconds, false},
                                  {"mlups", &RunRecord::mlups, false},
                                  {"mass_drift", &RunRecord::mass_drift, false},
                                  {"re_measured", &RunRecord::re_measured, true},
                                  {"settling_speed", &RunRecord::settling_speed, true}};
struct VectorKey {
  const char* key;
  std::optional<body::Vec3> RunRecord::*member;
};
constexpr VectorKey kVectors[] = {{"gravity_used", &RunRecord::gravity_used},
                                  {"gravity_window_mean", &RunRecord::gravity_window_mean}};
struct ReportKey {
  const char* key;
  std::optional<json> RunRecord::*member;
};
constexpr ReportKey kReports[] = {{"parameters", &RunRecord::parameters},
                                  {"until_settled", &RunRecord::until_settled},
                                  {"checkpoint_rejected", &RunRecord::checkpoint_rejected},
                                  {"checkpoints_rejected", &RunRecord::checkpoints_rejected},
                                  {"effects", &RunRecord::effects},
                                  {"stability", &RunRecord::stability},
                                  {"diverged_at", &RunRecord::diverged_at},
                                  {"si_frame", &RunRecord::si_frame},
                                  {"si", &RunRecord::si},
                                  {"flow", &RunRecord::flow}};

}  // namespace

RunLabels RunLabels::of_classification(json c) {
  RunLabels l;
  if (!c.is_object()) c = json::object();
  l.pattern = lenient_pattern(c.value("pattern", json()));
  l.contact = lenient_contact(c.value("contact_regime", json()));
  if (c.contains("pattern_name") && c["pattern_name"].is_string())
    l.pattern_name = c["pattern_name"].get<std::string>();
  if (c.contains("features")) l.features = c["features"];
  c.erase("features");
  l.classification = std::move(c);
  return l;
}

RunLabels RunLabels::undecided(const std::string& reason) {
  RunLabels l;
  l.classification = {{"reason", reason}};
  return l;
}

int RunLabels::classifier_version() const {
  const auto v = classification.find("classifier_version");
  return v != classification.end() && v->is_number_integer() ? v->get<int>() : 0;
}

std::optional<double> RunLabels::pattern_confidence() const {
  return confidence_of(classification, "pattern");
}

std::optional<double> RunLabels::contact_confidence() const {
  return confidence_of(classification, "contact_regime");
}

json RunRecord::all_checkpoint_rejections() const {
  if (checkpoints_rejected && checkpoints_rejected->is_array()) return *checkpoints_rejected;
  if (checkpoint_rejected && checkpoint_rejected->is_object())
    return json::array({*checkpoint_rejected});
  return json::array();
}

json to_json(const RunRecord& r) {
  json j = r.other;
  j["status"] = name_of(r.status);
  j["message"] = r.message;
  for (const auto& k : kStrings) put(j, k.key, r.*k.member);
  for (const auto& k : kIntegers)
    if (k.always || r.*k.member) j[k.key] = or_null(r.*k.member);
  for (const auto& k : kNumbers)
    if (k.always || r.*k.member) j[k.key] = or_null(r.*k.member);
  for (const auto& k : kVectors) put(j, k.key, r.*k.member);
  for (const auto& k : kReports) put(j, k.key, r.*k.member);
  if (r.code) j["code"] = code_to_json(*r.code);
  if (r.reynolds) {
    put(j, "re_target", r.reynolds->target);
    put(j, "re_tolerance", r.reynolds->tolerance);
    j["re_on_target"] = or_null(r.reynolds->on_target);
  }
  if (r.labels.written) {
    j["pattern"] = r.labels.pattern_as_written.value_or(analysis::to_json(r.labels.pattern));
    j["contact_regime"] = r.labels.contact_as_written.value_or(analysis::to_json(r.labels.contact));
  }
  put(j, "pattern_name", r.labels.pattern_name);
  put(j, "features", r.labels.features);
  if (!r.labels.classification.empty()) j["classification"] = r.labels.classification;
  return j;
}

RunRecord run_record_from_json(const json& j) {
  KeyReader k(j);
  RunRecord r;
  const auto status = k.typed<std::string>("status");
  if (!status) throw FieldError("status", "missing: a run record says how its run ended");
  r.status = enum_from_name<RunStatus>(*status, "status");
  r.message = k.typed<std::string>("message").value_or("");
  for (const auto& key : kStrings) r.*key.member = k.typed<std::string>(key.key);
  for (const auto& key : kIntegers) r.*key.member = k.typed<std::int64_t>(key.key, key.always);
  for (const auto& key : kNumbers) r.*key.member = k.typed<double>(key.key, key.always);
  for (const auto& key : kVectors) r.*key.member = k.vector(key.key);
  for (const auto& key : kReports) r.*key.member = k.any(key.key);
  if (auto c = k.any("code")) r.code = code_from_json(*c);
  const bool aimed =
      j.contains("re_target") || j.contains("re_tolerance") || j.contains("re_on_target");
  ReynoldsTarget t{k.typed<double>("re_target"), k.typed<double>("re_tolerance"),
                   k.typed<bool>("re_on_target", true)};
  if (aimed) r.reynolds = t;
  const auto pattern = k.any("pattern"), contact = k.any("contact_regime");
  r.labels.written = pattern || contact;
  r.labels.pattern = lenient_pattern(pattern.value_or(json()));
  r.labels.contact = lenient_contact(contact.value_or(json()));
  // A label no table knows is kept as written (until new labels replace it).
  if (pattern && !pattern->is_null() && !r.labels.pattern.classified() &&
      analysis::to_json(r.labels.pattern) != *pattern)
    r.labels.pattern_as_written = pattern;
  if (contact && !contact->is_null() && !r.labels.contact &&
      analysis::to_json(r.labels.contact) != *contact)
    r.labels.contact_as_written = contact;
  r.labels.pattern_name = k.typed<std::string>("pattern_name");
  r.labels.features = k.any("features");
  r.labels.classification = k.any("classification").value_or(json::object());
  if (!r.labels.classification.is_object())
    throw FieldError("classification", "expected an object");
  r.other = std::move(k).rest();
  return r;
}

std::optional<RunRecord> read_run_record(const std::filesystem::path& dir) {
  const auto path = io::RunDirectory{dir}.result();
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return run_record_from_json(json::parse(in));
  } catch (const std::exception& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  }
}

void write_run_record(const std::filesystem::path& dir, const RunRecord& r) {
  io::write_atomically(io::RunDirectory{dir}.result(), to_json(r).dump(2) + "\n");
}

}  // namespace settler::run
