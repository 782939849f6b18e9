// Server-side SVG: the phase diagram in the style of the paper's Figure 20 (panel a: the ten
// patterns by marker; panel b: the four contact regimes; Re and I* on log axes; each point at
// its measured Re and linked to its job page) and simple line plots for a job's observables.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace settler::web {

// points: rows of {job, istar, re, re_measured, pattern (1..10 or "unclassified"),
// contact_regime, state}. Finished points sit at their measured Re (the target where there is
// none); unfinished ones are drawn hollow at the target Re.
// reference: the paper's diagram as data (schema/reference/paper-diagram.json), drawn beneath
// the points: a range as a band at its I*, a stated point as a dashed ring, each in the colour
// of the label the paper allows there (grey where it allows several); null: none.
std::string diagram_svg(const nlohmann::json& points, const std::string& title,
                        const nlohmann::json& reference = nullptr);

struct Series {
  std::string label;
  std::vector<double> x, y;
};

// One panel: the series against a shared x axis, axes with ticks, a legend.
std::string line_plot_svg(const std::vector<Series>& series, const std::string& x_label,
                          const std::string& y_label, int width = 560, int height = 220);

// Escapes &, <, >, " and ' for text and attributes.
std::string xml_escape(const std::string& s);

}  // namespace settler::web
