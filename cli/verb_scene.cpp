// `settler scene two-disk`: the paper's set-up as a scene document on stdout, after the
// validity limits (warnings and errors on stderr; an error means no scene and exit code 2).
// `settler scene presets`: the fidelity presets; `settler scene effects`: the effects and the
// keys each reads; `settler scene schema`: the JSON Schemas.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "estimate.hpp"
#include "input.hpp"
#include "scene/effect_registry.hpp"
#include "scene/presets.hpp"
#include "scene/refinement.hpp"
#include "scene/scene.hpp"
#include "scene/two_disk.hpp"
#include "scene/two_disk_knobs.hpp"
#include "sweep.hpp"
#include "table_flags.hpp"
#include "verbs.hpp"

namespace settler::cli {

namespace {

double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

// `scene two-disk`: the flags of the knob tables and the release's own, then the builder and
// the validity limits.
void add_two_disk(CLI::App* scene) {
  auto* two = scene->add_subcommand(
      "two-disk",
      "Two disks in tandem (paper section 3) at (I*, Re, theta0, d2): prints the scene JSON");
  auto p = std::make_shared<scene::TwoDiskParameters>();
  // The point, fidelity and run flags from the knob tables (scene/two_disk_knobs.hpp); the
  // release's own below.
  auto flags = std::make_shared<TableFlags<scene::TwoDiskParameters>>();
  flags->add(two, scene::two_disk_point_table(), *p, {"istar", "re", "theta0", "d2"});
  flags->add(two, scene::two_disk_fidelity_table(), *p, {}, {{"preset", "--preset,--fidelity"}});
  flags->add(two, scene::two_disk_run_table(), *p);
  // 0 is a stored job's word for the default; here it is refused (issue 38, 15).
  two->get_option("--steps")
      ->type_name("INT in [1, 10^12]")
      ->default_str("")
      ->description("Steps (default: three domain heights of fall at u_ref)")
      ->check(whole_number_in(1, scene::kMaxSteps).description(""));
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
  two->add_option("--friction", p->friction,
                  "Coulomb coefficient of the disks' solid contacts (0: the paper's normal law)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  two->add_flag("!--no-re-control", p->re_control,
                "Keep the Clift-based gravity (default: scale it during the early fall until the "
                "leading disk is at --re)");
  two->add_option("--fields-every", p->fields_every, "Steps between field snapshots (0: none)")
      ->capture_default_str();
  two->callback([p, flags] {
    flags->apply(*p);
    scene::resolve_low_viscosity(*p);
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
}

// `scene presets`: each preset's cost at the Figure 12 point.
void add_presets(CLI::App* scene) {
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
                "cells/step", "steps", "updates", "s/job/thr", "min/job", "purpose");
    for (const auto& q : scene::fidelity_presets()) {
      // The Figure 12 point as the yardstick: cells x steps of one two-disk job.
      scene::TwoDiskParameters t;
      t.istar = 5.97e-3, t.re = 100;
      scene::apply_preset(q, t);
      const auto s = scene::two_disk_scene(t);
      const auto cost = orchestrator::job_cost(s);
      const double updates = cost.updates, per_thread = cost.float_updates / (*mlups * 1e6);
      // Cell updates per step: every level's cells over its own steps (a refined preset's d_eq
      // is its coarse level's, which steps every second step).
      const double cells = scene::cell_updates_per_step(s);
      std::printf("%-9s %6g %6g %-6s %10lld %7lld %9.2e %10.0f %8.1f  %s\n", q.name.c_str(), q.deq,
                  q.u_ref, name_of(q.precision).c_str(), (long long)cells, (long long)s.steps,
                  updates, per_thread, per_thread / *threads / 60, q.purpose.c_str());
    }
    std::printf(
        "\nA job runs at least its steps (three domain heights at u_ref) and, until its labels "
        "settle, at most %.1f x them; min/job: its least length on %d threads at %.0f MLUPS per "
        "thread (x %.1f with 16-bit storage).\n",
        scene::kDefaultUntilSettled.cap, *threads, *mlups, orchestrator::kHalfSpeedup);
  });
}

// `scene effects`: the registry in its order, each effect with the scene keys it reads.
void add_effects(CLI::App* scene) {
  auto* list = scene->add_subcommand(
      "effects", "The effects a step can hold, in their order, with the scene keys each reads");
  list->callback([] {
    for (const auto& r : scene::effect_registry<float>()) {
      std::printf("%s\n", r.name);
      for (const char* key : r.knobs) {
        const auto s = scene::scene_key_schema(key);
        std::string what = s.value("description", "");
        if (what.size() > 88) what = what.substr(0, 85) + "...";
        std::printf("  %-28s %s\n", key, what.c_str());
      }
    }
    std::printf(
        "\nA scene gets an effect only when it needs it (docs/ARCHITECTURE.md, \"An effect\"); "
        "`settler run` writes the ones it ran, with their seconds, to result.json.\n");
  });
}

void add_schema(CLI::App* scene) {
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

}  // namespace

void add_scene(CLI::App& app) {
  auto* scene = app.add_subcommand("scene", "Scene documents from the paper's set-ups");
  scene->require_subcommand(1);
  add_two_disk(scene);
  add_presets(scene);
  add_effects(scene);
  add_schema(scene);
}

}  // namespace settler::cli
