// settler-near-contact: one approach run (near_contact.hpp) and its tables. For spheres, the
// force resisting the approach over Brenner's exact value at gaps from 0.01 to 1 radius: the
// lattice's alone, and with the model added at several hand-offs (evaluated offline on the same
// run; the run's own model as recorded), with the box's factor, measured at gaps of 1.5-2
// radii, divided out of the lattice's part (the model is for unbounded fluid). For disks, the
// total force in units of mu U d_c and its largest step-to-step change across the hand-off
// against the ripple before it. Examples:
//   settler-near-contact --case sphere-wall --size 8 --speed 0.001
//   settler-near-contact --case disk-pair --size 15 --speed 0.002 --handoff 0.5 --json
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "near_contact.hpp"

using namespace settler::validation;
using nlohmann::json;

namespace {

const std::vector<double> kHandoffs = {0, 0.25, 0.5, 0.75, 1.0};  // 0: the paper's eps0

std::string handoff_label(double h) {
  return h == 0 ? "paper" : fmt::format("{:g}", h);
}

json sphere_tables(const ApproachRun& run) {
  const double a = run.radius;
  const auto over_exact = [&run](double box, auto part) {
    return [&run, box, part](const ApproachStep& st) {
      return part(st, box) / exact_force(run, st.gap);
    };
  };
  const auto lattice_only = [](const ApproachStep& st, double box) { return st.resolved / box; };
  const double box = mean_over_cell(run, 1.75 * a, over_exact(1.0, lattice_only));
  json by_radius = json::array();
  for (double g : {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0}) {
    const double gap = g * a;
    json row = {{"gap_radii", g}, {"gap_cells", gap}};
    row["resolved"] = mean_over_cell(run, gap, over_exact(box, lattice_only));
    row["total_recorded"] =
        mean_over_cell(run, gap, over_exact(box, [](const ApproachStep& st, double b) {
                         return st.resolved / b + st.lubrication;
                       }));
    for (double h : kHandoffs)
      row["total"][handoff_label(h)] =
          mean_over_cell(run, gap, over_exact(box, [&run, h](const ApproachStep& st, double b) {
                           return st.resolved / b + model_force(run, st.gap, h);
                         }));
    by_radius.push_back(row);
  }
  // Where the lattice stops following the exact force: its ratio at gaps in cells.
  json by_cells = json::array();
  for (double gap : {3.0, 2.0, 1.5, 1.0, 0.75, 0.5, 0.4, 0.3, 0.2, 0.1})
    if (gap < run.setup.start_gap * a - 1)
      by_cells.push_back({{"gap_cells", gap},
                          {"resolved", mean_over_cell(run, gap, over_exact(box, lattice_only))}});
  return {{"box_factor", box}, {"by_radius", by_radius}, {"resolved_by_cells", by_cells}};
}

// Disks: the total force (lattice + the run's model) over mu U d_c at gaps in cells, and the
// continuity across the hand-off.
json disk_tables(const ApproachRun& run) {
  const double unit = run.viscosity * run.setup.speed * run.setup.size;
  json rows = json::array();
  for (double gap : {3.0, 2.0, 1.5, 1.0, 0.75, 0.5, 0.3, 0.2, 0.1, 0.05, 0.02})
    if (gap < run.setup.start_gap * run.radius - 1)
      rows.push_back(
          {{"gap_cells", gap},
           {"gap_dc", gap / run.setup.size},
           {"resolved",
            mean_over_cell(run, gap, [&](const ApproachStep& st) { return st.resolved / unit; })},
           {"total", mean_over_cell(run, gap, [&](const ApproachStep& st) {
              return (st.resolved + st.lubrication) / unit;
            })}});
  // Reynolds' squeeze film, the exact force for parallel faces at gaps small against the face
  // (3 pi mu V R^4 / 2 h^3, V the closing speed), in the same unit.
  const bool pair = run.setup.kind == Approach::disk_pair;
  const double closing = (pair ? 2 : 1) * run.setup.speed;
  const double face_r = 0.5 * run.setup.size;
  const auto film = [&](double h) {
    return 3 * std::numbers::pi * run.viscosity * closing * std::pow(face_r, 4) / (2 * h * h * h) /
           unit;
  };
  // Averaged over the same steps as the forces (the mean of 1/h^3 over [h/2, 3h/2] is 1.78 /
  // h^3), at each step's middle (a step's gap is the one it starts from).
  for (auto& r : rows) {
    r["film"] = mean_over_cell(run, r["gap_cells"].get<double>(), [&](const ApproachStep& st) {
      return film(st.gap - 0.5 * closing);
    });
    r["total_over_film"] = r["total"].get<double>() / r["film"].get<double>();
  }
  // The largest step-to-step change of the total below a gap of 2 cells (the start's transient
  // is not near contact), where it happens, and the median change.
  std::vector<double> changes;
  double largest = 0, largest_at = 0;
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const auto& p = run.steps[k - 1];
    const auto& q = run.steps[k];
    if (q.gap >= 2) continue;
    const double d = std::abs(q.resolved + q.lubrication - p.resolved - p.lubrication) / unit;
    changes.push_back(d);
    if (d > largest) largest = d, largest_at = q.gap;
  }
  // ... relative to the total there (its mean magnitude over the 20 steps around: the total
  // grows as 1/h^3, and a pair's may pass through zero).
  double largest_rel = 0, largest_rel_at = 0;
  const auto total_at = [&](std::size_t k) {
    return run.steps[k].resolved + run.steps[k].lubrication;
  };
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    if (run.steps[k].gap >= 2) continue;
    double around = 0;
    int n = 0;
    for (std::size_t j = k > 10 ? k - 10 : 0; j < std::min(run.steps.size(), k + 10); ++j, ++n)
      around += std::abs(total_at(j));
    const double d = std::abs(total_at(k) - total_at(k - 1));
    if (around > 0 && d * n / around > largest_rel)
      largest_rel = d * n / around, largest_rel_at = run.steps[k].gap;
  }
  // The step where the model first acts, the change of the total there, and the largest
  // step-to-step change over the 40 steps before.
  int first = -1;
  for (std::size_t k = 0; k < run.steps.size(); ++k)
    if (run.steps[k].lubrication != 0) {
      first = int(k);
      break;
    }
  json out = {{"rows", rows}};
  if (!changes.empty()) {
    std::nth_element(changes.begin(), changes.begin() + changes.size() / 2, changes.end());
    out["largest_change"] = largest;
    out["largest_change_gap_cells"] = largest_at;
    out["median_change"] = changes[changes.size() / 2];
    out["largest_relative_change"] = largest_rel;
    out["largest_relative_change_gap_cells"] = largest_rel_at;
  }
  if (first > 41) {
    auto total = [&](int k) { return run.steps[k].resolved + run.steps[k].lubrication; };
    double before = 0;
    for (int k = first - 40; k < first - 1; ++k)
      before = std::max(before, std::abs(total(k + 1) - total(k)));
    out["handoff_gap_cells"] = run.steps[first].gap;
    out["jump_at_handoff"] = std::abs(total(first) - total(first - 1)) / unit;
    out["ripple_before"] = before / unit;
  }
  return out;
}

void print(const ApproachRun& run, const json& t) {
  const auto& s = run.setup;
  std::printf("%s  size %g  speed %g  tau %g%s  box %dx%dx%d  mu %.4f  Re %.3f  %.0f s\n",
              approach_name(s.kind).c_str(), s.size, s.speed, s.tau,
              s.magic_q ? " (s_q magic)" : "", run.shape[0], run.shape[1], run.shape[2],
              run.viscosity, 2 * run.radius * s.speed / run.viscosity, run.seconds);
  if (t.contains("box_factor")) {
    std::printf("box factor (lattice / exact at gaps of 1.5-2 radii): %.4f\n",
                t["box_factor"].get<double>());
    std::printf("%8s %8s %9s %9s", "gap/a", "cells", "lattice", "run");
    for (double h : kHandoffs) std::printf(" %9s", ("h=" + handoff_label(h)).c_str());
    std::printf("   (force / exact)\n");
    for (const auto& r : t["by_radius"]) {
      std::printf("%8.3f %8.3f %9.4f %9.4f", r["gap_radii"].get<double>(),
                  r["gap_cells"].get<double>(), r["resolved"].get<double>(),
                  r["total_recorded"].get<double>());
      for (double h : kHandoffs) std::printf(" %9.4f", r["total"][handoff_label(h)].get<double>());
      std::printf("\n");
    }
    std::printf("lattice alone / exact by gap in cells:");
    for (const auto& r : t["resolved_by_cells"])
      std::printf("  %g: %.3f", r["gap_cells"].get<double>(), r["resolved"].get<double>());
    std::printf("\n");
  } else {
    std::printf("%9s %9s %12s %12s %12s %9s   (force / mu U d_c)\n", "cells", "gap/d_c", "lattice",
                "total", "film", "tot/film");
    for (const auto& r : t["rows"])
      std::printf("%9.3f %9.4f %12.4f %12.4f %12.4f %9.4f\n", r["gap_cells"].get<double>(),
                  r["gap_dc"].get<double>(), r["resolved"].get<double>(), r["total"].get<double>(),
                  r["film"].get<double>(), r["total_over_film"].get<double>());
    if (t.contains("largest_change"))
      std::printf(
          "largest step change of the total %.4f at gap %.3f cells (median %.4f); largest "
          "relative to the total %.4f at gap %.3f cells\n",
          t["largest_change"].get<double>(), t["largest_change_gap_cells"].get<double>(),
          t["median_change"].get<double>(), t["largest_relative_change"].get<double>(),
          t["largest_relative_change_gap_cells"].get<double>());
    if (t.contains("jump_at_handoff"))
      std::printf("hand-off at gap %.3f cells: total changes by %.4f, steps before by up to %.4f\n",
                  t["handoff_gap_cells"].get<double>(), t["jump_at_handoff"].get<double>(),
                  t["ripple_before"].get<double>());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A body driven towards a wall or another body: lattice and near-contact forces"};
  ApproachSetup s;
  std::string kind = "sphere-wall";
  bool as_json = false;
  app.add_option("--case", kind, "sphere-wall, sphere-pair, disk-wall, disk-pair")
      ->capture_default_str();
  app.add_option("--size", s.size, "Sphere radius or disk diameter, cells")->capture_default_str();
  app.add_option("--aspect", s.aspect, "Disk l/d")->capture_default_str();
  app.add_option("--speed", s.speed, "Speed of each moving body, cells/step")
      ->capture_default_str();
  app.add_option("--tau", s.tau, "Relaxation time")->capture_default_str();
  app.add_option("--box", s.box, "Box side in radii (disks: d_c/2)")->capture_default_str();
  app.add_option("--start-gap", s.start_gap, "Starting gap in radii")->capture_default_str();
  app.add_option("--end-gap", s.end_gap, "Last gap in radii")->capture_default_str();
  app.add_option("--handoff", s.handoff_cells, "The model's hand-off in cells (0: the paper's)")
      ->capture_default_str();
  app.add_option("--face-handoff", s.face_handoff_cells,
                 "Disks: the squeeze film's hand-off in cells (0: no film, the paper's law)")
      ->capture_default_str();
  app.add_option("--interpolation", s.interpolation, "simple, linear or quadratic bounce-back")
      ->capture_default_str();
  app.add_option("--collision", s.collision, "The collision operator: mrt, trt, bgk or rr")
      ->capture_default_str();
  app.add_flag("--magic-q", s.magic_q, "Tie MRT's s_q to tau (Lambda = 3/16)");
  app.add_flag("--json", as_json, "One JSON document instead of the tables");
  CLI11_PARSE(app, argc, argv);
  try {
    s.kind = approach_from_name(kind);
    const ApproachRun run = run_approach(s);
    const json t = kind.rfind("sphere", 0) == 0 ? sphere_tables(run) : disk_tables(run);
    if (as_json) {
      json doc = t;
      doc["case"] = kind;
      doc["size"] = s.size;
      doc["speed"] = s.speed;
      doc["tau"] = s.tau;
      doc["magic_q"] = s.magic_q;
      doc["collision"] = s.collision;
      doc["interpolation"] = s.interpolation;
      doc["handoff_cells"] = s.handoff_cells;
      doc["face_handoff_cells"] = s.face_handoff_cells;
      doc["box"] = run.shape;
      doc["seconds"] = run.seconds;
      doc["reynolds"] = 2 * run.radius * s.speed / run.viscosity;
      std::cout << doc.dump() << "\n";
    } else {
      print(run, t);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settler-near-contact: %s\n", e.what());
    return 2;
  }
}
