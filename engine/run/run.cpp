// The run loop (see run.hpp).
#include "run/run.hpp"
#include "io/atomic_file.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "analysis/observables.hpp"
#include "io/field_output.hpp"
#include "io/trajectory.hpp"
#include "run/checkpoint.hpp"
#include "run/classify_run.hpp"
#include "run/stability.hpp"
#include "scene/simulation.hpp"

namespace settler::run {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

volatile std::sig_atomic_t stop_requested = 0;

extern "C" void on_stop_signal(int) {
  stop_requested = 1;
}

}  // namespace

void request_stop() {
  stop_requested = 1;
}

void install_stop_handlers() {
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
}

namespace {

void write_json(const fs::path& path, const json& j) {
  io::write_atomically(path, j.dump(2) + "\n");
}

std::string eta(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = long(seconds);
  return s >= 3600 ? fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60)
                   : fmt::format("{}m{:02d}s", s / 60, s % 60);
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return nlohmann::json::parse(in);
}

template <class T>
RunResult run_typed(const scene::Scene& s, const RunOptions& o) {
  const auto checkpoint_path = o.out / "checkpoint.h5";
  const auto trajectory_path = o.out / "trajectory.h5";
  // A checkpoint that fails verification is never resumed: it is set aside and the run starts
  // again from step 0, which result.json records ("checkpoint_rejected").
  bool resume = o.resume;
  json checkpoint_rejected;
  if (resume) {
    if (!fs::exists(checkpoint_path))
      throw std::runtime_error(fmt::format("--resume: no checkpoint in {}", o.out.string()));
    if (const auto why = checkpoint_problem(checkpoint_path)) {
      const auto stamp = std::chrono::duration_cast<std::chrono::seconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
      const fs::path aside = o.out / fmt::format("checkpoint.rejected-{}.h5", stamp);
      fs::rename(checkpoint_path, aside);
      checkpoint_rejected = {{"reason", *why}, {"set_aside_as", aside.filename().string()}};
      std::fprintf(stderr,
                   "settler run: %s fails verification (%s): set aside as %s; the run starts "
                   "again from step 0\n",
                   checkpoint_path.c_str(), why->c_str(), aside.filename().c_str());
      resume = false;
    }
  }
  if (resume) {
    if (!scene::same_scene(read_json(o.out / "scene.json"), scene::to_json(s)))
      throw std::runtime_error(fmt::format(
          "--resume: the scene differs from the one {} was started with", o.out.string()));
  } else {
    fs::create_directories(o.out);
    write_json(o.out / "scene.json", scene::to_json(s));
  }
  scene::Simulation<T> sim(s);
  std::vector<std::string> names;
  for (const auto& b : s.bodies) names.push_back(b.name);
  io::Trajectory trajectory(names);
  std::int64_t first = 1;
  if (resume) {
    first = read_checkpoint(checkpoint_path, sim) + 1;
    if (fs::exists(trajectory_path)) {
      trajectory = io::Trajectory::read(trajectory_path);
      trajectory.truncate_after(first - 1);
    }
  }
  std::unique_ptr<io::FieldSeriesWriter> fields;
  if (s.output.fields_every > 0)
    fields = std::make_unique<io::FieldSeriesWriter>(o.out / "fields", "fields", s.output.volume,
                                                     s.output.slices);
  if (fields) fs::create_directories(o.out / "fields");
  if (fields && first > 1) fields->adopt_existing(std::uint64_t(first - 1));
  const std::int64_t steps = o.steps > 0 ? o.steps : s.steps;
  const double mass0 = sim.fluid().total_mass();  // (of this leg, on a resume)
  StabilityLimits limits;
  limits.fluid_every = std::max(1, o.health_every);
  StabilityMonitor monitor(limits);
  monitor.set_mass(mass0);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0, last_file = t0;
  RunResult r;
  r.status = RunStatus::done;
  std::int64_t done = first - 1;
  try {
    for (std::int64_t k = first; k <= steps; ++k) {
      sim.step();
      done = k;
      // Before anything of this step is recorded: no non-finite value reaches the outputs.
      monitor.after_step(k, sim.fluid(), sim.bodies(), sim.loop().world().hydro, k == steps);
      trajectory.log_contacts(k, sim.contacts());
      if (stop_requested && k < steps) {
        // Drain: record this step, checkpoint it, stop; --resume goes on from here.
        if (k % s.output.trajectory_every == 0)
          trajectory.record(k, double(k), sim.bodies(), sim.loop().world().hydro, sim.contacts());
        trajectory.write(trajectory_path);
        write_checkpoint(checkpoint_path, sim, k);
        r.status = RunStatus::interrupted;
        r.message = fmt::format(
            "stopped by a signal at step {}; checkpoint written, continue "
            "with --resume",
            k);
        break;
      }
      // This step's row first, then the trajectory file, then the checkpoint: a resume from
      // step k truncates the file after k, so the file written with the checkpoint must already
      // hold row k (a worker killed before the next write would otherwise lose it for good).
      if (k % s.output.trajectory_every == 0)
        trajectory.record(k, double(k), sim.bodies(), sim.loop().world().hydro, sim.contacts());
      if (s.checkpoint_every > 0 && k % s.checkpoint_every == 0 && k < steps) {
        trajectory.write(trajectory_path);
        write_checkpoint(checkpoint_path, sim, k);
      } else if (k % (50 * std::int64_t(s.output.trajectory_every)) == 0) {
        trajectory.write(trajectory_path);
      }
      if (fields && k % s.output.fields_every == 0) {
        lattice::MacroFields m;
        sim.fluid().macroscopic(m);
        fields->write(m, std::uint64_t(k), double(k));
      }
      const auto now = std::chrono::steady_clock::now();
      if (!o.progress_file.empty() &&
          (std::chrono::duration<double>(now - last_file).count() > 2 || k == steps)) {
        last_file = now;
        const double secs = std::chrono::duration<double>(now - t0).count();
        const double run = double(k - first + 1);
        write_json(o.progress_file, {{"step", k},
                                     {"steps", steps},
                                     {"mlups", run * double(s.shape.cells()) / secs * 1e-6},
                                     {"eta_seconds", secs / run * double(steps - k)}});
      }
      if (o.progress &&
          (std::chrono::duration<double>(now - last_print).count() > 1 || k == steps)) {
        last_print = now;
        const double secs = std::chrono::duration<double>(now - t0).count();
        const double run = double(k - first + 1);
        const double mlups = run * double(s.shape.cells()) / secs * 1e-6;
        std::fprintf(stderr, "\rstep %lld/%lld  t %.0f  %.0f MLUPS  ETA %s   ", (long long)k,
                     (long long)steps, double(k), mlups,
                     eta(secs / run * double(steps - k)).c_str());
        std::fflush(stderr);
      }
    }
  } catch (const Diverged& e) {
    // Instability is detected, recorded and reported; the files written so far stay valid.
    r.status = RunStatus::diverged;
    r.message = fmt::format("step {}: {}", e.step, e.what());
    r.diverged = {{"step", e.step},
                  {"part", e.part},
                  {"quantity", e.quantity},
                  {"value", std::isfinite(e.value) ? json(e.value) : json()}};
  } catch (const scene::BodyTooFast& e) {
    r.status = RunStatus::diverged;
    r.message = fmt::format("step {}: integrate_bodies: {}", done + 1, e.what());
    r.diverged = {{"step", done + 1},
                  {"part", "integrate_bodies"},
                  {"quantity", "surface speed"},
                  {"value", json()}};
  } catch (const contact::ContactTooStiff& e) {
    r.status = RunStatus::diverged;
    r.message = fmt::format("step {}: contacts: {}", done + 1, e.what());
    r.diverged = {{"step", done + 1},
                  {"part", "contacts"},
                  {"quantity", "contact stiffness"},
                  {"value", json()}};
  } catch (const std::exception& e) {
    r.status = RunStatus::failed;
    r.message = fmt::format("step {}: {}", done + 1, e.what());
  }
  if (o.progress) std::fputc('\n', stderr);
  trajectory.write(trajectory_path);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = done;
  json effects = json::array();
  for (const auto& e : sim.loop().timings())
    effects.push_back({{"name", e.name}, {"seconds", e.seconds}});
  const double deq = equivalent_diameter(s);
  double re = NAN;
  if (!s.bodies.empty() && !trajectory.bodies()[0].empty()) {
    // Section 5's observables as a table beside the trajectory; the forces scaled by one
    // body's buoyant weight (1 where there is no gravity).
    const auto& b0 = sim.bodies()[0];
    const double w = std::abs(b0.density() - 1) * b0.shape().volume() * s.gravity.norm();
    const auto obs = analysis::observables(trajectory, deq, w > 0 ? w : 1.0, s.viscosity);
    analysis::write_csv(obs, o.out / "observables.csv");
    if (trajectory.bodies()[0].size() >= 4) re = obs.re_measured;
  }
  r.json = {
      {"status", name_of(r.status)},
      {"message", r.message},
      {"scene", s.name},
      {"parameters", s.parameters},
      {"steps", done},
      {"steps_requested", steps},
      {"cells", s.shape.cells()},
      {"seconds", secs},
      {"mlups", secs > 0 ? double(done - first + 1) * double(s.shape.cells()) / secs * 1e-6 : 0.0},
      {"resumed_from", first > 1 ? json(first - 1) : json(nullptr)},
      {"checkpoint_rejected", checkpoint_rejected},
      {"effects", effects},
      {"precision", sizeof(T) == 4 ? "float" : "double"},
      {"mass_drift", (sim.fluid().total_mass() - mass0) / double(s.shape.cells())},
      {"stability", monitor.summary()},
      {"diverged_at", r.diverged},
      {"re_measured", std::isfinite(re) ? json(re) : json(nullptr)},
      {"re_method", "eq 5.2: mean -u_y of the lowest body over the second half, x d_eq / nu"},
  };
  // The phase-diagram label, from everything recorded so far (unclassified, with the reason,
  // for runs that are not two settling disks or too short to tell).
  try {
    auto c = classify_trajectory(s, trajectory);
    withhold_unless_done(c, r.status);
    for (const char* k : {"pattern", "pattern_name", "contact_regime"}) r.json[k] = c[k];
    if (c.contains("features")) r.json["features"] = c["features"];
    c.erase("features");
    r.json["classification"] = c;
  } catch (const std::exception& e) {
    r.json["pattern"] = r.json["contact_regime"] = "unclassified";
    r.json["classification"] = {{"reason", std::string("the classifier failed: ") + e.what()}};
  }
  write_json(o.out / "result.json", r.json);
  stop_requested = 0;  // a later run in this process starts afresh
  return r;
}

}  // namespace

RunResult run_scene(const scene::Scene& s, const RunOptions& o) {
  if (s.fidelity.precision == lattice::Precision::single) return run_typed<float>(s, o);
  return run_typed<double>(s, o);
}

}  // namespace settler::run
