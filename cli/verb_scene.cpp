// `settler scene two-disk`: the paper's set-up as a scene document on stdout, after the
// validity limits (warnings and errors on stderr; an error means no scene and exit code 2).
// `settler scene presets`: the fidelity presets; `settler scene schema`: the JSON Schemas.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "estimate.hpp"
#include "input.hpp"
#include "scene/presets.hpp"
#include "scene/scene.hpp"
#include "scene/two_disk.hpp"
#include "sweep.hpp"
#include "verbs.hpp"

namespace settler::cli {

namespace {

double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

}  // namespace

void add_scene(CLI::App& app) {
  auto* scene = app.add_subcommand("scene", "Scene documents from the paper's set-ups");
  scene->require_subcommand(1);
  auto* two = scene->add_subcommand(
      "two-disk",
      "Two disks in tandem (paper section 3) at (I*, Re, theta0, d2): prints the scene JSON");
  auto p = std::make_shared<scene::TwoDiskParameters>();
  auto precision = std::make_shared<std::string>("float");
  auto collision = std::make_shared<std::string>("mrt");
  auto interpolation = std::make_shared<std::string>("quadratic");
  two->add_option("--istar", p->istar, "Dimensionless moment of inertia I* (eq 1.1)")->required();
  two->add_option("--re", p->re, "Reynolds number on d_eq (eq 5.2)")->required();
  two->add_option("--theta0", p->theta0, "Initial pitch, degrees")->required();
  two->add_option("--d2", p->d2, "Initial distance of the centres, in d_eq")->required();
  two->add_option("--deq", p->deq, "Equivalent diameter in cells")->capture_default_str();
  two->add_option("--u-ref", p->u_ref, "Lattice velocity budget (expected fall speed)")
      ->capture_default_str();
  two->add_option("--steps", p->steps, "Steps (default: three domain heights at u_ref)")
      ->check(whole_number_in(1, 1'000'000'000'000));
  two->add_option("--tilt", p->perturbation.tilt,
                  "Largest turn of a disk's axis out of the release plane, degrees (seeded)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  two->add_option("--offset", p->perturbation.offset,
                  "Largest move of a disk along x, in d_eq (seeded)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  two->add_option("--seed", p->perturbation.seed, "Seed of the release perturbation")
      ->check(CLI::Range(std::int64_t(0), std::int64_t(1) << 53))
      ->capture_default_str();
  two->add_option("--settle-cap", p->until_settled.cap,
                  "Run past --steps until the labels settle, at most this many times --steps; "
                  "0 or 1: exactly --steps")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  two->add_flag("!--no-re-control", p->re_control,
                "Keep the Clift-based gravity (default: scale it during the early fall until the "
                "leading disk is at --re)");
  two->add_option("--trajectory-every", p->trajectory_every, "Steps between trajectory rows")
      ->capture_default_str();
  two->add_option("--checkpoint-every", p->checkpoint_every, "Steps between checkpoints")
      ->capture_default_str();
  two->add_option("--fields-every", p->fields_every, "Steps between field snapshots (0: none)")
      ->capture_default_str();
  two->add_option("--precision", *precision,
                  "Storage of the populations: float, double, or half (16 bits, IEEE FP16S)")
      ->check(CLI::IsMember(enum_names(lattice::Precision{}).names()))
      ->capture_default_str();
  two->add_option("--collision", *collision, "Collision operator")
      ->check(CLI::IsMember(enum_names(lattice::CollisionKind{}).names()))
      ->capture_default_str();
  two->add_option("--interpolation", *interpolation,
                  "The bodies' interpolated bounce-back: quadratic (the paper's), linear or simple")
      ->check(CLI::IsMember(enum_names(coupling::Interpolation{}).names()))
      ->capture_default_str();
  auto preset = std::make_shared<std::string>();
  const auto names = scene::fidelity_preset_names();
  two->add_option("--preset,--fidelity", *preset,
                  "A fidelity preset (settler scene presets); --deq, --u-ref, --precision, "
                  "--collision and --interpolation given beside it win")
      ->check(CLI::IsMember(names));
  two->callback([two, p, precision, collision, interpolation, preset] {
    if (!preset->empty()) {
      const auto& q = scene::fidelity_preset(*preset);
      if (two->count("--deq") == 0) p->deq = q.deq;  // --preset P sets these
      if (two->count("--u-ref") == 0) p->u_ref = q.u_ref;
      if (two->count("--precision") == 0) *precision = name_of(q.precision);
      if (two->count("--collision") == 0) *collision = name_of(q.collision);
      if (two->count("--interpolation") == 0) *interpolation = name_of(q.interpolation);
    }
    p->fidelity.precision = enum_from_name<lattice::Precision>(*precision, "--precision");
    p->fidelity.collision = enum_from_name<lattice::CollisionKind>(*collision, "--collision");
    p->fidelity.interpolation =
        enum_from_name<coupling::Interpolation>(*interpolation, "--interpolation");
    const auto s = scene::two_disk_scene(*p);
    bool stop = false;
    for (const auto& f : scene::check_validity(s, physical_memory())) {
      std::fprintf(stderr, "settler scene: %s: %s\n", f.error ? "error" : "warning",
                   f.message.c_str());
      stop = stop || f.error;
    }
    if (stop) throw CLI::RuntimeError(2);
    std::puts(scene::to_json(s).dump(2).c_str());
  });

  auto* list = scene->add_subcommand(
      "presets", "The fidelity presets: what each is for and what a job costs at it here");
  auto mlups = std::make_shared<double>(orchestrator::kFallbackMlupsPerThread);
  list->add_option("--mlups", *mlups,
                   "MLUPS per thread of a coupled two-disk step to cost them at (default: "
                   "measured here, docs/PERFORMANCE.md)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto threads = std::make_shared<int>(2);
  list->add_option("--threads", *threads, "Threads per job for the minutes")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  list->callback([mlups, threads] {
    std::printf("%-9s %6s %6s %-6s %10s %7s %9s %10s %8s  %s\n", "preset", "d_eq", "u_ref", "store",
                "cells", "steps", "updates", "s/job/thr", "min/job", "purpose");
    for (const auto& q : scene::fidelity_presets()) {
      // The Figure 12 point as the yardstick: cells x steps of one two-disk job.
      scene::TwoDiskParameters t;
      t.istar = 5.97e-3, t.re = 100, t.deq = q.deq, t.u_ref = q.u_ref;
      const auto s = scene::two_disk_scene(t);
      const double updates = double(s.shape.cells()) * double(s.steps);
      const double speedup =
          q.precision == lattice::Precision::half ? orchestrator::kHalfSpeedup : 1.0;
      const double per_thread = updates / (*mlups * speedup * 1e6);
      std::printf("%-9s %6g %6g %-6s %10lld %7lld %9.2e %10.0f %8.1f  %s\n", q.name.c_str(), q.deq,
                  q.u_ref, name_of(q.precision).c_str(), (long long)s.shape.cells(),
                  (long long)s.steps, updates, per_thread, per_thread / *threads / 60,
                  q.purpose.c_str());
    }
    std::printf(
        "\nA job runs at least its steps (three domain heights at u_ref) and, until its labels "
        "settle, at most %.1f x them; min/job: its least length on %d threads at %.0f MLUPS per "
        "thread (x %.1f with 16-bit storage).\n",
        scene::kDefaultUntilSettled.cap, *threads, *mlups, orchestrator::kHalfSpeedup);
  });

  // The JSON Schemas, from the readers' own tables (schema/*.schema.json are these; a test
  // keeps them equal, scripts/write-schemas.sh rewrites them).
  auto* schema = scene->add_subcommand("schema", "The JSON Schema of scene or sweep documents");
  auto which = std::make_shared<std::string>("scene");
  schema->add_option("document", *which, "scene or sweep")
      ->check(CLI::IsMember({"scene", "sweep"}))
      ->capture_default_str();
  schema->callback([which] {
    const auto j = *which == "scene" ? scene::scene_schema() : orchestrator::sweep_schema();
    std::puts(j.dump(2).c_str());
  });
}

}  // namespace settler::cli
