// `settler run SCENE.json --out DIR`: one simulation, with progress on the terminal and its
// results in DIR (see engine/run/run.hpp). Exit code 0 done, 3 diverged, 4 interrupted by
// SIGTERM or Ctrl-C (checkpointed: --resume continues), 2 failed or bad input.
#include <omp.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "input.hpp"
#include "run/run.hpp"
#include "scene/two_disk.hpp"
#include "verbs.hpp"

namespace settler::cli {

void add_run(CLI::App& app) {
  auto* run = app.add_subcommand("run", "Run one scene; results, trajectory and fields in --out");
  auto scene_path = std::make_shared<std::string>();
  auto o = std::make_shared<run::RunOptions>();
  auto out = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(0);
  auto quiet = std::make_shared<bool>(false);
  run->add_option("scene", *scene_path, "Scene document (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", *out, "Results directory")->required();
  run->add_option("--steps", o->steps, "Steps (default: the scene's run.steps)")
      ->check(whole_number_in(1, 1000000000000));
  run->add_option("--threads", *threads, "OpenMP threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", *quiet, "No progress line");
  auto progress_file = std::make_shared<std::string>();
  run->add_option("--progress-file", *progress_file,
                  "Write {step, steps, mlups, eta_seconds} there every ~2 s (for a supervisor)");
  run->add_option("--health-every", o->health_every,
                  "Steps between checks of the whole fluid for instability (bodies: every step)")
      ->check(CLI::PositiveNumber)
      ->default_str("20");
  auto force = std::make_shared<bool>(false);
  run->add_flag("--force", *force,
                "Run a scene the validation refuses (tau at 1/2, disks thinner than a link, ...)");
  auto strict = std::make_shared<bool>(false);
  run->add_flag("--strict", *strict,
                "Refuse a scene with warnings too (an SI box rounded to cells, tau near 1/2, ...)");
  run->add_flag("--resume", o->resume, "Continue from --out's checkpoint (the same scene)");
  run->callback([scene_path, o, out, threads, quiet, progress_file, force, strict] {
    const nlohmann::json doc = read_json_document(*scene_path);
    const auto s = scene::scene_from_json(doc);
    // The limits of scene validation, before anything runs: errors stop it (unless --force),
    // naming the knob to turn.
    bool refused = false;
    for (const auto& f : scene::check_validity(s)) {
      const bool error = f.error || *strict;
      std::fprintf(stderr, "settler run: %s: %s%s%s\n",
                   error ? (*force    ? "error (forced)"
                            : f.error ? "error"
                                      : "warning (--strict)")
                         : "warning",
                   f.field.c_str(), f.field.empty() ? "" : ": ", f.message.c_str());
      refused = refused || (error && !*force);
    }
    if (refused) throw CLI::RuntimeError(2);
    if (*threads > 0) omp_set_num_threads(*threads);
    o->out = *out;
    o->progress = !*quiet;
    o->progress_file = *progress_file;
    run::install_stop_handlers();  // SIGTERM / Ctrl-C: checkpoint, then stop (exit 4)
    const auto r = run::run_scene(s, *o);
    std::printf("%s after %lld steps%s%s; results in %s/result.json\n", name_of(r.status).c_str(),
                (long long)r.steps, r.message.empty() ? "" : ": ", r.message.c_str(), out->c_str());
    if (r.status != run::RunStatus::done) throw CLI::RuntimeError(run::exit_code(r.status));
  });
}

}  // namespace settler::cli
