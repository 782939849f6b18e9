// The refined box of a scene and the effect "refinement" (see refinement.hpp).
#include "scene/refinement.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::scene {

namespace {

const char* axis_name(int a) {
  return a == 0 ? "x" : (a == 1 ? "y" : "z");
}

int cells_along(const lattice::GridShape& g, int a) {
  return a == 0 ? g.nx : (a == 1 ? g.ny : g.nz);
}

bool periodic_along(const lattice::FluidConfig& c, int a) {
  return c.boundaries.faces[2 * a].kind == lattice::FaceKind::periodic;
}

// What the box must hold, in the scene's (fine) cells: every body's bounding sphere with its
// margin around it and its wake behind it (against gravity).
struct Extent {
  body::Vec3 lo, hi;
  body::Vec3 centre() const { return 0.5 * (lo + hi); }
};

Extent extent_of(const Scene& s, const std::vector<body::RigidBody>& bodies) {
  const Refinement& r = s.fidelity.refinement;
  const body::Vec3 up =
      s.gravity.norm() > 0 ? body::Vec3(-s.gravity.normalized()) : body::Vec3::Zero();
  Extent e{body::Vec3::Constant(INFINITY), body::Vec3::Constant(-INFINITY)};
  for (const auto& b : bodies) {
    const double d = std::cbrt(6 * b.shape().volume() / std::numbers::pi);
    const double reach = b.shape().bounding_radius() + r.margin * d;
    const body::Vec3 p = b.pose().position, wake = r.wake * d * up;
    for (int a = 0; a < 3; ++a) {
      e.lo[a] = std::min(e.lo[a], p[a] - reach + std::min(0.0, wake[a]));
      e.hi[a] = std::max(e.hi[a], p[a] + reach + std::max(0.0, wake[a]));
    }
  }
  return e;
}

// Where a fine point p lies from the box's lower corner, in coarse cells (in the periodic image
// nearest the box along a periodic axis).
double from_box(const refine::RefinedBox& box, const lattice::FluidConfig& coarse, int a,
                double p) {
  double d = p / 2 - box.lo[a];
  if (periodic_along(coarse, a)) {
    const double n = cells_along(coarse.shape, a), size = box.hi[a] - box.lo[a];
    d -= n * std::floor((d + (n - size) / 2) / n);
  }
  return d;
}

// Throws std::runtime_error if a body's bounding sphere, with the three fine cells its links
// reach, is not inside the box.
void check_inside(const refine::RefinedBox& box, const lattice::FluidConfig& coarse,
                  const std::vector<body::RigidBody>& bodies) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const body::Vec3 p = bodies[i].pose().position;
    const double r = (bodies[i].shape().bounding_radius() + 3) / 2;  // coarse cells
    for (int a = 0; a < 3; ++a) {
      const double d = from_box(box, coarse, a, p[a]);
      // Where the box reaches a wall the body cannot leave it that way (contacts hold it off
      // the wall, and the fine level holds the wall).
      const bool wall_lo = !periodic_along(coarse, a) && box.lo[a] == 0;
      const bool wall_hi = !periodic_along(coarse, a) && box.hi[a] == cells_along(coarse.shape, a);
      if ((!wall_lo && d - r < 0) || (!wall_hi && d + r > box.hi[a] - box.lo[a]))
        throw std::runtime_error(fmt::format(
            "refinement: body {} at ({:.2f}, {:.2f}, {:.2f}) left the refined box along {} "
            "(coarse cells {} to {}): the box reaches a resting wall, keeps 2 coarse cells from "
            "any other face, and grows with the bodies' spread only as far as the domain "
            "allows; a larger fidelity.refinement.margin gives it more room",
            i, p.x(), p.y(), p.z(), axis_name(a), box.lo[a], box.hi[a]));
    }
  }
}

// A size the box can take along axis a: between two resting walls one cell short of the space
// would lie one cell from a wall wherever it is (refine::validate()), so it takes the space.
int placeable(int size, const lattice::FluidConfig& coarse, int a) {
  const int n = cells_along(coarse.shape, a);
  const bool walls = !periodic_along(coarse, a) && refine::least_gap(coarse, 2 * a) == 0 &&
                     refine::least_gap(coarse, 2 * a + 1) == 0;
  return walls && size == n - 1 ? n : size;
}

refine::RefinedBox box_of_size(const Extent& e, const std::array<int, 3>& size,
                               const lattice::FluidConfig& coarse) {
  const body::Vec3 c = e.centre() / 2;
  return refine::box_around({c.x(), c.y(), c.z()}, size, coarse);
}

}  // namespace

lattice::FluidConfig coarse_config(const lattice::FluidConfig& scene_lattice) {
  lattice::FluidConfig c = scene_lattice;
  const auto& g = scene_lattice.shape;
  for (int a = 0; a < 3; ++a)
    if (cells_along(g, a) % 2 != 0)
      throw std::invalid_argument(fmt::format(
          "fidelity.refinement: the lattice has {} cells along {}; a refined run needs an even "
          "number on every axis (the coarse level has half)",
          cells_along(g, a), axis_name(a)));
  c.shape = {g.nx / 2, g.ny / 2, g.nz / 2};
  c.collision.tau = (scene_lattice.collision.tau - 0.5) / 2 + 0.5;
  for (auto& f : c.body_force) f *= 2;
  return c;
}

refine::RefinedBox refined_box(const Scene& s, const std::vector<body::RigidBody>& bodies,
                               const lattice::FluidConfig& coarse) {
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    if (s.bodies[i].motion != body::Motion::free)
      throw std::invalid_argument(fmt::format(
          "fidelity.refinement: body {} is not free; a refined box follows free bodies only",
          s.bodies[i].name));
  if (bodies.empty())
    throw std::invalid_argument("fidelity.refinement: a refined box needs a body to follow");
  const Extent e = extent_of(s, bodies);
  std::array<int, 3> size;
  for (int a = 0; a < 3; ++a)
    size[a] =
        placeable(static_cast<int>(std::ceil(e.hi[a] / 2) - std::floor(e.lo[a] / 2)), coarse, a);
  refine::RefinedBox box;
  try {
    box = box_of_size(e, size, coarse);
    refine::validate(box, coarse);
  } catch (const std::invalid_argument& x) {
    throw std::invalid_argument(fmt::format("fidelity.refinement: {}", x.what()));
  }
  try {
    check_inside(box, coarse, bodies);
  } catch (const std::runtime_error& x) {
    throw std::invalid_argument(fmt::format("fidelity.refinement: at the start, {}", x.what()));
  }
  return box;
}

coupling::LatticeFrame fine_frame(const refine::RefinedBox& box, const lattice::FluidConfig& coarse,
                                  const body::Vec3& near) {
  coupling::LatticeFrame f;
  for (int a = 0; a < 3; ++a) {
    // The fine lattice's first cell is the first sub-cell of the shell's coarse cell lo - 1.
    f.origin[a] = 2L * (box.lo[a] - 1);
    if (!periodic_along(coarse, a)) continue;
    f.period[a] = 2L * cells_along(coarse.shape, a);
    const double middle = f.origin[a] + (box.hi[a] - box.lo[a]) + 2;
    f.origin[a] += f.period[a] * std::lround((near[a] - middle) / double(f.period[a]));
  }
  return f;
}

std::vector<double> level_cells(const Scene& s) {
  if (s.fidelity.refinement.levels < 2) return {double(s.shape.cells())};
  const lattice::FluidConfig coarse = coarse_config(fluid_config(s));
  std::vector<body::RigidBody> bodies;
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    bodies.emplace_back(make_shape(s.bodies[i]), s.bodies[i].density, release_pose(s, i),
                        s.bodies[i].motion);
  const refine::RefinedBox box = refined_box(s, bodies, coarse);
  double fine = 1;
  for (int a = 0; a < 3; ++a) fine *= 2.0 * (box.hi[a] - box.lo[a]) + 4;
  return {fine, double(coarse.shape.cells())};
}

double cell_updates_per_step(const Scene& s) {
  const auto cells = level_cells(s);
  double updates = 0, share = 1;
  for (const double c : cells) {
    updates += share * c;
    share /= 2;
  }
  return updates;
}

namespace {

template <class T>
class RefinementEffect final : public Effect<T> {
 public:
  RefinementEffect(const Scene& s, refine::TwoLevelLattice<T>& levels)
      : scene_(s), levels_(levels) {
    const auto& b = levels.box();
    for (int a = 0; a < 3; ++a) size_[a] = b.hi[a] - b.lo[a];
    for (double f : levels.coarse().config().body_force) forced_ = forced_ || f != 0.0;
  }
  std::string name() const override { return "refinement"; }
  unsigned stages() const override { return kGeometry | kBoundaries | kLevels; }
  void run(Stage stage, World<T>& w) override {
    const auto t0 = std::chrono::steady_clock::now();
    double* spent = nullptr;
    if (stage == kGeometry) {
      if (resumed_) {
        // A resumed run: the window lies where the checkpoint's box put it.
        auto& window = w.shared.template get<FineWindow>();
        window.frame = fine_frame(levels_.box(), levels_.coarse().config(),
                                  extent_of(scene_, w.bodies).centre());
        ++window.moves;
        resumed_ = false;
      }
      if (levels_.fine_phase() == 0) follow(w);
      spent = &regrid_s_;
    } else if (stage == kBoundaries) {
      levels_.before_fine_step();
      spent = &coupling_s_;
    } else {
      // The tank bottom's force of this step (gravity_buoyancy set it on the fine level), for
      // the coarse sweep that ends the coarse step.
      // After the fine sweep the phase counts the fine steps done: 2 ends a coarse step.
      const bool coarse_step = levels_.fine_phase() == 2;
      if (forced_ && coarse_step) {
        lattice::Vec3 f = levels_.fine().config().body_force;
        for (auto& x : f) x *= 2;
        levels_.coarse().set_uniform_force(f);
      }
      levels_.after_fine_step();
      spent = coarse_step ? &coarse_s_ : &coupling_s_;
    }
    *spent += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // The box and, between the two fine steps of a coarse step, the coupling's contents in
  // flight; the levels' populations are in the checkpoint's fluid sections.
  void save(State& s) const override {
    const auto& b = levels_.box();
    s["box_lo"] = {double(b.lo[0]), double(b.lo[1]), double(b.lo[2])};
    s["box_hi"] = {double(b.hi[0]), double(b.hi[1]), double(b.hi[2])};
    s["moves"] = {double(moves_), double(resizes_)};
    s["in_flight"] = levels_.in_flight();
  }
  void restore(const State& s) override {
    const auto& lo = s.at("box_lo");
    // A checkpoint from before the box could grow holds its first size.
    const auto hi = s.find("box_hi");
    refine::RefinedBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = static_cast<int>(lo.at(a));
      b.hi[a] = hi != s.end() ? static_cast<int>(hi->second.at(a)) : b.lo[a] + size_[a];
      size_[a] = b.hi[a] - b.lo[a];
    }
    levels_.place_box(b);
    levels_.restore_in_flight(s.at("in_flight"));
    const auto& moves = s.at("moves");
    moves_ = static_cast<std::uint64_t>(moves.at(0));
    resizes_ = moves.size() > 1 ? static_cast<std::uint64_t>(moves[1]) : 0;
    resumed_ = true;
  }
  nlohmann::json report() const override {
    const auto& b = levels_.box();
    return {{"levels", 2},
            {"box_lo", b.lo},
            {"box_hi", b.hi},
            {"moves", moves_},
            {"resizes", resizes_},
            // Where its time went: moving the box (tables rebuilt), the shell's contents around
            // the fine sweeps, and the coalescence with the coarse sweep.
            {"seconds_regrid", regrid_s_},
            {"seconds_coupling", coupling_s_},
            {"seconds_coarse_step", coarse_s_},
            {"fine_cells", levels_.fine().shape().cells()},
            {"coarse_cells", levels_.coarse().shape().cells()}};
  }

 private:
  // The box follows the bodies by a coarse cell per axis. Where they have spread so that the
  // box no longer holds their margins, it grows to their extent and a coarse cell more on each
  // side (so that a slow spread does not resize it at every step), as far as the domain
  // allows; where they have closed in so that it is 2 cells wider than that, it shrinks to it.
  // A box's first size is less than 2 cells wider than the bodies' extent, so a run whose
  // bodies neither spread nor close keeps its first box, bit for bit.
  void follow(World<T>& w) {
    const auto& coarse = levels_.coarse().config();
    const Extent e = extent_of(scene_, w.bodies);
    bool resized = false;
    for (int a = 0; a < 3; ++a) {
      const double spread = (e.hi[a] - e.lo[a]) / 2;  // coarse cells
      const int largest = cells_along(coarse.shape, a) -
                          (periodic_along(coarse, a) ? 4
                                                     : refine::least_gap(coarse, 2 * a) +
                                                           refine::least_gap(coarse, 2 * a + 1));
      const int fitted =
          placeable(std::min(largest, static_cast<int>(std::ceil(spread)) + 2), coarse, a);
      const bool grow = spread > size_[a] && size_[a] < largest, shrink = fitted + 2 <= size_[a];
      if (!grow && !shrink) continue;
      size_[a] = fitted;
      resized = true;
    }
    const refine::RefinedBox target = box_of_size(e, size_, coarse);
    int moved = 0;
    if (resized) {
      levels_.resize_box(target);
      ++resizes_;
      moved = 1;
    } else {
      moved = levels_.follow(target);
    }
    check_inside(levels_.box(), coarse, w.bodies);
    if (moved == 0) return;
    moves_ += moved;
    auto& window = w.shared.template get<FineWindow>();
    window.frame = fine_frame(levels_.box(), coarse, e.centre());
    ++window.moves;
  }

  const Scene& scene_;
  refine::TwoLevelLattice<T>& levels_;
  std::array<int, 3> size_{};
  bool forced_ = false;
  std::uint64_t moves_ = 0, resizes_ = 0;
  double regrid_s_ = 0, coupling_s_ = 0, coarse_s_ = 0;
  bool resumed_ = false;  // restored from a checkpoint: the frame is set at the next step
};

}  // namespace

template <class T>
std::unique_ptr<Effect<T>> make_refinement(const Scene& s, refine::TwoLevelLattice<T>& levels) {
  return std::make_unique<RefinementEffect<T>>(s, levels);
}

template std::unique_ptr<Effect<float>> make_refinement(const Scene&,
                                                        refine::TwoLevelLattice<float>&);
template std::unique_ptr<Effect<double>> make_refinement(const Scene&,
                                                         refine::TwoLevelLattice<double>&);
template std::unique_ptr<Effect<lattice::Fp16s>> make_refinement(
    const Scene&, refine::TwoLevelLattice<lattice::Fp16s>&);

}  // namespace settler::scene
