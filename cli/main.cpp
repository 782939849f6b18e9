// settler: particle-resolved simulations of two disks settling in a viscous fluid, swept over
// (I*, Re, theta0, d2), classified and served as a phase diagram. This is the entry point.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/build_info.hpp"
#include "lattice/stream_collide.hpp"
#include "verbs.hpp"

int main(int argc, char** argv) {
  // SETTLER_SIMD_TARGET=avx2 (or sse4, scalar): run the kernels on that target or a lesser one,
  // before anything dispatches. Inherited by the jobs a daemon starts.
  if (const char* t = std::getenv("SETTLER_SIMD_TARGET"); t && *t) {
    const std::string why = settler::lattice::limit_simd_target(t);
    if (!why.empty()) {
      std::fprintf(stderr, "settler: error: SETTLER_SIMD_TARGET: %s\n", why.c_str());
      return 2;
    }
  }
  CLI::App app{
      "settler: lattice Boltzmann simulations of settling disks, swept and classified.\n"
      "Run `settler <verb> --help` for the options of a verb."};
  std::string built;
  for (const auto& t : settler::lattice::simd_targets_built())
    built += (built.empty() ? "" : ", ") + t;
  app.set_version_flag("--version", std::string("settler ") + settler::build_version() + " (" +
                                        settler::build_commit() + ")\nSIMD target " +
                                        settler::lattice::simd_target() +
                                        " (built and runnable here: " + built + ")");
  app.require_subcommand(1);
  settler::cli::add_demo(app);
  settler::cli::add_bench(app);
  settler::cli::add_scene(app);
  settler::cli::add_run(app);
  settler::cli::add_classify(app);
  settler::cli::add_queue(app);
  settler::cli::add_report(app);
  // An unknown verb: name it and list the verbs (CLI11 would only say one is required).
  std::string verbs;
  bool known = false;
  for (const auto* sub : app.get_subcommands({})) {
    verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::fprintf(stderr, "settler: unknown verb '%s' (verbs: %s; see settler --help)\n", argv[1],
                 verbs.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settler: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
