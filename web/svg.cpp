// SVG drawings (see svg.hpp).
#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "analysis/classifier.hpp"
#include "job_state.hpp"

namespace settler::web {

using nlohmann::json;

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += c;
    }
  return o;
}

namespace {

using analysis::kLowConfidence;

// Marker shapes and colours: patterns 1-10 (Figure 20a), regimes (Figure 20b).
const char* kPatternColour[11] = {"#888",    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
const char* kPatternShape[11] = {"circle", "circle", "square",  "diamond",  "triangle", "star",
                                 "cross",  "square", "diamond", "triangle", "star"};

std::string marker(const std::string& shape, double x, double y, double r, const std::string& fill,
                   const std::string& stroke) {
  const std::string style =
      fmt::format("fill=\"{}\" stroke=\"{}\" stroke-width=\"1.2\"", fill, stroke);
  if (shape == "square")
    return fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" {}/>",
                       x - r, y - r, 2 * r, 2 * r, style);
  if (shape == "diamond")
    return fmt::format(
        "<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" {}/>", x,
        y - 1.3 * r, x + 1.3 * r, y, x, y + 1.3 * r, x - 1.3 * r, y, style);
  if (shape == "triangle")
    return fmt::format("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" {}/>", x,
                       y - 1.3 * r, x + 1.2 * r, y + 0.9 * r, x - 1.2 * r, y + 0.9 * r, style);
  if (shape == "star") {
    std::string pts;
    for (int k = 0; k < 10; ++k) {
      const double a = -M_PI / 2 + k * M_PI / 5, rr = k % 2 ? 0.5 * r : 1.4 * r;
      pts += fmt::format("{:.1f},{:.1f} ", x + rr * std::cos(a), y + rr * std::sin(a));
    }
    return fmt::format("<polygon points=\"{}\" {}/>", pts, style);
  }
  if (shape == "cross")
    return fmt::format(
        "<path d=\"M{:.1f},{:.1f} L{:.1f},{:.1f} M{:.1f},{:.1f} L{:.1f},{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"2.5\" fill=\"none\"/>",
        x - r, y - r, x + r, y + r, x - r, y + r, x + r, y - r, fill == "none" ? stroke : fill);
  return fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" {}/>", x, y, r, style);
}

struct LogAxes {
  double x0, x1, y0, y1;  // data range (log10)
  double left, top, width, height;
  double px(double v) const { return left + (std::log10(v) - x0) / (x1 - x0) * width; }
  double py(double v) const { return top + height - (std::log10(v) - y0) / (y1 - y0) * height; }
};

std::string log_frame(const LogAxes& a, const std::string& title) {
  std::string s = fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" stroke=\"#333\"/>", a.left,
      a.top, a.width, a.height);
  for (int e = int(std::floor(a.x0)); e <= int(std::ceil(a.x1)); ++e)
    for (int m = 1; m < 10; ++m) {
      const double v = m * std::pow(10.0, e), lv = std::log10(v);
      if (lv < a.x0 - 1e-9 || lv > a.x1 + 1e-9) continue;
      const double x = a.px(v);
      s += fmt::format("<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"{3}\"/>",
                       x, a.top + a.height, a.top + a.height - (m == 1 ? 7 : 4),
                       m == 1 ? "#333" : "#777");
      if (m == 1)
        s += fmt::format(
            "<text x=\"{:.1f}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>", x,
            a.top + a.height + 15, fmt::format("{:g}", v));
    }
  for (int e = int(std::floor(a.y0)); e <= int(std::ceil(a.y1)); ++e)
    for (int m = 1; m < 10; ++m) {
      const double v = m * std::pow(10.0, e), lv = std::log10(v);
      if (lv < a.y0 - 1e-9 || lv > a.y1 + 1e-9) continue;
      const double y = a.py(v);
      s += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\"/>",
                       a.left, a.left + (m == 1 ? 7 : 4), y, y, m == 1 ? "#333" : "#777");
      if (m == 1)
        s += fmt::format(
            "<text x=\"{}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"end\">{}</text>",
            a.left - 5, y + 4, fmt::format("{:g}", v));
    }
  s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">Re</text>",
                   a.left + a.width / 2, a.top + a.height + 32);
  s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\">I*</text>",
                   a.left - 48, a.top + a.height / 2);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"13\" font-weight=\"bold\">{}</text>",
                   a.left, a.top - 8, xml_escape(title));
  return s;
}

}  // namespace

namespace {

// The paper's statements beneath the points (see svg.hpp); returns the SVG and counts them.
std::string reference_overlay(const json& reference, const LogAxes& a, const LogAxes& b,
                              const std::string regimes[4], const char* const regime_colour[4]) {
  std::string s = "<g class=\"reference\">";
  for (const auto& e : reference.value("entries", json::array())) {
    const double istar = e.value("istar", 0.0);
    if (!(istar > 0)) continue;
    const std::string tip = xml_escape(fmt::format(
        "paper, {} ({}): I* {:g}, {}; patterns {}, contact {}; section {}", e.value("id", "?"),
        e.value("certainty", "?"), istar,
        e.value("kind", "") == "range"
            ? fmt::format("Re {:g}-{:g}", e.value("re_from", 0.0), e.value("re_to", 0.0))
            : fmt::format("Re {:g}", e.value("re", 0.0)),
        e.value("patterns", json::array()).dump(), e.value("contact_regimes", json::array()).dump(),
        e.value("source", json::object()).value("section", "?")));
    for (int panel = 0; panel < 2; ++panel) {
      const LogAxes& ax = panel == 0 ? a : b;
      const json allowed = e.value(panel == 0 ? "patterns" : "contact_regimes", json::array());
      if (allowed.empty()) continue;  // the paper says nothing of this panel here
      std::string colour = "#999";
      if (allowed.size() == 1) {
        if (panel == 0 && allowed[0].is_number_integer())
          colour = kPatternColour[std::clamp(allowed[0].get<int>(), 0, 10)];
        for (int k = 0; k < 4 && panel == 1; ++k)
          if (allowed[0] == regimes[k]) colour = regime_colour[k];
      }
      const double y = std::clamp(ax.py(istar), ax.top, ax.top + ax.height);
      if (e.value("kind", "") == "range") {
        const double x0 = std::clamp(ax.px(e.value("re_from", 1.0)), ax.left, ax.left + ax.width);
        const double x1 = std::clamp(ax.px(e.value("re_to", 1.0)), ax.left, ax.left + ax.width);
        s += fmt::format(
            "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"12\" fill=\"{}\" "
            "fill-opacity=\"0.18\" class=\"reference-range\"><title>{}</title></rect>",
            x0, y - 6, std::max(1.0, x1 - x0), colour, tip);
      } else {
        s += fmt::format(
            "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"11\" fill=\"none\" stroke=\"{}\" "
            "stroke-width=\"1.5\" stroke-dasharray=\"3,2\" class=\"reference-point\"><title>{}"
            "</title></circle>",
            std::clamp(ax.px(e.value("re", 1.0)), ax.left, ax.left + ax.width), y, colour, tip);
      }
    }
  }
  return s + "</g>";
}

const std::string kRegimes[] = {
    name_of(analysis::ContactRegime::enduring), name_of(analysis::ContactRegime::multiple),
    name_of(analysis::ContactRegime::single), name_of(analysis::ContactRegime::none)};
const char* const kRegimeColour[] = {"#d62728", "#ff7f0e", "#2ca02c", "#1f77b4"};
const char* const kRegimeShape[] = {"circle", "square", "triangle", "diamond"};

// One point of the diagram as drawn: where (the measured Re once finished), its labels, and the
// tooltip with the job, its measured Re and each label with its confidence.
struct DiagramPoint {
  bool finished = false, off_target = false;
  double re = 0, istar = 0;
  int pattern = 0;
  std::string regime, tip;
  long job = 0;
};

// Nothing for a point with no positive Re or I* (not drawn), before its other fields are read.
std::optional<DiagramPoint> diagram_point(const json& p) {
  DiagramPoint d;
  d.finished = p.value("state", "") == name_of(orchestrator::JobState::done);
  d.re = d.finished && p["re_measured"].is_number() ? p["re_measured"].get<double>()
                                                    : p["re"].get<double>();
  d.istar = p["istar"];
  if (!(d.re > 0) || !(d.istar > 0)) return std::nullopt;
  d.pattern = p["pattern"].is_number_integer() ? p["pattern"].get<int>() : 0;
  d.regime = p.value("contact_regime", analysis::kUnclassified);
  d.job = p["job"];
  // A finished run whose measured Re missed its target's tolerance (issue 17).
  d.off_target =
      d.finished && p.value("re_on_target", json()).is_boolean() && !p["re_on_target"].get<bool>();
  const auto confidence_of = [&](const char* key) {
    const json c = p.value(key, json());
    return c.is_number() ? fmt::format(" (confidence {:.2f})", c.get<double>()) : std::string();
  };
  const bool measured = d.finished && p.value("re_measured", json()).is_number();
  const std::string re_text =
      measured ? fmt::format("Re {:g} measured (target {:g}{})", d.re, p["re"].get<double>(),
                             d.off_target ? ", off target" : "")
               : fmt::format("Re {:g} (target)", d.re);
  d.tip = xml_escape(fmt::format(
      "job {}: I* {:g}, {}, {}, pattern {}{}, contact {}{}", d.job, d.istar, re_text,
      p.value("state", "?"), d.pattern ? std::to_string(d.pattern) : analysis::kUnclassified,
      confidence_of("pattern_confidence"), d.regime, confidence_of("contact_confidence")));
  return d;
}

// The point in one panel (0: patterns, 1: contact regimes), a link to its job: faded when its
// label is of low confidence, hatched when it changes with d_eq, ringed when off its target.
std::string panel_marker(const json& p, const DiagramPoint& d, int panel, const LogAxes& ax,
                         const std::string& job_link) {
  const double x = std::clamp(ax.px(d.re), ax.left, ax.left + ax.width);
  const double y = std::clamp(ax.py(d.istar), ax.top, ax.top + ax.height);
  std::string shape = "circle", colour = "#999";
  if (panel == 0 && d.pattern) shape = kPatternShape[d.pattern], colour = kPatternColour[d.pattern];
  for (int k = 0; k < 4 && panel == 1; ++k)
    if (d.regime == kRegimes[k]) shape = kRegimeShape[k], colour = kRegimeColour[k];
  const bool labelled = panel == 0 ? d.pattern > 0 : d.regime != analysis::kUnclassified;
  const json confidence = p.value(panel == 0 ? "pattern_confidence" : "contact_confidence", json());
  const bool unsure =
      d.finished && labelled && confidence.is_number() && confidence.get<double>() < kLowConfidence;
  std::string s = fmt::format(
      "<a href=\"{5}{0}\" xlink:href=\"{5}{0}\" class=\"point{3}\" data-job=\"{0}\" "
      "data-panel=\"{1}\"><title>{2}</title>",
      d.job, panel, d.tip, unsure ? " low-confidence" : "", "", xml_escape(job_link));
  // The resolution check (a sweep's verify): a label that changes with d_eq is hatched.
  const json check = p.value("resolution", json());
  const json panel_agrees =
      check.is_object() ? check.value(panel == 0 ? "pattern" : "contact_regime", json()) : json();
  const bool unstable = panel_agrees.is_boolean() && !panel_agrees.get<bool>();
  if (unsure) s += "<g opacity=\"0.4\">";
  s += marker(shape, x, y, 6, d.finished && labelled ? colour : "none",
              d.finished ? (labelled ? "#222" : "#999") : "#bbb");
  if (unsure) s += "</g>";
  if (unstable)
    s += fmt::format(
        "<path d=\"M{:.1f},{:.1f}l9,-9M{:.1f},{:.1f}l9,-9\" stroke=\"#fff\" "
        "stroke-width=\"1.5\" class=\"resolution-unstable\"/>",
        x - 6.5, y + 2.5, x - 2.5, y + 6.5);
  if (d.off_target)
    s += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"9.5\" fill=\"none\" stroke=\"#c00\" "
        "stroke-dasharray=\"2,2\" class=\"off-target\"/>",
        x, y);
  if (panel == 0 && d.pattern)
    s += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"8\" text-anchor=\"middle\" "
        "pointer-events=\"none\">{}</text>",
        x, y + 3, d.pattern);
  return s + "</a>";
}

std::string diagram_legends(int drawn, bool with_reference) {
  std::string s;
  double ly = 432;
  for (int p = 1; p <= 10; ++p) {
    const double x = 75 + (p - 1) % 5 * 75, y = ly + (p - 1) / 5 * 18;
    s += marker(kPatternShape[p], x, y, 5, kPatternColour[p], "#222");
    s += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" font-size=\"11\">pattern {}</text>", x + 9,
                     y + 4, p);
  }
  for (int k = 0; k < 4; ++k) {
    const double x = 575 + k * 95;
    s += marker(kRegimeShape[k], x, ly, 5, kRegimeColour[k], "#222");
    s += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" font-size=\"11\">{}</text>", x + 9, ly + 4,
                     kRegimes[k]);
  }
  s += fmt::format(
      "<text x=\"575\" y=\"{:.0f}\" font-size=\"10\" fill=\"#666\">hollow: queued, running or "
      "unclassified (at the target Re); faded: confidence below {:g};</text>"
      "<text x=\"575\" y=\"{:.0f}\" font-size=\"10\" fill=\"#666\">hatched: changes with d_eq; "
      "dashed red ring: off its target Re; {} point(s)</text>",
      ly + 22, kLowConfidence, ly + 35, drawn);
  if (with_reference)
    s += fmt::format(
        "<text x=\"75\" y=\"{:.0f}\" font-size=\"10\" fill=\"#666\">beneath: the paper's "
        "statements (schema/reference/paper-diagram.json): shaded bands its ranges, dashed rings "
        "its stated points, in the colour of the label it allows (grey: several)</text>",
        ly + 52);
  return s;
}

}  // namespace

std::string diagram_svg(const json& points, const std::string& title, const json& reference,
                        const std::string& job_link) {
  const int W = 1000, H = 500;
  LogAxes a{1, std::log10(3000.0), std::log10(2e-3), std::log10(0.5), 70, 50, 360, 320};
  LogAxes b = a;
  b.left = 570;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      "width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" font-family=\"sans-serif\" "
      "class=\"settler-diagram\"><text x=\"10\" y=\"20\" font-size=\"14\">{}</text>",
      W, H, W, H, xml_escape(title));
  s += log_frame(a, "(a) falling patterns");
  s += log_frame(b, "(b) contact regimes");
  if (reference.is_object()) s += reference_overlay(reference, a, b, kRegimes, kRegimeColour);
  int drawn = 0;
  for (const auto& p : points) {
    const auto d = diagram_point(p);
    if (!d) continue;
    s += panel_marker(p, *d, 0, a, job_link) + panel_marker(p, *d, 1, b, job_link);
    ++drawn;
  }
  s += diagram_legends(drawn, reference.is_object());
  s += "</svg>";
  return s;
}

std::string line_plot_svg(const std::vector<Series>& series, const std::string& x_label,
                          const std::string& y_label, int width, int height) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  const double L = 60, T = 12, Wp = width - L - 15, Hp = height - T - 40;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * Wp; };
  auto py = [&](double y) { return T + Hp - (y - y0) / (y1 - y0) * Hp; };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" class=\"settler-plot\"><rect x=\"{}\" y=\"{}\" width=\"{}\" "
      "height=\"{}\" fill=\"white\" stroke=\"#333\"/>",
      width, height, width, height, L, T, Wp, Hp);
  auto nice_step = [](double span) {
    const double raw = span / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * mag >= raw) return m * mag;
    return 10 * mag;
  };
  for (double step = nice_step(x1 - x0), v = std::ceil(x0 / step) * step; v <= x1; v += step)
    s += fmt::format(
        "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#ddd\"/><text "
        "x=\"{0:.1f}\" y=\"{3}\" font-size=\"10\" text-anchor=\"middle\">{4:g}</text>",
        px(v), T, T + Hp, T + Hp + 13, std::abs(v) < 1e-12 ? 0.0 : v);
  for (double step = nice_step(y1 - y0), v = std::ceil(y0 / step) * step; v <= y1; v += step)
    s += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#ddd\"/><text "
        "x=\"{3}\" y=\"{4:.1f}\" font-size=\"10\" text-anchor=\"end\">{5:g}</text>",
        L, L + Wp, py(v), L - 4, py(v) + 3, std::abs(v) < 1e-12 ? 0.0 : v);
  const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#000", "#9467bd", "#ff7f0e"};
  int k = 0;
  for (const auto& se : series) {
    // A value that is not finite is a gap: the line stops there and starts again after it.
    std::string d;
    bool gap = true;
    for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
      if (!std::isfinite(se.x[i]) || !std::isfinite(se.y[i])) {
        gap = true;
        continue;
      }
      d += fmt::format("{}{:.1f},{:.1f}", gap ? (d.empty() ? "M" : " M") : " L", px(se.x[i]),
                       py(se.y[i]));
      gap = false;
    }
    const char* c = colours[k % 6];
    s += fmt::format(
        "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" "
        "class=\"series\"/>",
        d, c);
    s += fmt::format("<text x=\"{:.0f}\" y=\"{}\" font-size=\"11\" fill=\"{}\">{}</text>",
                     L + 8 + 130 * k, T + 14, c, xml_escape(se.label));
    ++k;
  }
  s += fmt::format("<text x=\"{:.0f}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
                   L + Wp / 2, height - 6, xml_escape(x_label));
  s += fmt::format(
      "<text x=\"14\" y=\"{0:.0f}\" font-size=\"11\" text-anchor=\"middle\" transform=\"rotate(-90 "
      "14 {0:.0f})\">{1}</text></svg>",
      T + Hp / 2, xml_escape(y_label));
  return s;
}

Series axis_series(std::string label, const std::vector<double>& x,
                   const std::vector<double>& angle, const std::vector<double>& theta) {
  Series s{std::move(label), {}, {}};
  const std::size_t n = std::min({x.size(), angle.size(), theta.size()});
  for (std::size_t i = 0; i < n; ++i) {
    // theta flips where the axis passes the horizontal in the y-z plane; phi where it passes it
    // near x (theta then stays continuous): either jump of more than 90 deg is a gap.
    if (i > 0 &&
        (std::abs(theta[i] - theta[i - 1]) > 90 || std::abs(angle[i] - angle[i - 1]) > 90)) {
      s.x.push_back(NAN);
      s.y.push_back(NAN);
    }
    s.x.push_back(x[i]);
    s.y.push_back(angle[i]);
  }
  return s;
}

}  // namespace settler::web
