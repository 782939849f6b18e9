// The state directory the queue's verbs share (see state_dir.hpp).
#include "state_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "daemon.hpp"

namespace settler::cli {

namespace fs = std::filesystem;
namespace orch = settler::orchestrator;

std::string default_state() {
  const char* env = std::getenv("SETTLER_STATE");
  return env && *env ? env : "settler-state";
}

void add_state_option(CLI::App* app, std::shared_ptr<std::string> state) {
  app->add_option("--state", *state, "State directory (database and job directories)")
      ->default_str(*state);
}

// The store of an existing state directory (commands other than serve and submit do not
// create one).
std::unique_ptr<orch::Store> open_store(const std::string& state, bool create) {
  if (!create && !fs::exists(fs::path(state) / "settler.db"))
    throw std::runtime_error(state +
                             ": no settler state here (submit a sweep or start settler "
                             "serve first, or pass --state)");
  if (create) orch::prepare_state_directory(state);
  return std::make_unique<orch::Store>(fs::path(state) / "settler.db");
}

}  // namespace settler::cli
