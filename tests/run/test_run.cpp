// `settler run` as a library call: a small two-disk scene runs to its results; an unstable one
// is stopped and recorded as diverged with the step and the effect; files are always complete.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/build_info.hpp"
#include "io/field_output.hpp"
#include "io/trajectory.hpp"
#include "refined_bodies.hpp"
#include "run/checkpoint.hpp"
#include "run/run.hpp"
#include "scene/refinement.hpp"
#include "scene/simulation.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / "settler-test-run" / name;
  fs::remove_all(d);
  return d;
}

scene::Scene small_pair() {
  scene::TwoDiskParameters p;
  p.deq = 8;
  p.steps = 60;
  p.trajectory_every = 5;
  p.until_settled = {};  // a fixed length: these tests are about the run, not its end
  auto s = scene::two_disk_scene(p);
  s.shape = {40, 80, 40};  // a small box instead of section 3's, to keep the test short
  for (auto& b : s.bodies) b.initial.position = body::Vec3(20, b.initial.position.y() - 221, 20);
  return s;
}

// 40 steps with a checkpoint every 15 and every step in the trajectory: for the resume tests.
scene::Scene checkpointed_pair() {
  auto s = small_pair();
  s.steps = 40;
  s.checkpoint_every = 15;
  s.output.trajectory_every = 1;
  return s;
}

// The AR 1/3 pair (I* 2.86e-2) at Re 20 on a coarse lattice (d_eq 4), `steps` long, with a
// fixed length: the resume and snapshot tests' set-up (section 3's box).
scene::TwoDiskParameters coarse_pair(std::int64_t steps) {
  scene::TwoDiskParameters p;
  p.istar = 2.86e-2;
  p.re = 20;
  p.deq = 4;
  p.steps = steps;
  p.until_settled = {};
  return p;
}

// The scene run into `out` as far as `stop_after` steps, then resumed from its checkpoint to
// the end, as a killed and restarted job would be.
void run_then_resume(const scene::Scene& s, const fs::path& out, std::int64_t stop_after) {
  run::RunOptions o;
  o.progress = false;
  o.out = out;
  o.steps = stop_after;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.steps = 0;
  o.resume = true;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(Run, SmallSceneRunsToItsResults) {
  const auto dir = scratch("pair");
  run::RunOptions o;
  o.out = dir;
  o.progress = false;
  const auto r = run::run_scene(small_pair(), o);
  ASSERT_EQ(r.status, run::RunStatus::done) << r.message;
  const auto j = read_json(dir / "result.json");
  EXPECT_EQ(j["status"], "done");
  EXPECT_EQ(j["steps"], 60);
  EXPECT_EQ(j["cells"], 40 * 80 * 40);
  EXPECT_GT(j["mlups"].get<double>(), 0);
  // The code and the scene behind the result (what an exported row names).
  EXPECT_EQ(j["code"]["commit"], build_commit());
  EXPECT_FALSE(std::string(build_commit()).empty());
  ASSERT_TRUE(j["scene_hash"].is_string());
  EXPECT_EQ(j["scene_hash"].get<std::string>().size(), 16u);
  {
    auto other = small_pair();
    other.steps = 61;
    run::RunOptions p = o;
    p.out = scratch("results-other");
    const auto q = run::run_scene(other, p);
    EXPECT_NE(q.record.scene_hash, j["scene_hash"].get<std::string>());
    p.out = scratch("results-again");
    EXPECT_EQ(run::run_scene(small_pair(), p).record.scene_hash,
              j["scene_hash"].get<std::string>());
  }
  std::vector<std::string> names;
  for (const auto& e : j["effects"]) names.push_back(e["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"reynolds_control", "gravity_buoyancy", "bounce_back+refill",
                                      "periodic+walls", "collide_stream", "contacts"}));
  EXPECT_TRUE(j["re_measured"].is_number());
  EXPECT_GT(j["re_measured"].get<double>(), 0);  // falling
  EXPECT_EQ(j["parameters"]["istar"], 5.97e-3);
  EXPECT_LT(std::abs(j["mass_drift"].get<double>()), 1e-4);
  const auto t = io::Trajectory::read(dir / "trajectory.h5");
  ASSERT_EQ(t.names(), (std::vector<std::string>{"trailing", "leading"}));
  EXPECT_EQ(t.bodies()[0].size(), 12u);
  EXPECT_EQ(t.bodies()[1].back().step, 60);
  EXPECT_TRUE(fs::exists(dir / "observables.csv"));
  // Classified as far as 60 steps allow: not at all, and the reason says so.
  EXPECT_EQ(j["pattern"], "unclassified");
  EXPECT_NE(j["classification"]["reason"].get<std::string>().find("too short"), std::string::npos)
      << j["classification"];
  EXPECT_TRUE(j["features"]["bodies"].is_array());
  // The record is the file, typed (run/run_record.hpp), and it has every key the writer before
  // the type wrote (a record of b1a88f4's build, tests/run/data): none of them is lost.
  EXPECT_EQ(run::to_json(r.record), j);
  EXPECT_EQ(run::read_run_record(dir), r.record);
  std::set<std::string> keys, keys_before;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  const auto before =
      read_json(fs::path(SETTLER_SOURCE_DIR) / "tests/run/data/result-by-b1a88f4.json");
  for (const auto& [k, v] : before.items()) keys_before.insert(k);
  std::vector<std::string> lost;
  std::set_difference(keys_before.begin(), keys_before.end(), keys.begin(), keys.end(),
                      std::back_inserter(lost));
  EXPECT_TRUE(lost.empty()) << fmt::format("{}", fmt::join(lost, ", "));
  EXPECT_EQ(keys.size(), keys_before.size());  // and none added: a new key updates this count
  // The scene as run is kept, and reads back.
  EXPECT_NO_THROW(scene::scene_from_json(read_json(dir / "scene.json")));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST(Run, UnstableSceneIsStoppedAndRecordedAsDiverged) {
  auto s = small_pair();
  s.gravity *= 40;  // the disks soon move more than a quarter cell per step
  s.steps = 2000;
  const auto dir = scratch("fast");
  run::RunOptions o;
  o.out = dir;
  o.progress = false;
  const auto r = run::run_scene(s, o);
  EXPECT_EQ(r.status, run::RunStatus::diverged);
  EXPECT_NE(r.message.find("integrate_bodies"), std::string::npos) << r.message;
  EXPECT_LT(r.steps, 2000);
  const auto j = read_json(dir / "result.json");
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(j["message"], r.message);
  // An unfinished run is not labelled, and says why.
  EXPECT_EQ(j["pattern"], "unclassified");
  EXPECT_NE(j["classification"]["reason"].get<std::string>().find("did not finish"),
            std::string::npos);
  // What was computed before the stop is all there.
  const auto t = io::Trajectory::read(dir / "trajectory.h5");
  EXPECT_EQ(t.bodies()[0].size(), std::size_t(r.steps / s.output.trajectory_every));
}

TEST(Run, AnUnwritableDirectoryIsAClearError) {
  run::RunOptions o;
  o.out = "/proc/settler-cannot-write-here";
  o.progress = false;
  EXPECT_THROW(run::run_scene(small_pair(), o), std::exception);
}

namespace {

// A run interrupted after 25 steps and resumed from its checkpoint at 15 gives the trajectory of
// the run that went straight through, to the bit.
void expect_resume_bit_for_bit(lattice::Precision precision, const std::string& name) {
  auto s = checkpointed_pair();
  s.fidelity.precision = precision;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch(("straight-" + name).c_str());
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  // The interrupted run: stopped after 25 steps (its last checkpoint at 15), then resumed.
  o.out = scratch(("interrupted-" + name).c_str());
  o.steps = 25;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  ASSERT_TRUE(fs::exists(o.out / "checkpoint.h5"));
  o.steps = 0;
  o.resume = true;
  const auto r = run::run_scene(s, o);
  ASSERT_EQ(r.status, run::RunStatus::done) << r.message;
  EXPECT_EQ(read_json(o.out / "result.json")["resumed_from"], 15);
  const auto a = io::Trajectory::read(o.out.parent_path() / ("straight-" + name) / "trajectory.h5");
  const auto b = io::Trajectory::read(o.out / "trajectory.h5");
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(a.bodies()[k].size(), 40u);
    ASSERT_EQ(b.bodies()[k].size(), 40u);
    for (std::size_t i = 0; i < 40; ++i) {
      const auto &x = a.bodies()[k][i], &y = b.bodies()[k][i];
      ASSERT_EQ(x.step, y.step);
      EXPECT_EQ(x.pose.position, y.pose.position) << "body " << k << " step " << x.step;
      EXPECT_EQ(x.pose.velocity, y.pose.velocity) << "body " << k << " step " << x.step;
      EXPECT_EQ(x.pose.orientation.coeffs(), y.pose.orientation.coeffs());
      EXPECT_EQ(x.hydro.force, y.hydro.force) << "body " << k << " step " << x.step;
    }
  }
  ASSERT_EQ(a.episodes().size(), b.episodes().size());
  for (std::size_t i = 0; i < a.episodes().size(); ++i) {
    EXPECT_EQ(a.episodes()[i].first, b.episodes()[i].first);
    EXPECT_EQ(a.episodes()[i].last, b.episodes()[i].last);
    EXPECT_EQ(a.episodes()[i].min_gap, b.episodes()[i].min_gap);
  }
}

}  // namespace

TEST(Run, ResumedFromACheckpointItContinuesBitForBit) {
  expect_resume_bit_for_bit(lattice::Precision::single, "float");
}

// Issue 16: 16-bit storage resumes to the bit as well (the codes are checkpointed as they are).
TEST(Run, AHalfPrecisionRunResumesBitForBit) {
  expect_resume_bit_for_bit(lattice::Precision::half, "half");
}

// A checkpoint of 16-bit codes is not read as another precision.
TEST(Run, AHalfCheckpointIsNotResumedInAnotherPrecision) {
  auto s = checkpointed_pair();
  s.fidelity.precision = lattice::Precision::half;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("half-then-float");
  o.steps = 25;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  s.fidelity.precision = lattice::Precision::single;
  scene::Simulation<float> sim(s);
  try {
    run::read_checkpoint(o.out / "checkpoint.h5", sim);
    FAIL() << "an FP16S checkpoint was read as float";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another precision"), std::string::npos) << e.what();
  }
}

// Issue 20: 64 KiB of random bytes written into the middle of checkpoint.h5 were resumed, the run
// hit NaN and the job was stored as diverged. Now the damaged file never reaches HDF5: it is set
// aside, the run starts again from step 0, and its result equals an undisturbed run's.
TEST(Run, ADamagedCheckpointIsSetAsideAndTheRunStartsAgain) {
  const auto s = checkpointed_pair();
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("undisturbed");
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  for (const std::string damage : {"middle", "truncated", "seal"}) {
    o.out = scratch(("damaged-" + damage).c_str());
    o.steps = 25;
    o.resume = false;
    ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
    const fs::path cp = o.out / "checkpoint.h5";
    const auto size = fs::file_size(cp);
    ASSERT_GT(size, 3u * 65536u);
    if (damage == "truncated") {
      fs::resize_file(cp, size - 1000);
    } else {
      std::fstream f(cp, std::ios::binary | std::ios::in | std::ios::out);
      std::mt19937 rng(7);
      std::string junk(damage == "seal" ? 16 : 65536, '\0');
      for (auto& c : junk) c = char(rng());
      f.seekp(damage == "seal" ? 0 : std::streamoff(size / 2));
      f.write(junk.data(), std::streamsize(junk.size()));
    }
    o.steps = 0;
    o.resume = true;
    const auto r = run::run_scene(s, o);
    ASSERT_EQ(r.status, run::RunStatus::done) << r.message;
    const auto j = read_json(o.out / "result.json");
    EXPECT_TRUE(j["resumed_from"].is_null()) << damage;
    ASSERT_TRUE(j["checkpoint_rejected"].is_object()) << damage;
    EXPECT_TRUE(fs::exists(o.out / j["checkpoint_rejected"]["set_aside_as"].get<std::string>()));
    const auto a = io::Trajectory::read(o.out.parent_path() / "undisturbed" / "trajectory.h5");
    const auto b = io::Trajectory::read(o.out / "trajectory.h5");
    for (std::size_t k = 0; k < 2; ++k) {
      ASSERT_EQ(b.bodies()[k].size(), 40u) << damage;
      for (std::size_t i = 0; i < 40; ++i) {
        EXPECT_EQ(a.bodies()[k][i].pose.position, b.bodies()[k][i].pose.position) << damage;
        EXPECT_EQ(a.bodies()[k][i].hydro.force, b.bodies()[k][i].hydro.force) << damage;
      }
    }
    // The checkpoint the restarted run wrote verifies and resumes.
    EXPECT_FALSE(run::checkpoint_problem(o.out / "checkpoint.h5").has_value());
  }
}

// Issue 38, 5: job 8's intact checkpoint copied into job 2's directory was resumed there and
// stored done with wrong labels. A checkpoint names its scene under the seal now: another scene's
// is set aside like a damaged one, the run starts again from step 0, and the rejection is kept
// by the later attempt that resumes (it said checkpoint_rejected: null).
// A key added to the scene later (here fidelity.trt_magic, at its default) must not change the
// identity of a scene written before it existed: a job in flight across an upgrade would lose
// its checkpoint. A value that differs from the default does change it.
TEST(Run, ASceneIdentityIgnoresKeysAtTheirDefault) {
  scene::TwoDiskParameters p;
  p.istar = 0.0286;
  p.re = 30;
  p.deq = 8;
  const nlohmann::json now = scene::to_json(scene::two_disk_scene(p));
  nlohmann::json before = now;
  ASSERT_TRUE(before["fidelity"].contains("trt_magic"));
  before["fidelity"].erase("trt_magic");
  EXPECT_EQ(run::scene_identity_of(before), run::scene_identity_of(now));
  EXPECT_EQ(run::scene_identity_of(now), run::scene_identity(scene::two_disk_scene(p)));
  nlohmann::json other = now;
  other["fidelity"]["trt_magic"] = 0.25;
  EXPECT_NE(run::scene_identity_of(other), run::scene_identity_of(now));
  other = now;
  other["bodies"][0]["density"] = 1.5;
  EXPECT_NE(run::scene_identity_of(other), run::scene_identity_of(now));
}

TEST(Run, AnotherScenesCheckpointIsSetAsideAndTheRejectionIsKept) {
  const auto s = checkpointed_pair();
  auto other = s;
  other.viscosity *= 1.1;  // another job's scene: same box and bodies, another fluid
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("foreign-source");
  o.steps = 25;
  ASSERT_EQ(run::run_scene(other, o).status, run::RunStatus::done);
  const fs::path foreign = o.out / "checkpoint.h5";
  o.out = scratch("foreign-undisturbed");
  o.steps = 0;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.out = scratch("foreign-target");
  o.steps = 25;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  fs::copy_file(foreign, o.out / "checkpoint.h5", fs::copy_options::overwrite_existing);
  o.steps = 30;  // this attempt ends at 30, its own checkpoint at 15
  o.resume = true;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  auto j = read_json(o.out / "result.json");
  EXPECT_TRUE(j["resumed_from"].is_null());
  ASSERT_TRUE(j["checkpoint_rejected"].is_object()) << j.dump();
  EXPECT_NE(j["checkpoint_rejected"]["reason"].get<std::string>().find("another scene"),
            std::string::npos);
  // The next attempt resumes its own checkpoint and keeps the first attempt's rejection.
  o.steps = 0;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  j = read_json(o.out / "result.json");
  EXPECT_EQ(j["resumed_from"], 15) << j.dump();
  ASSERT_EQ(j["checkpoints_rejected"].size(), 1u) << j.dump();
  EXPECT_NE(j["checkpoints_rejected"][0]["reason"].get<std::string>().find("another scene"),
            std::string::npos);
  const auto a =
      io::Trajectory::read(o.out.parent_path() / "foreign-undisturbed" / "trajectory.h5");
  const auto b = io::Trajectory::read(o.out / "trajectory.h5");
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(b.bodies()[k].size(), 40u);
    for (std::size_t i = 0; i < 40; ++i)
      EXPECT_EQ(a.bodies()[k][i].pose.position, b.bodies()[k][i].pose.position) << i;
  }
}

// Found by bench/soak.sh: resumed from step 1024 of this run (not from 1020 to 1023 or 1025),
// the bodies' rotation parted from the uninterrupted run by an ulp, then more. Restoring a pose
// normalised its orientation again, which moves a unit quaternion by an ulp at some steps; a
// checkpoint's pose (and the coupler's temporary move at a resume) is now put back exactly.
TEST(Run, AResumeIsBitExactWhereRenormalisingTheOrientationWouldMoveIt) {
  auto p = coarse_pair(1100);
  p.trajectory_every = 1;
  p.checkpoint_every = 1024;
  const auto s = scene::two_disk_scene(p);
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("orientation-straight");
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.out = scratch("orientation-resumed");
  run_then_resume(s, o.out, 1025);
  EXPECT_EQ(read_json(o.out / "result.json")["resumed_from"], 1024);
  const auto a =
      io::Trajectory::read(o.out.parent_path() / "orientation-straight" / "trajectory.h5");
  const auto b = io::Trajectory::read(o.out / "trajectory.h5");
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(a.bodies()[k].size(), 1100u);
    ASSERT_EQ(b.bodies()[k].size(), 1100u);
    for (std::size_t i = 1020; i < 1100; ++i) {
      const auto &x = a.bodies()[k][i], &y = b.bodies()[k][i];
      ASSERT_EQ(x.pose.orientation.coeffs(), y.pose.orientation.coeffs())
          << "body " << k << " step " << x.step;
      ASSERT_EQ(x.pose.angular_velocity, y.pose.angular_velocity)
          << "body " << k << " step " << x.step;
      ASSERT_EQ(x.pose.position, y.pose.position) << "body " << k << " step " << x.step;
    }
  }
}

TEST(Run, AResumedRunsFieldIndexListsTheWholeSeries) {
  auto s = small_pair();
  s.steps = 30;
  s.checkpoint_every = 10;
  s.output.fields_every = 5;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("fields");
  o.steps = 17;  // stopped after 17 steps: snapshots 5, 10, 15, the checkpoint at 10
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.steps = 0;
  o.resume = true;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  std::ifstream in(o.out / "fields" / "fields.xmf");
  const std::string xmf((std::istreambuf_iterator<char>(in)), {});
  // Three collections (one slice, each disk's surface): every step listed once in each, the
  // snapshot at 15 recomputed, not added twice, and the ones before the checkpoint kept.
  for (int k = 5; k <= 30; k += 5) {
    const std::string time = "<Time Value=\"" + std::to_string(k) + "\"/>";
    int listed = 0;
    for (auto at = xmf.find(time); at != std::string::npos; at = xmf.find(time, at + 1)) ++listed;
    EXPECT_EQ(listed, 3) << time;
  }
  EXPECT_NE(xmf.find("Name=\"body_leading\""), std::string::npos);
}

TEST(Run, ResumeRefusesAnotherSceneOrNoCheckpoint) {
  auto s = small_pair();
  s.steps = 20;
  s.checkpoint_every = 10;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("refuse");
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.resume = true;
  auto other = s;
  other.viscosity *= 1.1;
  try {
    run::run_scene(other, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scene differs"), std::string::npos) << e.what();
  }
  o.out = scratch("empty");
  fs::create_directories(o.out);
  EXPECT_THROW(run::run_scene(s, o), std::runtime_error);
}

// Issue 36: a refined run's snapshots hold both levels, each with its own index: fields.xmf
// the fine box with the bodies, coarse.xmf the whole domain at its cells of 2 (its slices at
// the coarse cell of the scene's); a resume keeps both series.
TEST(Run, ARefinedRunWritesFieldSnapshotsOfBothLevels) {
  auto p = coarse_pair(60);
  p.fields_every = 20;
  p.checkpoint_every = 30;
  p.fidelity.refinement.levels = 2;
  const auto s = scene::two_disk_scene(p);
  ASSERT_FALSE(s.output.slices.empty());
  const fs::path out = scratch("refined-fields");
  run_then_resume(s, out, 31);
  const auto text = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const auto count = [](const std::string& t, const std::string& needle) {
    int n = 0;
    for (std::size_t at = 0; (at = t.find(needle, at)) != std::string::npos; ++at) ++n;
    return n;
  };
  const std::string fine = text(out / "fields" / "fields.xmf");
  const std::string coarse = text(out / "fields" / "coarse.xmf");
  EXPECT_EQ(count(fine, "<Grid Name=\"volume_"), 3) << fine;  // steps 20, 40, 60
  EXPECT_GT(count(fine, "body_"), 0) << fine;                 // with the disks' surfaces
  io::SliceSpec coarse_slice{s.output.slices[0].axis, s.output.slices[0].index / 2};
  EXPECT_EQ(count(coarse, "<Grid Name=\"" + coarse_slice.name() + "_"), 3) << coarse;
  for (const char* f : {"fields_000000060.h5", "coarse_000000020.h5", "coarse_000000060.h5"})
    EXPECT_TRUE(fs::exists(out / "fields" / f)) << f;
}

// fidelity.refinement.coupling reaches the levels, and a scene carries it through its JSON: near
// tau 1/2 the shifted coupling diverged where linear and plain ran (docs/VERIFICATION.md).
TEST(Run, ARefinedScenesInterfaceCouplingIsTheOneItNames) {
  auto p = coarse_pair(20);
  p.fidelity.refinement.levels = 2;
  std::vector<double> falls;
  for (auto c : {refine::Coupling::shifted, refine::Coupling::linear, refine::Coupling::plain,
                 refine::Coupling::shifted_eq}) {
    auto s = scene::two_disk_scene(p);
    s.fidelity.refinement.coupling = c;
    const auto back = scene::scene_from_json(scene::to_json(s));
    EXPECT_EQ(back.fidelity.refinement.coupling, c);
    scene::Simulation<double> sim(back);
    ASSERT_NE(sim.levels(), nullptr);
    EXPECT_EQ(sim.levels()->coupling(), c);
    for (int k = 0; k < 20; ++k) sim.step();
    falls.push_back(sim.bodies()[1].pose().velocity.y());
  }
  EXPECT_NE(falls[0], falls[1]);  // the interface is not the same
  EXPECT_NE(falls[1], falls[2]);
  EXPECT_NE(falls[3], falls[0]);  // shifted_eq's leaving shift is not shifted's
  EXPECT_EQ(
      scene::scene_from_json(scene::to_json(scene::two_disk_scene(p))).fidelity.refinement.coupling,
      refine::Coupling::shifted);  // the default
}

// A box that grew before the checkpoint: the fine level is rebuilt at the checkpoint's size
// before its populations are read, and the run goes on bit for bit (it failed on a size
// mismatch before the checkpoint held the box).
TEST(Run, ARefinedRunWhoseBoxGrewResumesBitForBit) {
  auto s = validation::parting_spheres_scene(300);
  s.fidelity.refinement.levels = 2;
  s.output.trajectory_every = 1;
  s.checkpoint_every = 151;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("grown-straight");
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  const auto straight = read_json(o.out / "result.json");
  const auto straight_dir = o.out;
  o.out = scratch("grown-resumed");
  o.steps = 152;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.steps = 0;
  o.resume = true;
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  const auto resumed = read_json(o.out / "result.json");
  EXPECT_EQ(resumed["resumed_from"], 151);
  const auto report = [](const nlohmann::json& r) {
    for (const auto& e : r["effects"])
      if (e["name"] == "refinement") return e["report"];
    return nlohmann::json();
  };
  EXPECT_GT(report(straight)["resizes"].get<int>(), 0);
  EXPECT_EQ(report(resumed)["resizes"], report(straight)["resizes"]);
  EXPECT_EQ(report(resumed)["box_hi"], report(straight)["box_hi"]);
  // The cell updates behind the MLUPS count the box as it grew: more per step than its first
  // size's, fewer than its last's.
  const auto first = scene::level_cells(s);
  const double least = first[0] + first[1] / 2;
  const double most = report(straight)["fine_cells"].get<double>() +
                      report(straight)["coarse_cells"].get<double>() / 2;
  const double per_step =
      straight["mlups"].get<double>() * 1e6 * straight["seconds"].get<double>() / 300;
  EXPECT_GT(per_step, least * 1.01);
  EXPECT_LT(per_step, most);
  const auto a = io::Trajectory::read(straight_dir / "trajectory.h5");
  const auto b = io::Trajectory::read(o.out / "trajectory.h5");
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(a.bodies()[k].size(), b.bodies()[k].size());
    for (std::size_t i = 140; i < a.bodies()[k].size(); ++i) {
      const auto &x = a.bodies()[k][i], &y = b.bodies()[k][i];
      ASSERT_EQ(x.pose.position, y.pose.position) << "body " << k << " step " << x.step;
      ASSERT_EQ(x.pose.velocity, y.pose.velocity) << "body " << k << " step " << x.step;
    }
  }
}

// The fine level's snapshots of a box that grew: each is indexed at its own size, so ParaView
// reads the first at the box's first size and the last at its grown one.
TEST(Run, TheSnapshotsOfAGrowingBoxAreIndexedEachAtItsOwnSize) {
  auto s = validation::parting_spheres_scene(60);
  s.fidelity.refinement.levels = 2;
  s.output.fields_every = 20;  // the box first grows at step 34
  s.output.volume = true;
  s.output.slices.clear();
  run::RunOptions o;
  o.progress = false;
  o.out = scratch("grown-fields");
  ASSERT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  std::ifstream in(o.out / "fields" / "fields.xmf");
  const std::string x(std::istreambuf_iterator<char>(in), {});
  // The volume grids' topologies, in step order (20, 40, 60).
  std::vector<std::string> dims;
  const std::string topo = "<Topology TopologyType=\"3DRectMesh\" Dimensions=\"";
  for (std::size_t at = 0; (at = x.find(topo, at)) != std::string::npos;) {
    at += topo.size();
    dims.push_back(x.substr(at, x.find('"', at) - at));
  }
  ASSERT_EQ(dims.size(), 3u) << x;
  EXPECT_NE(dims.front(), dims.back());
  // z y x, as the files' datasets: the last is the grown window's.
  const auto report = read_json(o.out / "result.json");
  for (const auto& e : report["effects"])
    if (e["name"] == "refinement") {
      const auto lo = e["report"]["box_lo"], hi = e["report"]["box_hi"];
      const int nx = 2 * (hi[0].get<int>() - lo[0].get<int>()) + 4;
      EXPECT_EQ(dims.back().substr(dims.back().rfind(' ') + 1), std::to_string(nx)) << dims.back();
    }
}

namespace {

// The refinement effect's report in a run's result.json.
nlohmann::json refinement_report(const nlohmann::json& result) {
  for (const auto& e : result["effects"])
    if (e["name"] == "refinement") return e["report"];
  return nlohmann::json();
}

// Runs s straight and, in `name`, stopped one step after a checkpoint at step `at` and
// resumed; the resumed run goes on bit for bit (every body's trajectory from a few rows before
// the checkpoint to the end), its box moving as the uninterrupted run's did. Returns the
// straight run's result.json.
nlohmann::json expect_refined_resume_bit_for_bit(scene::Scene s, int at, const char* name) {
  s.checkpoint_every = at;
  run::RunOptions o;
  o.progress = false;
  o.out = scratch(fmt::format("{}-straight", name).c_str());
  EXPECT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  const auto straight = read_json(o.out / "result.json");
  const auto straight_dir = o.out;
  o.out = scratch(fmt::format("{}-resumed-{}", name, at).c_str());
  o.steps = at + 1;
  EXPECT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  o.steps = 0;
  o.resume = true;
  EXPECT_EQ(run::run_scene(s, o).status, run::RunStatus::done);
  const auto resumed = read_json(o.out / "result.json");
  EXPECT_EQ(resumed["resumed_from"], at);
  EXPECT_GT(refinement_report(straight)["moves"].get<int>(), 0);
  EXPECT_EQ(refinement_report(resumed)["moves"], refinement_report(straight)["moves"]);
  const auto a = io::Trajectory::read(straight_dir / "trajectory.h5");
  const auto b = io::Trajectory::read(o.out / "trajectory.h5");
  const std::size_t steps = static_cast<std::size_t>(s.steps);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    EXPECT_EQ(a.bodies()[k].size(), steps);
    EXPECT_EQ(b.bodies()[k].size(), steps);
    for (std::size_t i = std::size_t(at) - 5;
         i < std::min(a.bodies()[k].size(), b.bodies()[k].size()); ++i) {
      const auto &x = a.bodies()[k][i], &y = b.bodies()[k][i];
      EXPECT_EQ(x.pose.position, y.pose.position) << "body " << k << " step " << x.step;
      EXPECT_EQ(x.pose.velocity, y.pose.velocity) << "body " << k << " step " << x.step;
      if (x.pose.position != y.pose.position) break;
    }
  }
  return straight;
}

}  // namespace

// Issue 36: a refined run's checkpoint holds both levels, the box and, between the two fine steps
// of a coarse step, the coupling's contents in flight; resumed at an odd step and at an even
// one, it goes on bit for bit, its box moving as the uninterrupted run's did.
TEST(Run, ARefinedRunResumesBitForBitAtAnOddAndAnEvenStep) {
  auto p = coarse_pair(400);
  p.trajectory_every = 1;
  p.fidelity.refinement.levels = 2;
  for (const int at : {201, 200})
    expect_refined_resume_bit_for_bit(scene::two_disk_scene(p), at, "refined");
}

// The same with the box against a side wall (its wall links, the contents turned at the wall
// and the substituted ones in flight between the fine steps).
TEST(Run, ARefinedRunWithItsBoxAgainstAWallResumesBitForBitAtAnOddAndAnEvenStep) {
  validation::CaseOptions c;
  c.tau = 0.6;
  c.precision = lattice::Precision::single;
  auto s = validation::sphere_beside_wall_scene(6, 600, c);
  s.fidelity.refinement.levels = 2;
  s.output.trajectory_every = 1;
  for (const int at : {301, 300}) {
    const auto straight = expect_refined_resume_bit_for_bit(s, at, "wall");
    EXPECT_EQ(refinement_report(straight)["box_lo"][0], 0);  // against the wall at x = 0
  }
}
