// The verb table of the `settler` binary. Each verb parses its flags and calls into the layers
// below; none holds logic of its own.
#pragma once

#include <CLI/CLI.hpp>

namespace settler::cli {

void add_bench(CLI::App& app);
void add_demo(CLI::App& app);
void add_scene(CLI::App& app);
void add_run(CLI::App& app);
void add_classify(CLI::App& app);
void add_queue(CLI::App& app);  // serve, submit, status, cancel, retry, export, refine
void add_report(CLI::App& app);

}  // namespace settler::cli
