// A campaign report: one self-contained HTML document to send (figures as inline SVG, no script,
// nothing fetched). Per campaign: the phase diagram in both panels over the paper's statements,
// the agreement per entry and in total (`settler diagram --compare paper`), what the runs cost
// (d_eq, steps, hours), and a card per job with its labels, their confidence and reasons, the
// snapshots of the motion, the plots against Y*, and the code, scene and fidelity behind it.
// Cards start on a new page when printed (`settler report --pdf` prints it with chromium).
// Works on a stopped daemon's state and on jobs without labels.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "store.hpp"

namespace settler::web {

// Jobs with their results, the diagram's points (the API's /api/v1/diagram).
nlohmann::json diagram_points(orchestrator::Store& store, const std::string& campaign);

// campaign empty: every campaign, each in its own section. Throws std::invalid_argument for a
// campaign the store does not hold.
std::string campaign_report(orchestrator::Store& store, const std::filesystem::path& state,
                            const std::string& campaign = "");

}  // namespace settler::web
