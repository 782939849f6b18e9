// What the CLI shows of the store: the status of campaigns and running jobs (with progress
// and ETA read from each worker's progress.json), and results exported as CSV or JSON.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "store.hpp"

namespace settler::orchestrator {

// {"campaigns": [...with counts, progress and eta_seconds], "running": [...with step, steps,
//  mlups, eta_seconds], "daemon": pid or null}. cores: how many jobs' worth of threads run at
// once (for the campaign ETA).
nlohmann::json status(Store& store, const std::filesystem::path& state, int cores);
std::string status_table(const nlohmann::json& status);

std::string results_csv(const std::vector<ResultRow>& results);

// The phase diagram as text, one grid per (theta0, d2): I* down, Re across, each cell the
// pattern and contact regime of a finished job ("3/multiple" as "3 M"), or its state ("." queued,
// "~" running, "x" diverged, "!" failed, "-" cancelled, "?" unclassified).
std::string diagram_text(Store& store, const std::string& campaign = "");

// The pid in STATE/daemon.lock if a daemon holds the lock now, else 0.
long daemon_pid(const std::filesystem::path& state);
// The cores the running daemon uses (its --cores, from STATE/daemon.lock), or this machine's
// when none runs: what estimates and ETAs divide by.
int service_cores(const std::filesystem::path& state);
// The memory jobs may use: a running daemon's (settler serve --max-memory, else this machine's),
// or this machine's physical memory.
double service_memory(const std::filesystem::path& state);
// The storage problem a running daemon wrote into STATE/daemon.lock ("" if none).
std::string reported_storage_problem(const std::filesystem::path& state);

}  // namespace settler::orchestrator
