// Stability of the hard cases (issue 9). The monitor stops a blow-up within 20 steps of its
// onset and names the part and the quantity; the suite's cases (validation/hard_cases) are each
// refused before the run with the knob to turn, or stay bounded, or are stopped as diverged,
// and none stores a non-finite value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "hard_cases.hpp"
#include "io/trajectory.hpp"
#include "run/run.hpp"
#include "run/stability.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
namespace fs = std::filesystem;

namespace {

lattice::FluidConfig box(int n) {
  lattice::FluidConfig c;
  c.shape = {n, n, n};
  c.collision.tau = 0.8;
  return c;
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / "settler-test-hard" / name;
}

const validation::HardCase& find(const std::vector<validation::HardCase>& all,
                                 const std::string& name) {
  for (const auto& c : all)
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}

// Steps of a quiet lattice, each seen by the monitor; from `spoil_at` on, `spoil` damages it
// after every step (an instability that persists); returns the step it was caught at.
template <class T, class F>
std::int64_t first_alarm(lattice::FluidLattice<T>& fluid, std::int64_t spoil_at, F spoil,
                         std::string& part, std::string& quantity) {
  run::StabilityMonitor m;
  std::vector<body::RigidBody> none;
  for (std::int64_t k = 1; k <= 100; ++k) {
    fluid.step();
    if (k >= spoil_at) spoil(fluid);
    try {
      m.after_step(k, fluid, none, {}, false);
    } catch (const run::Diverged& d) {
      part = d.part, quantity = d.quantity;
      return d.step;
    }
  }
  return -1;
}

}  // namespace

TEST(StabilityMonitor, ANonFiniteValueInTheFluidIsCaughtAtTheNextScan) {
  lattice::FluidLattice<float> fluid(box(12));
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  std::string part, quantity;
  const auto at = first_alarm(
      fluid, 37,
      [](auto& f) { f.set_post_collision(5, 6, 7, 3, std::numeric_limits<float>::quiet_NaN()); },
      part, quantity);
  EXPECT_GE(at, 37);
  EXPECT_LE(at, 40);  // the next scan (every 20 steps)
  EXPECT_EQ(part, "fluid");
  EXPECT_EQ(quantity, "non-finite value");
}

// Review of issue 16: a 16-bit population that overflowed is the divergence itself, seen by the
// store's scan in a solid cell too, where the health check does not look.
TEST(StabilityMonitor, AnOverflowed16BitPopulationIsADivergence) {
  lattice::FluidLattice<lattice::Fp16s> fluid(box(12));
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  fluid.set_fluid(5, 6, 7, false);
  std::string part, quantity;
  const auto at = first_alarm(
      fluid, 37, [](auto& f) { f.set_post_collision(5, 6, 7, 3, lattice::Fp16s(1e30f)); }, part,
      quantity);
  EXPECT_GE(at, 37);
  EXPECT_LE(at, 40);
  EXPECT_EQ(part, "fluid");
  EXPECT_EQ(quantity, "population");
}

TEST(StabilityMonitor, AFluidSpeedPastTheLimitIsCaughtAtTheNextScan) {
  lattice::FluidLattice<float> fluid(box(12));
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  std::string part, quantity;
  // One population of 0.6 (delta form), held: the cell moves at about 0.4 along it.
  const auto at = first_alarm(
      fluid, 52, [](auto& f) { f.set_post_collision(4, 4, 4, 1, 0.6f); }, part, quantity);
  EXPECT_GE(at, 52);
  EXPECT_LE(at, 60);
  EXPECT_EQ(part, "fluid");
  EXPECT_TRUE(quantity == "speed" || quantity == "delta-rho") << quantity;
}

TEST(StabilityMonitor, ANonFiniteBodyOrForceIsCaughtTheSameStep) {
  lattice::FluidLattice<float> fluid(box(8));
  fluid.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  std::vector<body::RigidBody> bodies;
  bodies.emplace_back(std::make_shared<body::Sphere>(3.0), 1.2, body::Pose{});
  std::vector<body::Wrench> hydro(1);
  run::StabilityMonitor m;
  EXPECT_NO_THROW(m.after_step(3, fluid, bodies, hydro, false));
  hydro[0].torque.x() = std::numeric_limits<double>::infinity();
  try {
    m.after_step(4, fluid, bodies, hydro, false);
    FAIL() << "not caught";
  } catch (const run::Diverged& d) {
    EXPECT_EQ(d.step, 4);
    EXPECT_EQ(d.part, "hydrodynamics");
  }
  hydro[0].torque.setZero();
  auto p = bodies[0].pose();
  p.velocity.y() = std::nan("");
  bodies[0].set_pose(p);
  try {
    m.after_step(5, fluid, bodies, hydro, false);
    FAIL() << "not caught";
  } catch (const run::Diverged& d) {
    EXPECT_EQ(d.step, 5);
    EXPECT_EQ(d.part, "bodies");
  }
}

TEST(HardCases, ADivergingRunStopsWithinTwentyStepsOfTheOnsetAndStoresNothingNonFinite) {
  // Re 1000 at d_eq 4 with BGK: tau 0.50096, refused by the scene validation; run anyway.
  scene::TwoDiskParameters p;
  p.istar = 0.137, p.re = 4000, p.u_ref = 0.08, p.deq = 4, p.steps = 3000;
  p.trajectory_every = 10, p.checkpoint_every = 0;
  p.fidelity.collision = lattice::CollisionKind::bgk;
  const auto s = scene::two_disk_scene(p);
  bool refused = false;
  for (const auto& f : scene::check_validity(s)) refused = refused || f.error;
  EXPECT_TRUE(refused) << "the validation lets it through";
  // The onset: scanning every step.
  run::RunOptions every;
  every.out = scratch("onset");
  every.progress = false;
  every.health_every = 1;
  fs::remove_all(every.out);
  const auto onset = run::run_scene(s, every);
  ASSERT_EQ(onset.status, run::RunStatus::diverged) << "stable after all: pick a harder case";
  run::RunOptions o = every;
  o.out = scratch("diverged");
  o.health_every = 20;  // the default
  fs::remove_all(o.out);
  const auto r = run::run_scene(s, o);
  ASSERT_EQ(r.status, run::RunStatus::diverged);
  const auto at = (*r.record.diverged_at);
  EXPECT_GE(at["step"].get<std::int64_t>(),
            (*onset.record.diverged_at)["step"].get<std::int64_t>());
  EXPECT_LE(at["step"].get<std::int64_t>(),
            (*onset.record.diverged_at)["step"].get<std::int64_t>() + 20);
  // The record reads back as the daemon reads it (a value that was not finite is stored null).
  std::optional<run::RunRecord> back;
  ASSERT_NO_THROW(back = run::read_run_record(o.out));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->status, run::RunStatus::diverged);
  EXPECT_FALSE(at["part"].get<std::string>().empty());
  EXPECT_FALSE(at["quantity"].get<std::string>().empty());
  EXPECT_NE(r.message.find(fmt::format("step {}", at["step"].get<std::int64_t>())),
            std::string::npos)
      << r.message;
  // Nothing non-finite in what was stored.
  const auto t = io::Trajectory::read(o.out / "trajectory.h5");
  for (const auto& rows : t.bodies())
    for (const auto& row : rows) {
      EXPECT_TRUE(row.pose.position.allFinite() && row.pose.velocity.allFinite());
      EXPECT_TRUE(row.hydro.force.allFinite());
    }
  std::ifstream in(o.out / "result.json");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

TEST(HardCases, CoarseCasesAreRefusedNamingTheKnobOrStayBounded) {
  const auto all = validation::hard_cases();
  for (const auto& c : all) {
    const auto o = validation::run_hard_case(c, 4, 300, scratch("d4-" + c.name));
    SCOPED_TRACE(c.name + ": " + o.outcome + " " + o.message);
    EXPECT_FALSE(o.stored_non_finite);
    if (o.outcome == "refused") {
      EXPECT_TRUE(o.message.find("raise") != std::string::npos ||
                  o.message.find("lower") != std::string::npos);
      continue;
    }
    ASSERT_EQ(o.outcome, "bounded");
    ASSERT_TRUE(o.result && o.result->stability) << o.name;
    const auto& st = *o.result->stability;
    EXPECT_LT(st["max_fluid_speed"].get<double>(), 0.35);
    EXPECT_LT(std::abs(st["mass_drift_per_cell"].get<double>()), 1e-3);
    EXPECT_TRUE(std::isfinite(st["max_body_kinetic_energy"].get<double>()));
  }
  // What must be refused at d_eq 4: tau at the edge and disks thinner than a diagonal link.
  for (const char* name : {"re1000", "thinnest", "theta0", "theta80", "d2-0.94"})
    EXPECT_EQ(validation::run_hard_case(find(all, name), 4, 10, scratch("r-" + std::string(name)))
                  .outcome,
              "refused")
        << name;
}

TEST(HardCases, DisksThrownTogetherLoseEnergyAndADiskThrownOntoAWallStaysInside) {
  const auto all = validation::hard_cases();
  const auto& fast = find(all, "fast-approach");
  const auto s = fast.build(4, 300);
  double thrown = 0;
  for (const auto& b : s.bodies) {
    const double volume = std::numbers::pi / 4 * b.diameter * b.diameter * b.length;
    thrown += 0.5 * b.density * volume * b.initial.velocity.squaredNorm();
  }
  const auto o = validation::run_hard_case(fast, 4, 300, scratch("fast"));
  ASSERT_EQ(o.outcome, "bounded") << o.message;
  EXPECT_GT(o.contacts, 0) << "they never met";
  // No gravity: the bodies can only lose the energy they were thrown with.
  EXPECT_LE((*o.result->stability)["max_body_kinetic_energy"].get<double>(), thrown);
  const auto w = validation::run_hard_case(find(all, "onto-wall"), 4, 1500, scratch("wall"));
  ASSERT_EQ(w.outcome, "bounded") << w.message;
  EXPECT_GT(w.contacts, 0) << "it never reached the floor";
  const auto t = io::Trajectory::read(scratch("wall") / "trajectory.h5");
  for (const auto& row : t.bodies()[0]) EXPECT_GT(row.pose.position.y(), 0.0);
}

TEST(HardCases, ThePapersThinDisksRunBoundedAtTheSmallestResolutionAllowed) {
  // d_eq 8 makes AR 0.1 disks 1.5 cells thick: the least the validation accepts.
  const auto all = validation::hard_cases();
  for (const char* name : {"thinnest", "theta0", "theta80", "d2-0.94"}) {
    const auto o = validation::run_hard_case(find(all, name), 8, 60, scratch(name));
    EXPECT_EQ(o.outcome, "bounded") << name << ": " << o.message;
    EXPECT_FALSE(o.stored_non_finite) << name;
  }
}

// Issue 36: a refined run's coarse level is scanned as its finest one is, and a blow-up there
// is named as the coarse level's.
TEST(StabilityMonitor, ANonFiniteValueOnACoarseLevelIsCaughtAndNamed) {
  lattice::FluidLattice<float> coarse(box(12));
  coarse.initialize([](int, int, int) { return std::array<double, 4>{0, 0, 0, 0}; });
  run::StabilityMonitor m;
  m.check_level(20, coarse, false);  // quiet: no alarm
  coarse.set_post_collision(5, 6, 7, 3, std::numeric_limits<float>::quiet_NaN());
  EXPECT_NO_THROW(m.check_level(21, coarse, false));  // between scans
  try {
    m.check_level(40, coarse, false);
    FAIL() << "the coarse level's NaN was not caught";
  } catch (const run::Diverged& d) {
    EXPECT_EQ(d.part, "fluid");
    EXPECT_NE(std::string(d.what()).find("coarse level"), std::string::npos) << d.what();
  }
}
