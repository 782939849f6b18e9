// Sweep documents and job identity (see sweep.hpp).
#include "sweep.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "common/field_error.hpp"
#include "common/hash.hpp"
#include "common/param_table.hpp"
#include "scene/two_disk_knobs.hpp"

namespace settler::orchestrator {

bool valid_campaign_name(std::string_view name) {
  const auto allowed = [](char c, bool first) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           (!first && (c == '.' || c == '_' || c == '-'));
  };
  if (name.empty() || name.size() > 100) return false;
  for (std::size_t i = 0; i < name.size(); ++i)
    if (!allowed(name[i], i == 0)) return false;
  return true;
}

using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw FieldError(field, what, ErrorKind::invalid, "sweep");
}

// The largest job (`bytes`, described by `what`), as many at once as the cores run, against the
// limits' memory (the share of it check_validity allows one lattice).
void check_memory(double bytes, const std::string& what, std::size_t jobs, int threads,
                  const SweepLimits& limits) {
  if (!(limits.memory_bytes > 0) || jobs == 0) return;
  const int at_once = int(
      std::min<std::size_t>(jobs, std::size_t(std::max(1, limits.cores / std::max(1, threads)))));
  const double fraction = scene::ValidityLimits{}.memory_fraction;
  const double budget = fraction * limits.memory_bytes;
  if (bytes * at_once <= budget) return;
  throw FieldError(
      "fidelity",
      fmt::format("its largest job ({}) needs about {:.1f} GB; {} at once on {} cores need "
                  "{:.1f} GB, more than {:.0f} % of the {:.1f} GB this service has for jobs: lower "
                  "d_eq, use half precision, raise threads per job, or start settler serve "
                  "with --max-memory",
                  what, bytes / 1e9, at_once, limits.cores, bytes * at_once / 1e9, 100 * fraction,
                  limits.memory_bytes / 1e9),
      ErrorKind::unfit, "sweep");
}

using scene::normalised;
constexpr std::int64_t kMaxSteps = scene::kMaxSteps;

double number(const json& v, const std::string& field, double lo, double hi) {
  return params::read_number(v, "sweep." + field, params::Range::between(lo, hi));
}

std::int64_t integer(const json& v, const std::string& field, std::int64_t lo, std::int64_t hi) {
  return params::read_integer(v, "sweep." + field, lo, hi);
}

// A list of numbers, or {"from", "to", "count", "scale": "linear" | "log"}.
std::vector<double> axis(const json& doc, const std::string& field, double lo, double hi,
                         std::optional<double> fallback) {
  if (!doc.contains(field)) {
    if (fallback) return {*fallback};
    bad(field, "is required (a list of numbers or {from, to, count, scale})");
  }
  const json& v = doc[field];
  std::vector<double> out;
  if (v.is_number()) {
    out.push_back(number(v, field, lo, hi));
  } else if (v.is_array()) {
    if (v.empty()) bad(field, "is an empty list");
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(number(v[i], fmt::format("{}[{}]", field, i), lo, hi));
  } else if (v.is_object()) {
    for (const auto& [k, _] : v.items())
      if (k != "from" && k != "to" && k != "count" && k != "scale")
        bad(field + "." + k, "unknown field (allowed: from, to, count, scale)");
    if (!v.contains("from") || !v.contains("to") || !v.contains("count"))
      bad(field, "a range needs from, to and count");
    const double a = number(v["from"], field + ".from", lo, hi);
    const double b = number(v["to"], field + ".to", lo, hi);
    const long n = long(integer(v["count"], field + ".count", 1, 10000));
    if (v.contains("scale") && !v["scale"].is_string())
      bad(field + ".scale", "must be linear or log");
    const std::string scale = v.value("scale", "linear");
    if (scale != "linear" && scale != "log") bad(field + ".scale", "must be linear or log");
    if (scale == "log" && !(a > 0 && b > 0)) bad(field, "a log range needs from, to > 0");
    for (long i = 0; i < n; ++i) {
      const double w = n == 1 ? 0.0 : double(i) / double(n - 1);
      out.push_back(scale == "log" ? a * std::pow(b / a, w) : a + (b - a) * w);
    }
  } else {
    bad(field, "must be a number, a list of numbers or {from, to, count, scale}");
  }
  std::set<double> seen;
  for (double& x : out) {
    x = normalised(x);
    if (!seen.insert(x).second) bad(field, fmt::format("lists {} twice", x));
  }
  return out;
}

int minute_of(const json& v, const std::string& field) {
  if (!v.is_string()) bad(field, "must be a time \"HH:MM\"");
  const std::string s = v.get<std::string>();
  int h = -1, m = -1;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d:%d%c", &h, &m, &tail) != 2 || h < 0 || h > 23 || m < 0 || m > 59 ||
      s.size() != 5)
    bad(field, fmt::format("\"{}\" is not a time \"HH:MM\" (00:00 to 23:59)", s));
  return h * 60 + m;
}

// --- the tables of the sweep document's keys ---------------------------------------------

json axis_schema(const std::string& description) {
  return {{"$ref", "#/$defs/axis"}, {"description", description}};
}

// A key the owner reads itself (the axes): declared for the schema and the allowed keys.
template <class T>
params::Param<T> read_by_owner(const char* key, json schema) {
  return {key, false, nullptr, nullptr, [schema](const T&) { return schema; }};
}

// The sweep's base job, where its fidelity, run and release keys go.
constexpr auto base = [](auto& s) -> auto& {
  return s.base;
};

// The version key and the campaign's name.
params::Param<Sweep> version_param() {
  return params::Param<Sweep>{"settler_sweep", true,
                              [](const json& v, const std::string&, Sweep&, const params::Units&) {
                                if (v != 1)
                                  bad("settler_sweep",
                                      "must be 1 (the version of the sweep document)");
                              },
                              nullptr,
                              [](const Sweep&) {
                                return json{{"const", 1}};
                              }};
}

params::Param<Sweep> name_param() {
  return params::Param<Sweep>{
      "name", true,
      [](const json& v, const std::string&, Sweep& sw, const params::Units&) {
        if (!v.is_string()) bad("name", "is required (a string)");
        sw.name = v.get<std::string>();
        if (!valid_campaign_name(sw.name)) bad("name", kCampaignNameRule);
      },
      nullptr,
      [](const Sweep&) {
        return json{
            {"type", "string"},
            {"pattern", "^[A-Za-z0-9][A-Za-z0-9._-]{0,99}$"},
            {"description", std::string("Unique among campaigns; ") + kCampaignNameRule + "."}};
      }};
}

// The axes, read by sweep_from_json (they depend on each other): here for the schema.
void declare_axes(params::Section<Sweep>& s) {
  s.custom(read_by_owner<Sweep>(
               "istar", axis_schema("Dimensionless moment of inertia I* (eq 1.1), in [1e-4, 1]. "
                                    "Required unless points is given.")))
      .custom(read_by_owner<Sweep>(
          "re", axis_schema("Target Reynolds number on d_eq, in [1, 5000]. Required unless "
                            "points is given.")))
      .custom(read_by_owner<Sweep>(
          "points",
          {{"type", "array"},
           {"items",
            {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}}},
           {"minItems", 1},
           {"description",
            "Explicit [istar, re] pairs instead of the istar x re grid (what settler refine "
            "proposes)."}}))

      .custom(read_by_owner<Sweep>("theta0",
                                   [] {
                                     json a = axis_schema("Initial pitch in degrees, in [0, 90].");
                                     a["default"] = scene::TwoDiskParameters{}.theta0;
                                     return a;
                                   }()))
      .custom(read_by_owner<Sweep>("d2", [] {
        json a = axis_schema("Initial distance of the centres in d_eq, in [0.5, 20].");
        a["default"] = scene::TwoDiskParameters{}.d2;
        return a;
      }()));
}

// The finer fidelity every point also runs at: the sweep's base job with the fidelity keys
// `verify` gives. Read by sweep_from_json after every other key (a table reads in its own
// order, and the base must be whole first: its release keys are the verify jobs' too).
void read_verify(const json& v, Sweep& sw) {
  scene::TwoDiskParameters f = sw.base;
  scene::two_disk_fidelity_table().read(v, "sweep.verify", f);
  if (!(f.deq > sw.base.deq))
    bad("verify.deq", fmt::format("{} cells: the check must be finer than the sweep's "
                                  "d_eq of {}",
                                  f.deq, sw.base.deq));
  // The same fall in d_eq: an explicit run length grows with d_eq.
  if (f.steps > 0) f.steps = std::llround(double(sw.base.steps) * f.deq / sw.base.deq);
  if (f.steps > kMaxSteps)
    bad("verify.deq", fmt::format("the run length scaled to d_eq {} is {} steps, more than {}",
                                  f.deq, f.steps, kMaxSteps));
  sw.verify = f;
}

params::Param<Sweep> verify_param() {
  return read_by_owner<Sweep>("verify", [] {
    json s = scene::two_disk_fidelity_table().schema(scene::TwoDiskParameters{});
    s["description"] =
        "Run every point also at this finer fidelity ({\"preset\": \"fine\"} or "
        "{\"deq\": 16}); keys not given are the sweep's. The two labels are compared: "
        "resolution-stable where they agree.";
    return s;
  }());
}

// The hours the campaign's jobs may run.
params::Param<Sweep> window_param() {
  return params::Param<Sweep>{
      "window", false,
      [](const json& w, const std::string&, Sweep& sw, const params::Units&) {
        if (!w.is_object() || !w.contains("start") || !w.contains("end"))
          bad("window", "must be {\"start\": \"HH:MM\", \"end\": \"HH:MM\"} (local time)");
        params::only_keys(w, "sweep.window", {"start", "end"});
        sw.window =
            DayWindow{minute_of(w["start"], "window.start"), minute_of(w["end"], "window.end")};
      },
      nullptr,
      [](const Sweep&) {
        const json hhmm = {{"type", "string"}, {"pattern", "^[0-2][0-9]:[0-5][0-9]$"}};
        return json{{"type", "object"},
                    {"additionalProperties", false},
                    {"required", {"start", "end"}},
                    {"description",
                     "Local times HH:MM between which the campaign's jobs run; end before "
                     "start spans midnight. Outside it running jobs are checkpointed and "
                     "paused."},
                    {"properties", {{"start", hhmm}, {"end", hhmm}}}};
      }};
}

const params::Section<Sweep>& sweep_table() {
  static const params::Section<Sweep> t = [] {
    params::Section<Sweep> s(
        "A campaign: the (I*, Re, theta0, d2) points to run, at one fidelity. Each point becomes "
        "a job whose identity is its normalised parameters (a point already queued or run is "
        "shared, not run again). Every point's scene is built and checked before anything is "
        "queued; a sweep with a point that cannot run is refused whole, naming the point and "
        "the knob to turn. Unknown fields are errors (docs/ORCHESTRATOR.md).");
    s.custom(version_param()).custom(name_param());
    declare_axes(s);
    s.object("fidelity", base, scene::two_disk_fidelity_table())
        .object("run", base, scene::two_disk_run_table())
        .custom(verify_param())
        .lift(scene::two_disk_release_table(), base)
        .integer("threads", &Sweep::threads, 1, 256,
                 "OpenMP threads per job; the daemon runs as many jobs as fit in its cores.")
        .integer("priority", &Sweep::priority, -100, 100, "Higher runs first.")
        .integer("max_failures", &Sweep::max_failures, 1, 20,
                 "Failed attempts (not divergence) before a job is marked failed.")
        .custom(window_param());
    return s;
  }();
  return t;
}

}  // namespace

bool DayWindow::contains(int m) const {
  if (start == end) return true;
  return start < end ? (m >= start && m < end) : (m >= start || m < end);
}

std::string JobSpec::params() const {
  return scene::identity_of(*this).dump();
}

std::string JobSpec::key() const {
  return fnv1a64_hex(params());
}

scene::TwoDiskParameters JobSpec::scene_parameters(int checkpoint_every) const {
  scene::TwoDiskParameters p = *this;
  p.checkpoint_every = checkpoint_every;
  return p;
}

JobSpec job_from_params(const std::string& params) {
  JobSpec s;
  static_cast<scene::TwoDiskParameters&>(s) = scene::from_identity(json::parse(params));
  return s;
}

std::vector<JobSpec> Sweep::jobs() const {
  std::vector<std::pair<double, double>> plane = points;
  if (plane.empty())
    for (double i : istar)
      for (double r : re) plane.emplace_back(i, r);
  std::vector<JobSpec> out;
  for (const scene::TwoDiskParameters* fidelity : {&base, verify ? &*verify : nullptr}) {
    if (!fidelity) continue;
    for (const auto& [i, r] : plane)
      for (double t : theta0)
        for (double d : d2) {
          JobSpec s;
          static_cast<scene::TwoDiskParameters&>(s) = *fidelity;
          s.istar = i, s.re = r, s.theta0 = t, s.d2 = d;
          scene::resolve_low_viscosity(s);
          out.push_back(s);
        }
  }
  return out;
}

Sweep sweep_from_json(const json& doc, const SweepLimits& limits) {
  if (!doc.is_object()) bad("", "a sweep is a JSON object");
  if (!doc.contains("settler_sweep"))
    bad("settler_sweep", "must be 1 (the version of the sweep document)");
  Sweep s;
  s.document = doc;
  sweep_table().read(doc, "sweep", s);
  if (doc.contains("verify")) read_verify(doc["verify"], s);
  // The axes: read here, as they depend on each other (points or the istar x re grid).
  if (doc.contains("points")) {
    if (doc.contains("istar") || doc.contains("re"))
      bad("points", "give either points or the istar and re axes, not both");
    const json& p = doc["points"];
    if (!p.is_array() || p.empty()) bad("points", "must be a non-empty list of [istar, re]");
    std::set<std::pair<double, double>> seen;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const std::string f = fmt::format("points[{}]", k);
      if (!p[k].is_array() || p[k].size() != 2) bad(f, "must be [istar, re]");
      const double i = normalised(number(p[k][0], f + "[0]", 1e-4, 1.0));
      const double r = normalised(number(p[k][1], f + "[1]", 1.0, 5000.0));
      if (!seen.insert({i, r}).second) bad(f, "repeats an earlier point");
      s.points.emplace_back(i, r);
    }
  } else {
    s.istar = axis(doc, "istar", 1e-4, 1.0, std::nullopt);
    s.re = axis(doc, "re", 1.0, 5000.0, std::nullopt);
  }
  s.theta0 = axis(doc, "theta0", 0.0, 90.0, s.base.theta0);
  s.d2 = axis(doc, "d2", 0.5, 20.0, s.base.d2);
  const std::size_t n = (s.points.empty() ? s.istar.size() * s.re.size() : s.points.size()) *
                        s.theta0.size() * s.d2.size() * (s.verify ? 2 : 1);
  if (n > limits.max_jobs)
    throw SweepTooLarge(
        fmt::format("the grid has {} points, more than the limit of {}", n, limits.max_jobs));
  // Every point's scene must pass the builder and its validity limits before anything is
  // queued: a sweep is refused whole, naming the first points and the knob to turn.
  std::vector<std::string> refused;
  std::size_t count = 0;
  std::string knob;    // the JSON path of the first refusal's knob
  double largest = 0;  // bytes of the largest job
  std::string largest_job;
  const auto jobs = s.jobs();
  for (const auto& j : jobs) {
    std::string why;
    try {
      const auto sc = scene::two_disk_scene(j);
      if (const double b = scene::memory_bytes(sc); b > largest)
        largest = b,
        largest_job = fmt::format("d_eq {:g} in {}", j.deq, name_of(j.fidelity.precision));
      for (const auto& f : scene::check_validity(sc))
        if (f.error) {
          why += (why.empty() ? "" : "; ") + (f.field.empty() ? "" : f.field + ": ") + f.message;
          if (knob.empty()) knob = f.field;
        }
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (!why.empty()) {
      ++count;
      if (refused.size() < 3)
        refused.push_back(fmt::format("(istar {}, re {}, theta0 {}, d2 {}): {}", j.istar, j.re,
                                      j.theta0, j.d2, why));
    }
  }
  if (count > 0) {
    std::string list;
    for (const auto& r : refused) list += "\n  " + r;
    bad(knob, fmt::format("{} of {} points cannot run as set:{}", count, n, list));
  }
  check_memory(largest, largest_job, jobs.size(), s.threads, limits);
  return s;
}

json sweep_schema() {
  const json axis = {{"description", "A number, a list of distinct numbers, or a range."},
                     {"oneOf",
                      {{{"type", "number"}},
                       {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 1}},
                       {{"type", "object"},
                        {"additionalProperties", false},
                        {"required", {"from", "to", "count"}},
                        {"properties",
                         {{"from", {{"type", "number"}}},
                          {"to", {{"type", "number"}}},
                          {"count", {{"type", "integer"}, {"minimum", 1}, {"maximum", 10000}}},
                          {"scale", {{"enum", {"linear", "log"}}, {"default", "linear"}}}}}}}}};
  json out = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"$id", "https://settler.invalid/schema/sweep.schema.json"},
              {"title", "settler sweep document, version 1"},
              {"$defs", {{"axis", axis}}}};
  const json table = sweep_table().schema(Sweep{});
  for (const auto& [k, v] : table.items()) out[k] = v;
  return out;
}

}  // namespace settler::orchestrator
