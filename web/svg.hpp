// Server-side SVG: the phase diagram in the style of the paper's Figure 20 (panel a: the ten
// patterns by marker; panel b: the four contact regimes; Re and I* on log axes; each point at
// its measured Re and linked to its job page) and simple line plots for a job's observables.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace settler::web {

// points: rows of {job, istar, re, re_measured, pattern (1..10 or kUnclassified),
// contact_regime, state}. Finished points sit at their measured Re (the target where there is
// none); unfinished ones are drawn hollow at the target Re.
// reference: the paper's diagram as data (schema/reference/paper-diagram.json), drawn beneath
// the points: a range as a band at its I*, a stated point as a dashed ring, each in the colour
// of the label the paper allows there (grey where it allows several); null: none.
// job_link: what a point links to, before its job id ("/jobs/" on the service; "#job-" in the
// report, whose cards carry those ids).
std::string diagram_svg(const nlohmann::json& points, const std::string& title,
                        const nlohmann::json& reference = nullptr,
                        const std::string& job_link = "/jobs/");

struct Series {
  std::string label;
  std::vector<double> x, y;
};

// One panel: the series against a shared x axis, axes with ticks, a legend. A point whose x or
// y is not finite is a gap in its line.
std::string line_plot_svg(const std::vector<Series>& series, const std::string& x_label,
                          const std::string& y_label, int width = 560, int height = 220);

// An angle of a disk's axis (theta or phi) against x, with a gap wherever theta, or the angle
// itself, jumps by more than 90 deg between rows: the axis has no sign, so where it passes the
// horizontal theta goes from +90 to -90 and phi changes sign, which drawn joined would look like
// motion.
Series axis_series(std::string label, const std::vector<double>& x,
                   const std::vector<double>& angle, const std::vector<double>& theta);

// Escapes &, <, >, " and ' for text and attributes.
std::string xml_escape(const std::string& s);

}  // namespace settler::web
