// `settler classify DIR`: re-analyses a finished (or interrupted) run from DIR/scene.json and
// DIR/trajectory.h5 and prints its features, labels and confidence as JSON (stdout). Exit 0
// when it could be analysed (a label may still be unclassified, with the reason), 2 when
// the directory is not a readable run. --until STEP labels the run as it stood after STEP.
#include <cstdio>
#include <memory>
#include <string>

#include "run/classify_run.hpp"
#include "verbs.hpp"

namespace settler::cli {

void add_classify(CLI::App& app) {
  auto* c = app.add_subcommand(
      "classify", "Label a run directory with its falling pattern and contact regime (JSON)");
  auto dir = std::make_shared<std::string>();
  c->add_option("dir", *dir, "Run directory (written by settler run)")->required();
  auto until = std::make_shared<std::int64_t>(0);
  c->add_option("--until", *until,
                "Label the run as it stood after this step (what a shorter run would have been)")
      ->check(CLI::PositiveNumber);
  c->callback([dir, until] {
    const auto j = run::classify_directory(*dir, *until);
    std::printf("%s\n", j.dump(2).c_str());
  });
}

}  // namespace settler::cli
