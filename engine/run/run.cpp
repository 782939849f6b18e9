// The run loop (see run.hpp).
#include "run/run.hpp"
#include "analysis/classifier.hpp"
#include "io/atomic_file.hpp"
#include "io/run_directory.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "analysis/observables.hpp"
#include "common/build_info.hpp"
#include "common/hash.hpp"
#include "io/body_series.hpp"
#include "io/field_output.hpp"
#include "io/trajectory.hpp"
#include "lattice/stream_collide.hpp"
#include "run/checkpoint.hpp"
#include "run/classify_run.hpp"
#include "run/flow_report.hpp"
#include "run/settle_watch.hpp"
#include "run/stability.hpp"
#include "scene/refinement.hpp"
#include "scene/reynolds_control.hpp"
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

// Where a run starts: from step 0 in a fresh directory (scene.json written), or from the
// checkpoint of the same scene. A checkpoint that fails verification is never resumed: it is
// set aside and the run starts again from step 0, which result.json records.
struct StartingPoint {
  bool resume = false;
  json checkpoint_rejected;         // null, or {reason, set_aside_as}: this attempt's
  json rejections = json::array();  // every attempt's, oldest first (kept across attempts)
};

// The rejections an earlier attempt in `dir` recorded (its result.json), so that a later
// attempt that resumes does not drop them (it said checkpoint_rejected: null, issue 38).
json earlier_rejections(const fs::path& dir) {
  try {
    const auto earlier = read_run_record(dir);
    return earlier ? earlier->all_checkpoint_rejections() : json::array();
  } catch (const std::invalid_argument&) {
    return json::array();  // a damaged record: nothing to keep
  }
}

// Why the checkpoint at `path` may not be resumed by a run of `s`: damaged, or written for
// another scene; nothing when it may.
std::optional<std::string> refusal_of(const fs::path& path, const scene::Scene& s) {
  if (auto why = checkpoint_problem(path)) return why;
  const auto written_for = checkpoint_scene(path);
  if (written_for && *written_for != scene_identity(s))
    return fmt::format("written for another scene (scene hash {}, this run's {})", *written_for,
                       scene_identity(s));
  return std::nullopt;
}

StartingPoint prepare_directory(const scene::Scene& s, const RunOptions& o) {
  const auto checkpoint_path = io::RunDirectory{o.out}.checkpoint();
  StartingPoint start{o.resume, json()};
  if (start.resume) {
    if (!fs::exists(checkpoint_path))
      throw std::runtime_error(fmt::format("--resume: no checkpoint in {}", o.out.string()));
    // Resuming another scene's directory is the caller's mistake: refused. A checkpoint in the
    // right directory that is damaged or another scene's: set aside, the run starts again.
    if (!scene::same_scene(read_json(io::RunDirectory{o.out}.scene()), scene::to_json(s)))
      throw std::runtime_error(fmt::format(
          "--resume: the scene differs from the one {} was started with", o.out.string()));
    start.rejections = earlier_rejections(o.out);
    if (const auto why = refusal_of(checkpoint_path, s)) {
      const auto stamp = std::chrono::duration_cast<std::chrono::seconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
      const fs::path aside = o.out / fmt::format("checkpoint.rejected-{}.h5", stamp);
      fs::rename(checkpoint_path, aside);
      start.checkpoint_rejected = {{"reason", *why}, {"set_aside_as", aside.filename().string()}};
      start.rejections.push_back(start.checkpoint_rejected);
      std::fprintf(stderr,
                   "settler run: %s is not resumed (%s): set aside as %s; the run starts "
                   "again from step 0\n",
                   checkpoint_path.c_str(), why->c_str(), aside.filename().c_str());
      start.resume = false;
    }
  }
  if (!start.resume) {
    fs::create_directories(o.out);
    write_json(io::RunDirectory{o.out}.scene(), scene::to_json(s));
  }
  return start;
}

// What a run writes as it goes, each at its own cadence: the trajectory (a row every
// trajectory_every steps, the file every 50 rows and with each checkpoint), checkpoints, field
// snapshots, the progress file for a supervising daemon and the progress line on stderr.
template <class T>
class RunOutputs {
 public:
  // steps: the run's least length; cap: its most (until_settled), shown once steps are past.
  RunOutputs(const scene::Scene& s, const RunOptions& o, scene::Simulation<T>& sim,
             std::int64_t steps, std::int64_t cap)
      : s_(s), o_(o), sim_(sim), steps_(steps), cap_(cap), trajectory_(body_names(s)) {
    updates_per_step_ = scene::cell_updates_per_step(s);
    if (s.output.fields_every > 0) open_fields();
  }

  // On a resume: the simulation from the checkpoint, the outputs cut back to it; returns the
  // first step still to run.
  std::int64_t resume() {
    const std::int64_t first = read_checkpoint(checkpoint_path(), sim_) + 1;
    if (fs::exists(trajectory_path())) {
      trajectory_ = io::Trajectory::read(trajectory_path());
      trajectory_.truncate_after(first - 1);
    }
    if (fields_ && first > 1) fields_->adopt_existing(std::uint64_t(first - 1));
    if (coarse_fields_ && first > 1) coarse_fields_->adopt_existing(std::uint64_t(first - 1));
    return first;
  }
  void start_clock(std::int64_t first) {
    first_ = first;
    t0_ = last_print_ = last_file_ = std::chrono::steady_clock::now();
  }

  // After step k (checked by the stability monitor). This step's row first, then the trajectory
  // file, then the checkpoint: a resume from step k truncates the file after k, so the file
  // written with the checkpoint must already hold row k.
  void after_step(std::int64_t k) {
    trajectory_.log_contacts(k, sim_.contacts());
    record_row(k);
    if (s_.checkpoint_every > 0 && k % s_.checkpoint_every == 0 && k < cap_) {
      trajectory_.write(trajectory_path());
      write_checkpoint(checkpoint_path(), sim_, k);
    } else if (k % (50 * std::int64_t(s_.output.trajectory_every)) == 0) {
      trajectory_.write(trajectory_path());
    }
    if (fields_ && k % s_.output.fields_every == 0) write_fields(k);
    report_progress(k);
  }

  // Field snapshots: fields.xmf, the finest level (where the bodies are, with their surfaces);
  // a refined run's finest level is the box that follows them, written whole with its place at
  // each snapshot, and its coarse level is coarse.xmf (the scene's volume and slices, at its
  // cells of 2).
  void open_fields() {
    const fs::path dir = o_.out / "fields";
    fs::create_directories(dir);
    if (sim_.levels()) {
      std::vector<io::SliceSpec> coarse_slices;
      for (auto slice : s_.output.slices) {  // two scene planes can share a coarse one
        const io::SliceSpec c{slice.axis, slice.index / 2};
        if (std::none_of(coarse_slices.begin(), coarse_slices.end(),
                         [&](const io::SliceSpec& o) { return o.name() == c.name(); }))
          coarse_slices.push_back(c);
      }
      coarse_fields_ =
          std::make_unique<io::FieldSeriesWriter>(dir, "coarse", s_.output.volume, coarse_slices);
      coarse_fields_->set_grid({0, 0, 0}, 2);
      fields_ = std::make_unique<io::FieldSeriesWriter>(dir, "fields", true,
                                                        std::vector<io::SliceSpec>{});
    } else {
      fields_ = std::make_unique<io::FieldSeriesWriter>(dir, "fields", s_.output.volume,
                                                        s_.output.slices);
    }
    fields_->expect_bodies(body_snapshots());
  }

  void write_fields(std::int64_t k) {
    lattice::MacroFields m;
    if (auto* levels = sim_.levels()) {
      levels->coarse().macroscopic(m);
      coarse_fields_->write(m, std::uint64_t(k), double(k));
      // The window in the periodic image the bodies' surfaces are drawn in.
      const auto& window = sim_.loop().world().shared.template get<scene::FineWindow>();
      const body::Vec3 shift = refined_shift();
      fields_->set_grid({window.frame.origin[0] + shift[0], window.frame.origin[1] + shift[1],
                         window.frame.origin[2] + shift[2]},
                        1);
    }
    sim_.fluid().macroscopic(m);
    fields_->write(m, std::uint64_t(k), double(k), body_snapshots());
  }

  // The bodies' surfaces and motion, for the field snapshots.
  std::vector<io::BodySnapshot> body_snapshots() const {
    std::vector<io::BodySnapshot> out;
    const auto names = body_names(s_);
    const auto& bodies = sim_.bodies();
    const auto period = periods();
    // A refined run's bodies all move by their window's shift, so that a pair straddling a
    // periodic face is drawn inside the window that holds its fluid.
    const auto window_shift = sim_.levels() ? std::optional(refined_shift()) : std::nullopt;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      out.push_back({names.at(i), int(i), body::surface_mesh(bodies[i]), bodies[i].pose().velocity,
                     bodies[i].pose().angular_velocity});
      const body::Vec3 shift =
          window_shift ? *window_shift : io::into_period(bodies[i].pose().position, period);
      for (auto& p : out.back().surface.points) p += shift;
    }
    return out;
  }

  // A refined run's shift into the domain's periodic image: that of the bodies' centre, which
  // the fine window is centred on.
  body::Vec3 refined_shift() const {
    body::Vec3 centre = body::Vec3::Zero();
    for (const auto& b : sim_.bodies()) centre += b.pose().position / double(sim_.bodies().size());
    return io::into_period(centre, periods());
  }

  // The domain's length along each periodic axis (0 along the others): pictures draw a body
  // that has crossed a periodic face where the fluid is, not at its unwrapped position. A
  // refined run's domain is its coarse level's (the finest is a window of it).
  std::array<double, 3> periods() const {
    const auto* levels = sim_.levels();
    const auto& lattice = levels ? levels->coarse() : sim_.fluid();
    const auto& n = lattice.shape();
    const int len[3] = {n.nx, n.ny, n.nz};
    std::array<double, 3> p{};
    for (int a = 0; a < 3; ++a) p[a] = lattice.periodic(a) ? len[a] * (levels ? 2.0 : 1.0) : 0.0;
    return p;
  }

  // A stop was requested after step k: record it, checkpoint it; --resume goes on from here.
  void drain(std::int64_t k) {
    trajectory_.log_contacts(k, sim_.contacts());
    record_row(k);
    trajectory_.write(trajectory_path());
    write_checkpoint(checkpoint_path(), sim_, k);
    write_body_series();
  }

  void finish() {
    if (o_.progress) std::fputc('\n', stderr);
    trajectory_.write(trajectory_path());
    write_body_series();
  }

  // bodies.h5 and trajectory.xmf: the bodies' surfaces at every trajectory row, for ParaView.
  void write_body_series() const {
    std::vector<const body::Shape*> shapes;
    for (const auto& b : sim_.bodies()) shapes.push_back(&b.shape());
    io::write_body_series(trajectory_, shapes, o_.out, periods());
  }

  const io::Trajectory& trajectory() const { return trajectory_; }
  double updates_done() const { return updates_done_; }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  static std::vector<std::string> body_names(const scene::Scene& s) {
    std::vector<std::string> names;
    for (const auto& b : s.bodies) names.push_back(b.name);
    return names;
  }
  fs::path checkpoint_path() const { return io::RunDirectory{o_.out}.checkpoint(); }
  fs::path trajectory_path() const { return io::RunDirectory{o_.out}.trajectory(); }

  void record_row(std::int64_t k) {
    if (k % s_.output.trajectory_every == 0)
      trajectory_.record(k, double(k), sim_.bodies(), sim_.loop().world().hydro, sim_.contacts());
  }

  // Every level's cell updates of the step just done: a refined box that grew has more.
  double live_updates_per_step() {
    const auto* levels = sim_.levels();
    if (!levels) return updates_per_step_;
    return double(levels->fine().shape().cells()) + 0.5 * double(levels->coarse().shape().cells());
  }

  void report_progress(std::int64_t k) {
    updates_done_ += live_updates_per_step();
    const std::int64_t planned = k <= steps_ ? steps_ : cap_;  // "until settled, at most"
    const auto now = std::chrono::steady_clock::now();
    const double secs = std::chrono::duration<double>(now - t0_).count();
    const double run = double(k - first_ + 1);
    if (!o_.progress_file.empty() &&
        (std::chrono::duration<double>(now - last_file_).count() > 2 || k == planned)) {
      last_file_ = now;
      write_json(o_.progress_file, {{"step", k},
                                    {"steps", planned},
                                    {"least_steps", steps_},
                                    {"cap_steps", cap_},
                                    {"mlups", updates_done_ / secs * 1e-6},
                                    {"eta_seconds", secs / run * double(planned - k)}});
    }
    if (o_.progress &&
        (std::chrono::duration<double>(now - last_print_).count() > 1 || k == planned)) {
      last_print_ = now;
      const double mlups = updates_done_ / secs * 1e-6;
      std::fprintf(stderr, "\rstep %lld/%lld%s  t %.0f  %.0f MLUPS  ETA %s   ", (long long)k,
                   (long long)planned, planned > steps_ ? " (until settled, at most)" : "",
                   double(k), mlups, eta(secs / run * double(planned - k)).c_str());
      std::fflush(stderr);
    }
  }

  const scene::Scene& s_;
  const RunOptions& o_;
  scene::Simulation<T>& sim_;
  std::int64_t steps_, cap_, first_ = 1;
  io::Trajectory trajectory_;
  std::unique_ptr<io::FieldSeriesWriter> fields_, coarse_fields_;
  double updates_per_step_ = 0;  // every level's cell updates per step (MLUPS), at the start
  double updates_done_ = 0;      // every level's cell updates of this leg's steps so far
  std::chrono::steady_clock::time_point t0_, last_print_, last_file_;
};

// The status and message of a run that ended by an exception after `done` steps. Instability
// is detected, recorded and reported as diverged; the files written so far stay valid.
void record_exception(RunResult& r, std::int64_t done) {
  try {
    throw;
  } catch (const Diverged& e) {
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
}

// The target Re and whether the run reached it: the controller's target, else the builder's
// (a run without control still says how far its point landed from where it was aimed).
std::optional<ReynoldsTarget> reynolds_target(const scene::Scene& s, double re) {
  double target = s.reynolds_control.target;
  if (!(target > 0) && s.parameters.contains("re") && s.parameters["re"].is_number())
    target = s.parameters["re"].get<double>();
  if (!(target > 0)) return std::nullopt;
  ReynoldsTarget t{target, s.reynolds_control.tolerance, std::nullopt};
  if (std::isfinite(re)) t.on_target = std::abs(re / target - 1) <= *t.tolerance;
  return t;
}

// The phase-diagram labels, from everything recorded so far (not decided, with the reason, for
// runs that are not two settling disks or too short to tell).
RunLabels labels_of(const scene::Scene& s, const io::Trajectory& trajectory, RunStatus status,
                    double gravity_scale) {
  try {
    auto c = classify_trajectory(s, trajectory, gravity_scale);
    withhold_unless_done(c, status);
    return RunLabels::of_classification(std::move(c));
  } catch (const std::exception& e) {
    return RunLabels::undecided(std::string("the classifier failed: ") + e.what());
  }
}

// Each effect's time and report, for result.json.
template <class T>
json effects_report(scene::Simulation<T>& sim) {
  json effects = json::array();
  for (const auto& e : sim.loop().timings()) {
    effects.push_back({{"name", e.name}, {"seconds", e.seconds}});
    if (!e.report.is_null()) effects.back()["report"] = e.report;
  }
  return effects;
}

struct Measured {
  double re = NAN, settling_speed = NAN;
};

// Section 5's observables as a table beside the trajectory (observables.csv); the forces scaled
// by one body's buoyant weight (1 where there is no gravity). The measured Re and settling
// speed once there are four rows.
template <class T>
Measured write_observables(const scene::Scene& s, scene::Simulation<T>& sim,
                           const io::Trajectory& trajectory, const body::Vec3& window_gravity,
                           const fs::path& dir) {
  Measured m;
  if (s.bodies.empty() || trajectory.bodies()[0].empty()) return m;
  const auto& b0 = sim.bodies()[0];
  const double w = std::abs(b0.density() - 1) * b0.shape().volume() * window_gravity.norm();
  const auto obs = analysis::observables(trajectory, equivalent_diameter(s), w > 0 ? w : 1.0,
                                         s.viscosity, s.gravity);
  const analysis::SiScale si{s.si.dx, s.si.dt, s.si.mass_unit()};
  analysis::write_csv(obs, io::RunDirectory{dir}.observables(), s.si.on ? &si : nullptr);
  if (trajectory.bodies()[0].size() >= 4) m = {obs.re_measured, obs.settling_speed};
  return m;
}

// A scene written in SI: the conversion beside the lattice values, to read the run back.
json si_report(const scene::Scene& s, const body::Vec3& gravity, double settling_speed,
               std::int64_t done) {
  const double dt2 = s.si.dt * s.si.dt;
  return {
      {"settling_speed_m_per_s",
       std::isfinite(settling_speed) ? json(settling_speed * s.si.dx / s.si.dt) : json(nullptr)},
      {"gravity_used_m_per_s2",
       {gravity.x() * s.si.dx / dt2, gravity.y() * s.si.dx / dt2, gravity.z() * s.si.dx / dt2}},
      {"kinematic_viscosity_m2_per_s", s.viscosity * s.si.dx * s.si.dx / s.si.dt},
      {"simulated_seconds", double(done) * s.si.dt}};
}

// Steps from `first` to `last`, or until the labels settle, a signal stops it or a step
// throws (the status and message in r): the last step done.
template <class T>
std::int64_t step_through(scene::Simulation<T>& sim, RunOutputs<T>& out, SettleWatch& watch,
                          StabilityMonitor& monitor, const RunOptions& o, std::int64_t first,
                          std::int64_t last, RunResult& r) {
  std::int64_t done = first - 1;
  try {
    for (std::int64_t k = first; k <= last; ++k) {
      sim.step();
      done = k;
      // Before anything of this step is recorded: no non-finite value reaches the outputs (a
      // step that may be the last, a check's, is checked in full).
      monitor.after_step(k, sim.fluid(), sim.bodies(), sim.loop().world().hydro,
                         k == last || watch.due(k));
      if (const auto* levels = sim.levels())
        monitor.check_level(k, levels->coarse(), k == last || watch.due(k));
      if ((stop_requested || k == o.stop_at) && k < last) {
        out.drain(k);
        r.status = RunStatus::interrupted;
        r.message = fmt::format(
            "stopped by a signal at step {}; checkpoint written, continue with --resume", k);
        break;
      }
      out.after_step(k);
      if (watch.settled_at(k, out.trajectory())) break;
    }
  } catch (...) {
    record_exception(r, done);
  }
  return done;
}

template <class T>
RunResult run_typed(const scene::Scene& s, const RunOptions& o) {
  const StartingPoint start = prepare_directory(s, o);
  scene::Simulation<T> sim(s);
  const std::int64_t steps = o.steps > 0 ? o.steps : s.steps;
  SettleWatch watch(s, steps);
  const std::int64_t last = watch.last_step();
  RunOutputs<T> out(s, o, sim, steps, last);
  const std::int64_t first = start.resume ? out.resume() : 1;
  const bool ended = start.resume && watch.replay(out.trajectory(), first - 1);
  // Every level's mass (a refined run's fine window gains and loses fluid as it moves).
  const auto fluid_mass = [&] {
    return sim.levels() ? 8 * sim.levels()->total_mass() : sim.fluid().total_mass();
  };
  const double mass0 = fluid_mass();  // (of this leg, on a resume)
  StabilityLimits limits;
  limits.fluid_every = std::max(1, o.health_every);
  StabilityMonitor monitor(limits);
  monitor.set_mass(mass0);
  out.start_clock(first);
  RunResult r;
  r.status = RunStatus::done;
  const std::int64_t done =
      ended ? first - 1 : step_through(sim, out, watch, monitor, o, first, last, r);
  out.finish();
  const double secs = out.seconds();
  r.steps = done;
  // The gravity the bodies fell under at the end (the Reynolds controller may have scaled it),
  // and its mean after the controller's early fall, which scales the forces for the labels.
  const auto& handed = sim.loop().world().shared.template get<scene::GravityScale>();
  const body::Vec3 gravity = handed.now * s.gravity;
  const double label_scale = std::isfinite(handed.window_mean) ? handed.window_mean : handed.now;
  const body::Vec3 window_gravity = label_scale * s.gravity;
  const auto& trajectory = out.trajectory();
  const auto [re, settling_speed] = write_observables(s, sim, trajectory, window_gravity, o.out);
  RunRecord& rec = r.record;
  rec.status = r.status;
  rec.message = r.message;
  rec.scene = s.name;
  rec.scene_hash = scene_identity(s);
  rec.code = CodeVersion{build_version(), build_commit(), lattice::simd_target()};
  rec.parameters = s.parameters;
  rec.steps = done;
  rec.steps_requested = steps;
  rec.until_settled = watch.report(done, r.status);
  rec.cells = s.shape.cells();
  rec.seconds = secs;
  rec.mlups = secs > 0 ? out.updates_done() / secs * 1e-6 : 0.0;
  if (first > 1) rec.resumed_from = first - 1;
  rec.checkpoint_rejected = start.checkpoint_rejected;
  rec.checkpoints_rejected = start.rejections;
  rec.effects = effects_report(sim);
  rec.precision = name_of(s.fidelity.precision);
  rec.mass_drift = (fluid_mass() - mass0) / double(s.shape.cells());
  rec.stability = monitor.summary();
  rec.diverged_at = r.diverged;
  if (std::isfinite(re)) rec.re_measured = re;
  rec.re_method =
      "eq 5.2: the mean velocity along gravity (-y without gravity) of the lowest body over the "
      "second half, x d_eq / nu";
  if (std::isfinite(settling_speed)) rec.settling_speed = settling_speed;
  rec.gravity_used = gravity;
  rec.gravity_window_mean = window_gravity;
  // A scene written in SI: the conversion beside the lattice values, to read the run back.
  if (s.si.on) {
    rec.si_frame = scene::to_json(s)["si_frame"];
    rec.si = si_report(s, gravity, settling_speed, done);
  }
  if (auto flow = flow_report(s, trajectory); !flow.is_null()) rec.flow = flow;
  rec.reynolds = reynolds_target(s, re);
  rec.labels = labels_of(s, trajectory, r.status, label_scale);
  write_run_record(o.out, rec);
  stop_requested = 0;  // a later run in this process starts afresh
  return r;
}

}  // namespace

RunResult run_scene(const scene::Scene& s, const RunOptions& o) {
  return lattice::with_storage_type(
      s.fidelity.precision, [&](auto storage) { return run_typed<decltype(storage)>(s, o); });
}

}  // namespace settler::run
