// The state directory the queue's verbs share: its default (SETTLER_STATE or ./settler-state),
// the --state option, and its store opened for a verb.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "store.hpp"

namespace settler::cli {

std::string default_state();
void add_state_option(CLI::App* app, std::shared_ptr<std::string> state);
// The store of a state directory; without `create`, one that is not there is refused with a
// message that says what to do (commands other than serve and submit create none).
std::unique_ptr<orchestrator::Store> open_store(const std::string& state, bool create);

}  // namespace settler::cli
