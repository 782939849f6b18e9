// The knob model (scene/two_disk_knobs.hpp): a job's identity is the tables' written form minus
// the frozen baselines, it reads back to the same parameters, and every key of the tables is
// reachable from a sweep, the identity and the CLI without a list written elsewhere.
#include <gtest/gtest.h>

#include "lattice/collision.hpp"
#include "scene/scene.hpp"
#include "scene/two_disk.hpp"
#include "scene/two_disk_knobs.hpp"

using namespace settler;
using nlohmann::json;

namespace {

// Every key the identity carries, each off its baseline (the value a job stored before the key
// existed ran with): a knob added to the tables is covered by the tests below once it is set
// here.
scene::TwoDiskParameters off_baseline() {
  scene::TwoDiskParameters p;
  p.istar = 0.0286, p.re = 70, p.theta0 = 45, p.d2 = 3;
  p.deq = 12, p.u_ref = 0.05, p.steps = 1234, p.trajectory_every = 25;
  p.fidelity.collision = lattice::CollisionKind::trt;
  p.fidelity.precision = lattice::Precision::half;
  p.fidelity.interpolation = coupling::Interpolation::linear;
  p.fidelity.mrt_magic_q = !p.fidelity.mrt_magic_q;
  p.fidelity.trt_magic = 0.25;
  p.fidelity.bulk_rate = 0.5;
  p.fidelity.refill = coupling::Refill::equilibrium;
  p.fidelity.mass_return = coupling::MassReturn::equilibrium;
  p.fidelity.refinement.levels = 2;
  p.fidelity.refinement.margin = 1.5;
  p.fidelity.refinement.coupling = refine::Coupling::linear;
  p.re_control = true, p.tank_bottom = true;
  p.friction = 0.3;
  p.perturbation = {0.001, 0.01, 7};
  p.until_settled.cap = 3, p.until_settled.least = 0.5;
  return p;
}

}  // namespace

TEST(TwoDiskKnobs, AnIdentityReadsBackToTheParametersItNames) {
  for (const auto& p : {scene::TwoDiskParameters{}, off_baseline()}) {
    const json id = scene::identity_of(p);
    const auto back = scene::from_identity(id);
    EXPECT_EQ(scene::identity_of(back), id) << id.dump();
  }
}

TEST(TwoDiskKnobs, AKnobAtItsBaselineIsLeftOutAndAnyOtherValueIsIn) {
  scene::TwoDiskParameters p;
  p.re_control = false, p.tank_bottom = false;
  p.perturbation = {}, p.until_settled.cap = 0;
  const json plain = scene::identity_of(p);
  // The keys every stored job has, and nothing else: what a job of the first campaigns wrote.
  for (const char* k : {"istar", "re", "theta0", "d2", "deq", "u_ref", "precision", "collision",
                        "steps", "trajectory_every"})
    EXPECT_TRUE(plain.contains(k)) << k;
  EXPECT_EQ(plain.size(), 10u) << plain.dump();
  // Each tagged key enters the identity when it leaves its baseline, and only then.
  const json all = scene::identity_of(off_baseline());
  for (const auto* table : {&scene::two_disk_fidelity_table(), &scene::two_disk_release_table()})
    for (const auto& q : table->params())
      if (q.identity && q.baseline) {
        EXPECT_FALSE(plain.contains(q.key)) << q.key;
        EXPECT_TRUE(all.contains(q.key)) << q.key << " is not set off its baseline in this test";
      }
  // A stored job without the newer keys ran with their baselines.
  const auto old = scene::from_identity(plain);
  EXPECT_FALSE(old.re_control);
  EXPECT_FALSE(old.perturbation.any());
  EXPECT_FALSE(old.until_settled.on());
  EXPECT_EQ(old.fidelity.interpolation, coupling::Interpolation::quadratic);
}

TEST(TwoDiskKnobs, TheFidelityKeysAreTheTaggedOnes) {
  const auto keys = scene::two_disk_fidelity_keys();
  for (const char* k :
       {"deq", "u_ref", "precision", "collision", "interpolation", "steps", "trajectory_every"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  for (const char* k :
       {"istar", "re", "theta0", "d2", "re_control", "perturbation", "preset", "checkpoint_every"})
    EXPECT_EQ(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

TEST(TwoDiskKnobs, AStoredKeyOutOfPlaceIsRefusedNamingIt) {
  json id = scene::identity_of({});
  id["deq"] = 2;
  try {
    scene::from_identity(id);
    FAIL() << "a d_eq of 2 was read";
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("params.deq"), std::string::npos) << e.what();
  }
  id = scene::identity_of({});
  id["frobnicate"] = 1;
  EXPECT_THROW(scene::from_identity(id), FieldError);
}

// The low-viscosity rules: a point that does not name its operator and rule runs rr with the
// linear rule above Re / d_eq 40 (MRT, then rr with the quadratic rule, diverged there:
// docs/ACCURACY.md), what it has below; a named key, a preset's key given beside it and a
// stored identity keep what they say, each key for itself.
TEST(TwoDiskKnobs, APointThatNamesNeitherRunsRrAndTheLinearRuleAboveCellReynolds40) {
  using K = lattice::CollisionKind;
  using I = coupling::Interpolation;
  auto read = [](json fidelity, double re) {
    scene::TwoDiskParameters p;
    p.re = re;
    scene::two_disk_fidelity_table().read(fidelity, "fidelity", p);
    scene::resolve_low_viscosity(p);
    return std::make_pair(p.fidelity.collision, p.fidelity.interpolation);
  };
  EXPECT_EQ(read({{"deq", 12}}, 1000), std::make_pair(K::rr, I::linear));     // Fig 16: 83
  EXPECT_EQ(read({{"deq", 12}}, 480), std::make_pair(K::mrt, I::quadratic));  // 40 itself
  EXPECT_EQ(read({{"deq", 12}}, 400), std::make_pair(K::mrt, I::quadratic));
  EXPECT_EQ(read({{"preset", "fine"}}, 1000), std::make_pair(K::rr, I::linear));
  EXPECT_EQ(read({{"preset", "fine"}}, 255), std::make_pair(K::mrt, I::quadratic));
  EXPECT_EQ(read({{"preset", "standard"}}, 400), std::make_pair(K::rr, I::linear));  // 50
  EXPECT_EQ(read({{"deq", 12}, {"collision", "mrt"}}, 1000), std::make_pair(K::mrt, I::linear));
  EXPECT_EQ(read({{"deq", 12}, {"interpolation", "quadratic"}}, 1000),
            std::make_pair(K::rr, I::quadratic));
  EXPECT_EQ(read({{"preset", "fine"}, {"collision", "trt"}, {"interpolation", "simple"}}, 1000),
            std::make_pair(K::trt, I::simple));
  // Spent once resolved: the job's identity names rr and linear, and reads back so.
  scene::TwoDiskParameters p;
  p.re = 1000, p.deq = 12;
  scene::resolve_low_viscosity(p);
  EXPECT_EQ(p.rr_above_cell_re, 0);
  EXPECT_EQ(p.linear_above_cell_re, 0);
  const auto back = scene::from_identity(scene::identity_of(p));
  EXPECT_EQ(back.fidelity.collision, K::rr);
  EXPECT_EQ(back.fidelity.interpolation, I::linear);
  EXPECT_EQ(back.rr_above_cell_re + back.linear_above_cell_re, 0);
  // A job stored with MRT and the quadratic rule at Re 1000 (its identity leaves the quadratic
  // rule out: the baseline) stays so.
  p.fidelity.collision = K::mrt, p.fidelity.interpolation = I::quadratic;
  auto stored = scene::from_identity(scene::identity_of(p));
  scene::resolve_low_viscosity(stored);
  EXPECT_EQ(stored.fidelity.collision, K::mrt);
  EXPECT_EQ(stored.fidelity.interpolation, I::quadratic);
}

// fidelity.bulk_rate sets one bulk viscosity for MRT (its energy rate s_e) and rr (its trace
// rate), from a sweep's identity through the built scene to the lattice's rates; the scene
// key reads back, and an out-of-range rate is refused naming the key.
TEST(TwoDiskKnobs, TheBulkRateReachesTheLatticeFromTheIdentity) {
  scene::TwoDiskParameters p;
  p.deq = 6, p.re = 50;
  p.fidelity.bulk_rate = 0.5;
  const auto back = scene::from_identity(scene::identity_of(p));
  EXPECT_DOUBLE_EQ(back.fidelity.bulk_rate, 0.5);
  const scene::Scene s = scene::two_disk_scene(back);
  const auto cfg = scene::fluid_config(s);
  EXPECT_DOUBLE_EQ(cfg.collision.mrt.s_e, 0.5);
  EXPECT_DOUBLE_EQ(lattice::effective_mrt_rates(cfg.collision).s_e, 0.5);
  EXPECT_DOUBLE_EQ(scene::fluid_config(scene::scene_from_json(scene::to_json(s))).collision.mrt.s_e,
                   0.5);
  EXPECT_DOUBLE_EQ(scene::fluid_config(scene::two_disk_scene({})).collision.mrt.s_e, 1.19);
  json id = scene::identity_of(p);
  id["bulk_rate"] = 2.5;
  try {
    scene::from_identity(id);
    FAIL() << "a bulk rate of 2.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bulk_rate"), std::string::npos) << e.what();
  }
}
