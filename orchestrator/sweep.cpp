// Sweep documents and job identity (see sweep.hpp).
#include "sweep.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "scene/presets.hpp"

namespace settler::orchestrator {

using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field.empty() ? "sweep: " + what
                                            : fmt::format("sweep.{}: {}", field, what));
}

// Ten significant digits: 0.1 + 0.2 and 0.3 are the same point, and so are -0 and 0.
double normalised(double v) {
  if (v == 0) return 0.0;
  const std::string text = fmt::format("{:.10g}", v);
  return std::strtod(text.c_str(), nullptr);
}

double number(const json& v, const std::string& field, double lo, double hi) {
  if (!v.is_number()) bad(field, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    bad(field, fmt::format("{} is out of range [{}, {}]", v.dump(), lo, hi));
  if (std::fpclassify(x) == FP_SUBNORMAL)
    bad(field, fmt::format("{} is below the smallest normal double (write 0)", v.dump()));
  return x;
}

// A whole number in [lo, hi]: 2 and 2.0 are, 1.5 is refused (never truncated).
std::int64_t integer(const json& v, const std::string& field, std::int64_t lo, std::int64_t hi) {
  if (!v.is_number()) bad(field, "must be an integer");
  const double x = v.get<double>();
  if (!v.is_number_integer() && (!std::isfinite(x) || x != std::floor(x)))
    bad(field, fmt::format("must be an integer, not {}", v.dump()));
  if (x < double(lo) || x > double(hi))
    bad(field, fmt::format("{} is out of range [{}, {}]", v.dump(), lo, hi));
  return v.is_number_unsigned()  ? std::int64_t(v.get<std::uint64_t>())
         : v.is_number_integer() ? v.get<std::int64_t>()
                                 : std::int64_t(x);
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

void only(const json& obj, const std::string& where, std::initializer_list<const char*> keys) {
  for (const auto& [k, _] : obj.items()) {
    bool ok = false;
    std::string list;
    for (const char* a : keys)
      ok = ok || k == a, list += (list.empty() ? "" : ", ") + std::string(a);
    if (!ok) bad(where.empty() ? k : where + "." + k, "unknown field (allowed: " + list + ")");
  }
}

}  // namespace

bool DayWindow::contains(int m) const {
  if (start == end) return true;
  return start < end ? (m >= start && m < end) : (m >= start || m < end);
}

std::string JobSpec::params() const {
  const json j = {
      {"istar", normalised(istar)},      {"re", normalised(re)},
      {"theta0", normalised(theta0)},    {"d2", normalised(d2)},
      {"deq", normalised(fidelity.deq)}, {"u_ref", normalised(fidelity.u_ref)},
      {"precision", fidelity.precision}, {"collision", fidelity.collision},
      {"steps", fidelity.steps},         {"trajectory_every", fidelity.trajectory_every}};
  return j.dump();  // object keys sorted: canonical
}

std::string JobSpec::key() const {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : params()) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

scene::TwoDiskParameters JobSpec::scene_parameters(int checkpoint_every) const {
  scene::TwoDiskParameters p;
  p.istar = istar;
  p.re = re;
  p.theta0 = theta0;
  p.d2 = d2;
  p.deq = fidelity.deq;
  p.u_ref = fidelity.u_ref;
  p.steps = fidelity.steps;
  p.trajectory_every = fidelity.trajectory_every;
  p.checkpoint_every = checkpoint_every;
  p.fidelity.precision =
      fidelity.precision == "double" ? lattice::Precision::double_ : lattice::Precision::single;
  p.fidelity.collision = lattice::collision_from_string(fidelity.collision);
  return p;
}

JobSpec job_from_params(const std::string& params) {
  const json j = json::parse(params);
  JobSpec s;
  s.istar = j.at("istar");
  s.re = j.at("re");
  s.theta0 = j.at("theta0");
  s.d2 = j.at("d2");
  s.fidelity.deq = j.at("deq");
  s.fidelity.u_ref = j.at("u_ref");
  s.fidelity.precision = j.at("precision");
  s.fidelity.collision = j.at("collision");
  s.fidelity.steps = j.at("steps");
  s.fidelity.trajectory_every = j.at("trajectory_every");
  return s;
}

std::vector<JobSpec> Sweep::jobs() const {
  std::vector<JobSpec> out;
  std::vector<std::pair<double, double>> plane = points;
  if (plane.empty())
    for (double i : istar)
      for (double r : re) plane.emplace_back(i, r);
  for (const auto& [i, r] : plane)
    for (double t : theta0)
      for (double d : d2) {
        JobSpec s;
        s.istar = i, s.re = r, s.theta0 = t, s.d2 = d, s.fidelity = fidelity;
        out.push_back(s);
      }
  return out;
}

Sweep sweep_from_json(const json& doc, const SweepLimits& limits) {
  if (!doc.is_object()) bad("", "a sweep is a JSON object");
  only(doc, "",
       {"settler_sweep", "name", "istar", "re", "theta0", "d2", "points", "fidelity", "run",
        "threads", "priority", "max_failures", "window"});
  if (!doc.contains("settler_sweep") || doc["settler_sweep"] != 1)
    bad("settler_sweep", "must be 1 (the version of the sweep document)");
  Sweep s;
  s.document = doc;
  if (!doc.contains("name") || !doc["name"].is_string()) bad("name", "is required (a string)");
  s.name = doc["name"].get<std::string>();
  if (s.name.empty() || s.name.size() > 100) bad("name", "must have 1 to 100 characters");
  for (unsigned char c : s.name)
    if (c < 0x20 || c == 0x7f) bad("name", "must not hold control characters");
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
  s.theta0 = axis(doc, "theta0", 0.0, 90.0, 60.0);
  s.d2 = axis(doc, "d2", 0.5, 20.0, 2.82);
  if (doc.contains("fidelity")) {
    const json& f = doc["fidelity"];
    if (!f.is_object()) bad("fidelity", "must be an object");
    only(f, "fidelity", {"preset", "deq", "u_ref", "precision", "collision"});
    if (f.contains("preset")) {
      if (!f["preset"].is_string()) bad("fidelity.preset", "must be a string");
      try {
        const auto& p = scene::fidelity_preset(f["preset"].get<std::string>());
        s.fidelity.deq = p.deq, s.fidelity.u_ref = p.u_ref;
        s.fidelity.precision = p.precision, s.fidelity.collision = p.collision;
      } catch (const std::invalid_argument& e) {
        bad("fidelity.preset", e.what());
      }
    }
    if (f.contains("deq")) s.fidelity.deq = number(f["deq"], "fidelity.deq", 4, 64);
    if (f.contains("u_ref")) s.fidelity.u_ref = number(f["u_ref"], "fidelity.u_ref", 1e-3, 0.15);
    if (f.contains("precision")) {
      if (f["precision"] != "float" && f["precision"] != "double")
        bad("fidelity.precision", "must be float or double");
      s.fidelity.precision = f["precision"];
    }
    if (f.contains("collision")) {
      if (f["collision"] != "bgk" && f["collision"] != "trt" && f["collision"] != "mrt")
        bad("fidelity.collision", "must be bgk, trt or mrt");
      s.fidelity.collision = f["collision"];
    }
  }
  if (doc.contains("run")) {
    const json& r = doc["run"];
    if (!r.is_object()) bad("run", "must be an object");
    only(r, "run", {"steps", "checkpoint_every", "trajectory_every"});
    if (r.contains("steps")) s.fidelity.steps = integer(r["steps"], "run.steps", 1, 1000000000);
    if (r.contains("checkpoint_every"))
      s.checkpoint_every =
          int(integer(r["checkpoint_every"], "run.checkpoint_every", 1, 100000000));
    if (r.contains("trajectory_every"))
      s.fidelity.trajectory_every =
          int(integer(r["trajectory_every"], "run.trajectory_every", 1, 1000000));
  }
  if (doc.contains("threads")) s.threads = int(integer(doc["threads"], "threads", 1, 256));
  if (doc.contains("priority")) s.priority = int(integer(doc["priority"], "priority", -100, 100));
  if (doc.contains("max_failures"))
    s.max_failures = int(integer(doc["max_failures"], "max_failures", 1, 20));
  if (doc.contains("window")) {
    const json& w = doc["window"];
    if (!w.is_object() || !w.contains("start") || !w.contains("end"))
      bad("window", "must be {\"start\": \"HH:MM\", \"end\": \"HH:MM\"} (local time)");
    only(w, "window", {"start", "end"});
    s.window = DayWindow{minute_of(w["start"], "window.start"), minute_of(w["end"], "window.end")};
  }
  const std::size_t n = (s.points.empty() ? s.istar.size() * s.re.size() : s.points.size()) *
                        s.theta0.size() * s.d2.size();
  if (n > limits.max_jobs)
    throw SweepTooLarge(fmt::format("sweep: the grid has {} points, more than the limit of {}", n,
                                    limits.max_jobs));
  // Every point's scene must pass the builder and its validity limits before anything is
  // queued: a sweep is refused whole, naming the first points and the knob to turn.
  std::vector<std::string> refused;
  std::size_t count = 0;
  std::string knob;  // the JSON path of the first refusal's knob
  for (const auto& j : s.jobs()) {
    std::string why;
    try {
      const auto sc = scene::two_disk_scene(j.scene_parameters(s.checkpoint_every));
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
  return s;
}

}  // namespace settler::orchestrator
