// The job page's snapshot figure and animation (see motion_view.hpp).
#include "motion_view.hpp"
#include "io/run_directory.hpp"

#include "job_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "run/classify_run.hpp"
#include "svg.hpp"

namespace settler::web {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* kBodyColour[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
const char* colour(std::size_t b) {
  return kBodyColour[b % 4];
}

double rounded(double v) {
  return std::round(v * 1000) / 1000;
}

json outline_json(const analysis::Outline& o) {
  json a = json::array();
  for (const auto& p : o) a.push_back({rounded(p[0]), rounded(p[1])});
  return a;
}

}  // namespace

std::optional<analysis::Motion> job_motion(const fs::path& dir, std::size_t frames,
                                           std::vector<std::string>* names) {
  const io::RunDirectory run{dir};
  const fs::path scene_path = run.scene(), trajectory_path = run.trajectory();
  // Plain files only: HDF5 would follow a link and block on a FIFO.
  if (!plain_file(trajectory_path) || !plain_file(scene_path)) return std::nullopt;
  const auto text = read_plain_file(scene_path);
  if (!text) return std::nullopt;
  json doc;
  try {
    doc = json::parse(*text);
  } catch (const json::exception& e) {
    throw std::runtime_error("scene.json: " + std::string(e.what()));
  }
  const auto s = scene::scene_from_json(doc);
  const auto t = io::Trajectory::read(trajectory_path);
  if (t.bodies().size() != s.bodies.size())
    throw std::runtime_error("trajectory.h5 and scene.json disagree on the number of bodies");
  std::vector<std::shared_ptr<const body::Shape>> owned;
  std::vector<const body::Shape*> shapes;
  for (const auto& b : s.bodies) {
    owned.push_back(scene::make_shape(b));
    shapes.push_back(owned.back().get());
  }
  if (names) *names = t.names();
  return analysis::motion(shapes, t, run::equivalent_diameter(s), s.gravity, frames);
}

namespace {

// The snapshot figure's geometry: each plane's bounds, the scale, margins and panels.
struct SnapshotFrame {
  double h0[2], h1[2], v0, v1, scale, L, T, H, W[2], X0[2];
};

// One plane of the snapshot figure (0: y-z, 1: x-y): its frame, ticks and every frame's outlines.
std::string snapshot_panel(const analysis::Motion& m, const SnapshotFrame& g, int p) {
  const double *h0 = g.h0, *h1 = g.h1, *W = g.W, *X0 = g.X0;
  const double v0 = g.v0, v1 = g.v1, scale = g.scale, L = g.L, T = g.T, H = g.H;
  const char* titles[2] = {"y-z plane", "x-y plane"};
  const char* across[2] = {"z / d_eq", "x / d_eq"};
  std::string s;
  // Centre the drawing in a panel wider than it.
  const double mid = X0[p] + W[p] / 2, hm = (h0[p] + h1[p]) / 2;
  auto px = [&](double h) { return mid + (h - hm) * scale; };
  auto py = [&](double v) { return T + (v1 - v) * scale; };
  s += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"white\" "
      "stroke=\"#333\"/><text x=\"{:.1f}\" y=\"{}\" font-size=\"12\" "
      "text-anchor=\"middle\">{}</text><text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" "
      "text-anchor=\"middle\">{}</text>",
      X0[p], T, W[p], H, mid, T - 8, titles[p], mid, T + H + 28, across[p]);
  // Ticks every 1, 2, 5 or 10 d_eq, about eight down the fall.
  const double span = v1 - v0;
  double step = 1;
  for (double c : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (span / c <= 10) {
      step = c;
      break;
    }
  for (double v = std::ceil(v0 / step) * step; v <= v1; v += step) {
    s += fmt::format(
        "<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#eee\"/>", X0[p],
        X0[p] + W[p], py(v), py(v));
    if (p == 0)
      s += fmt::format(
          "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"end\">{:g}</text>", L - 4,
          py(v) + 3, std::abs(v) < 1e-9 ? 0.0 : v);
  }
  for (double h = std::ceil(h0[p]); h <= h1[p]; h += 1)
    s += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\">{:g}</text>",
        px(h), T + H + 13, std::abs(h) < 1e-9 ? 0.0 : h);
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    const auto& f = m.frames[i];
    const auto& outlines = p == 0 ? f.yz : f.xy;
    for (std::size_t b = 0; b < outlines.size(); ++b) {
      std::string d;
      for (const auto& q : outlines[b])
        d += fmt::format("{}{:.1f},{:.1f}", d.empty() ? "M" : "L", px(q[0]), py(q[1]));
      s += fmt::format(
          "<path class=\"outline\" data-frame=\"{}\" data-body=\"{}\" d=\"{}Z\" fill=\"{}\" "
          "fill-opacity=\"{}\" stroke=\"{}\" stroke-width=\"1.1\"{}/>",
          i, b, d, colour(b), f.touching ? "0.55" : "0", colour(b),
          f.at_wall ? " stroke-dasharray=\"3 2\"" : "");
    }
  }
  return s;
}

}  // namespace

std::string motion_svg(const analysis::Motion& m, const std::vector<std::string>& names) {
  // Bounds of each plane's outlines over every frame (the vertical axis, y, is shared).
  double h0[2] = {1e300, 1e300}, h1[2] = {-1e300, -1e300}, v0 = 1e300, v1 = -1e300;
  for (const auto& f : m.frames)
    for (int p = 0; p < 2; ++p)
      for (const auto& o : p == 0 ? f.yz : f.xy)
        for (const auto& q : o) {
          h0[p] = std::min(h0[p], q[0]), h1[p] = std::max(h1[p], q[0]);
          v0 = std::min(v0, q[1]), v1 = std::max(v1, q[1]);
        }
  if (m.frames.empty()) h0[0] = h0[1] = v0 = -1, h1[0] = h1[1] = v1 = 1;
  for (int p = 0; p < 2; ++p) h0[p] -= 0.3, h1[p] += 0.3;
  v0 -= 0.3, v1 += 0.3;
  // One scale for both axes and both planes: the true shapes, tall figure capped at 640 px.
  const double widest = std::max(h1[0] - h0[0], h1[1] - h0[1]);
  const double scale = std::min({24.0, 640 / (v1 - v0), 320 / widest});
  const double L = 46, T = 28, gap = 30, H = (v1 - v0) * scale;
  double W[2], X0[2];
  for (int p = 0; p < 2; ++p) W[p] = std::max(110.0, (h1[p] - h0[p]) * scale);
  X0[0] = L, X0[1] = L + W[0] + gap;
  const double width = X0[1] + W[1] + 12, height = T + H + 76;
  const SnapshotFrame g{{h0[0], h0[1]}, {h1[0], h1[1]}, v0, v1, scale, L, T, H,
                        {W[0], W[1]},   {X0[0], X0[1]}};
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 "
      "0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\" class=\"settler-motion\">",
      width, height);
  for (int p = 0; p < 2; ++p) s += snapshot_panel(m, g, p);
  s += fmt::format(
      "<text x=\"{}\" y=\"{:.1f}\" font-size=\"11\" transform=\"rotate(-90 {} {:.1f})\" "
      "text-anchor=\"middle\">y / d_eq</text>",
      12, T + H / 2, 12, T + H / 2);
  std::string legend;
  for (std::size_t b = 0; b < names.size(); ++b)
    legend += fmt::format("<tspan fill=\"{}\">{}</tspan>  ", colour(b), xml_escape(names[b]));
  s += fmt::format(
      "<text x=\"{0}\" y=\"{1:.1f}\" font-size=\"11\">{2}</text><text x=\"{0}\" "
      "y=\"{3:.1f}\" font-size=\"10\" fill=\"#555\">{4} snapshots {5:.2f} d_eq of fall "
      "apart</text><text x=\"{0}\" y=\"{6:.1f}\" font-size=\"10\" fill=\"#555\">filled: in "
      "contact; dashed: at a wall</text></svg>",
      12, T + H + 44, legend, T + H + 57, m.frames.size(),
      m.frames.size() > 1 ? m.total_fall / double(m.frames.size() - 1) : 0.0, T + H + 69);
  return s;
}

json motion_json(const analysis::Motion& m, const std::vector<std::string>& names) {
  json frames = json::array(), contacts = json::array();
  for (const auto& f : m.frames) {
    json centre = json::array(), yz = json::array(), xy = json::array();
    for (const auto& c : f.centre) centre.push_back({rounded(c[0]), rounded(c[1]), rounded(c[2])});
    for (const auto& o : f.yz) yz.push_back(outline_json(o));
    for (const auto& o : f.xy) xy.push_back(outline_json(o));
    frames.push_back({{"step", f.step},
                      {"fall", rounded(f.fall)},
                      {"touching", f.touching},
                      {"at_wall", f.at_wall},
                      {"centre", centre},
                      {"yz", yz},
                      {"xy", xy}});
  }
  for (const auto& c : m.contacts)
    contacts.push_back({{"a", c.a},
                        {"b", c.b},
                        {"first", c.first},
                        {"last", c.last},
                        {"fall_first", rounded(c.fall_first)},
                        {"fall_last", rounded(c.fall_last)}});
  return {{"bodies", names},
          {"total_fall", rounded(m.total_fall)},
          {"frames", frames},
          {"contacts", contacts}};
}

// The animation's script: the window follows the pair down; the horizontal origin stays at
// the release. JOB and LIVE are replaced by the job's id and whether it is running.
const char* const kAnimationScript = R"JS(
(() => {
const svg = document.getElementById('animation'), scrub = document.getElementById('scrub');
const button = document.getElementById('play'), NS = 'http://www.w3.org/2000/svg';
const colours = ['#d62728', '#1f77b4', '#2ca02c', '#9467bd'];
const W = 520, PW = 245, PH = 300, TOP = 22, GAP = 10;
let m = null, frame = 0, playing = true;
function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  parent.appendChild(e);
  return e;
}
function draw() {
  if (!m || !m.frames.length) return;
  const f = m.frames[frame];
  svg.replaceChildren();
  const cy = f.centre.reduce((a, c) => a + c[1], 0) / f.centre.length;
  let half = 2.5;
  for (const o of f.yz.concat(f.xy))
    for (const q of o) half = Math.max(half, Math.abs(q[1] - cy) + 0.5);
  for (const o of f.yz.concat(f.xy)) for (const q of o) half = Math.max(half, Math.abs(q[0]) + 0.5);
  const defs = el('defs', {}, svg);
  [['yz', 2, 'y-z plane'], ['xy', 0, 'x-y plane']].forEach(([key, axis, title], p) => {
    const x0 = 5 + p * (PW + GAP), s = PH / (2 * half);
    const X = (h) => x0 + PW / 2 + h * s, Y = (v) => TOP + PH / 2 - (v - cy) * s;
    el('rect', {x: x0, y: TOP, width: PW, height: PH}, el('clipPath', {id: 'clip' + p}, defs));
    el('rect', {x: x0, y: TOP, width: PW, height: PH, fill: 'white', stroke: '#333'}, svg);
    el('text', {x: x0 + PW / 2, y: TOP - 6, 'font-size': 12, 'text-anchor': 'middle'}, svg)
        .textContent = title;
    const g = el('g', {'clip-path': 'url(#clip' + p + ')'}, svg);
    f.centre.forEach((_, b) => {
      const pts = m.frames.slice(0, frame + 1)
          .map((q) => X(q.centre[b][axis]).toFixed(1) + ',' + Y(q.centre[b][1]).toFixed(1));
      el('polyline', {points: pts.join(' '), fill: 'none', stroke: colours[b % 4],
                      'stroke-opacity': 0.35}, g);
    });
    f[key].forEach((o, b) => {
      const d = 'M' + o.map((q) => X(q[0]).toFixed(1) + ',' + Y(q[1]).toFixed(1)).join('L') + 'Z';
      el('path', {d, class: 'anim-outline', fill: colours[b % 4],
                  'fill-opacity': f.touching ? 0.85 : 0.35,
                  stroke: f.touching ? '#000' : colours[b % 4], 'stroke-width': 1.2}, g);
    });
  });
  const ty = TOP + PH + 26, tw = W - 10;
  const T = (v) => 5 + (m.total_fall > 0 ? v / m.total_fall : 0) * tw;
  el('rect', {x: 5, y: ty, width: tw, height: 10, fill: '#eee', stroke: '#999'}, svg);
  for (const c of m.contacts)
    el('rect', {x: T(c.fall_first), y: ty, width: Math.max(1.5, T(c.fall_last) - T(c.fall_first)),
                height: 10, fill: c.a < 0 ? '#ff7f0e' : '#d62728', class: 'contact-span'}, svg);
  el('line', {x1: T(f.fall), x2: T(f.fall), y1: ty - 4, y2: ty + 14, stroke: '#000',
              'stroke-width': 2}, svg);
  el('text', {x: 5, y: ty + 28, 'font-size': 11}, svg).textContent =
      'fall ' + f.fall.toFixed(2) + ' of ' + m.total_fall.toFixed(2) + ' d_eq, step ' + f.step +
      (f.touching ? ', in contact' : '') + (f.at_wall ? ', at a wall' : '');
  el('text', {x: 5, y: ty + 41, 'font-size': 10, fill: '#555'}, svg).textContent =
      'the bar: the whole fall, contact episodes red between the bodies, orange at a wall';
  svg.setAttribute('data-frame', frame);
  scrub.value = frame;
}
function load() {
  fetch('/api/v1/jobs/' + JOB + '/motion').then((r) => (r.ok ? r.json() : null)).then((j) => {
    if (!j || !j.frames.length) return;
    m = j;
    scrub.max = m.frames.length - 1;
    if (frame >= m.frames.length) frame = 0;
    draw();
  });
}
button.addEventListener('click', () => {
  playing = !playing;
  button.textContent = playing ? 'pause' : 'play';
});
scrub.addEventListener('input', () => { frame = Number(scrub.value); draw(); });
setInterval(() => {
  if (playing && m) { frame = (frame + 1) % m.frames.length; draw(); }
}, 120);
load();
if (LIVE)
  setInterval(() => {
    load();
    fetch('/api/v1/jobs/' + JOB + '/motion.svg').then((r) => (r.ok ? r.text() : null))
        .then((t) => { if (t) document.getElementById('snapshots').innerHTML = t; });
  }, 10000);
})();
)JS";

std::string motion_animation_html(std::int64_t id, bool live) {
  std::string script = kAnimationScript;
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"JOB", std::to_string(id)},
                                   {"LIVE", live ? "true" : "false"}})
    for (std::size_t at; (at = script.find(key)) != std::string::npos;)
      script.replace(at, key.size(), value);
  return "<svg id=\"animation\" class=\"settler-animation\" data-frame=\"-1\" width=\"520\" "
         "height=\"392\" viewBox=\"0 0 520 392\" font-family=\"sans-serif\"></svg>"
         "<div><button id=\"play\">pause</button> <input id=\"scrub\" type=\"range\" min=\"0\" "
         "max=\"0\" value=\"0\" style=\"width:360px\"></div><script>" +
         script + "</script>";
}

}  // namespace settler::web
