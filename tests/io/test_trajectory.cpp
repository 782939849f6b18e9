// Trajectories in HDF5: a real file written and read back to the bit, bodies placed by their
// index whatever their names' order, the interactions of a collision kept, truncation for a
// resume, and every failure named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/features.hpp"
#include "io/hdf5_util.hpp"
#include "io/trajectory.hpp"

using namespace settler;
namespace fs = std::filesystem;
using body::Vec3;

namespace {

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / "settler-test-trajectory" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Two disks colliding head-on, dry: a trajectory with contact forces and interactions.
io::Trajectory collide_and_record(int steps) {
  auto shape = std::make_shared<body::Cylinder>(10.0, 1.0);
  body::Pose a, b;
  a.velocity = Vec3(0, 0, 0.01);
  b.position = Vec3(0.3, 0.1, 1.04);
  b.velocity = Vec3(0, 0, -0.01);
  b.orientation = body::Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ()));
  std::vector<body::RigidBody> bodies{body::RigidBody(shape, 1.2, a),
                                      body::RigidBody(shape, 1.2, b)};
  contact::ContactSettings s;
  s.pair.lubrication = false;
  contact::ContactModel model(s);
  io::Trajectory t({"trail", "lead"});  // not in alphabetical order on purpose
  const std::vector<body::Wrench> hydro{{Vec3(1e-3, 0, 0), Vec3(0, 2e-3, 0)}, {}};
  for (int k = 0; k < steps; ++k) {
    model.advance(bodies, hydro, k, 1.0);
    t.log_contacts(k + 1, &model);
    t.record(k + 1, k + 1.0, bodies, hydro, &model);
  }
  return t;
}

}  // namespace

TEST(Trajectory, RoundTripsThroughARealHdf5File) {
  const auto dir = scratch("roundtrip");
  const auto t = collide_and_record(30);
  ASSERT_FALSE(t.interactions().empty());
  bool touched = false;
  for (const auto& r : t.interactions()) touched = touched || r.record.touching;
  ASSERT_TRUE(touched);
  t.write(dir / "trajectory.h5");
  EXPECT_FALSE(fs::exists(dir / "trajectory.h5.tmp"));
  const auto back = io::Trajectory::read(dir / "trajectory.h5");
  ASSERT_EQ(back.names(), t.names());
  for (std::size_t b = 0; b < 2; ++b) {
    ASSERT_EQ(back.bodies()[b].size(), 30u);
    for (std::size_t i = 0; i < 30; ++i) {
      const auto &x = t.bodies()[b][i], &y = back.bodies()[b][i];
      EXPECT_EQ(x.step, y.step);
      EXPECT_EQ(x.pose.position, y.pose.position);
      EXPECT_EQ(x.pose.velocity, y.pose.velocity);
      EXPECT_EQ(x.pose.angular_velocity, y.pose.angular_velocity);
      EXPECT_EQ(x.pose.orientation.coeffs(), y.pose.orientation.coeffs());
      EXPECT_EQ(x.hydro.torque, y.hydro.torque);
      EXPECT_EQ(x.contact.force, y.contact.force);
      EXPECT_EQ(x.lubrication.force, y.lubrication.force);
    }
  }
  ASSERT_EQ(back.interactions().size(), t.interactions().size());
  for (std::size_t i = 0; i < t.interactions().size(); ++i) {
    const auto &x = t.interactions()[i], &y = back.interactions()[i];
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.record.a, y.record.a);
    EXPECT_EQ(x.record.b, y.record.b);
    EXPECT_EQ(x.record.gap, y.record.gap);
    EXPECT_EQ(x.record.touching, y.record.touching);
    EXPECT_EQ(x.record.contact, y.record.contact);
  }
  // The contact force on "lead" (index 1) is the opposite of that on "trail".
  const auto& last = t.bodies();
  EXPECT_EQ(last[0][5].contact.force, Vec3(-last[1][5].contact.force));
}

TEST(Trajectory, TruncationForAResumeDropsLaterRows) {
  auto t = collide_and_record(30);
  t.truncate_after(12);
  for (const auto& rows : t.bodies()) {
    ASSERT_EQ(rows.size(), 12u);
    EXPECT_EQ(rows.back().step, 12);
  }
  for (const auto& r : t.interactions()) EXPECT_LE(r.step, 12);
}

TEST(Trajectory, BadNamesAndBadFilesAreNamed) {
  EXPECT_THROW(io::Trajectory({"a b"}), std::invalid_argument);
  EXPECT_THROW(io::Trajectory({""}), std::invalid_argument);
  EXPECT_THROW(io::Trajectory({"x", "x"}), std::invalid_argument);
  const auto dir = scratch("bad");
  {
    std::ofstream junk(dir / "junk.h5");
    junk << "not an HDF5 file";
  }
  try {
    io::Trajectory::read(dir / "junk.h5");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.h5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::Trajectory::read(dir / "missing.h5"), std::runtime_error);
  // A directory that cannot be written: the error names the file, nothing is left behind.
  const auto t = collide_and_record(2);
  EXPECT_THROW(t.write(dir / "no-such-dir" / "t.h5"), std::runtime_error);
}

TEST(Trajectory, ContactEpisodesAreLoggedKeptAndTruncated) {
  const auto dir = scratch("episodes");
  auto t = collide_and_record(30);
  // The head-on pair touches once: one episode, its steps those of the records within the
  // paper's contact range (gap below eps0 R_c) or touching: a property of the geometry, not of
  // whether lubrication acted (it is off here) nor of where the lattice hands over to it.
  ASSERT_EQ(t.episodes().size(), 1u);
  const auto e = t.episodes()[0];
  EXPECT_EQ(e.a, 0);
  EXPECT_EQ(e.b, 1);
  EXPECT_TRUE(e.solid);
  EXPECT_LT(e.min_gap, 0);
  EXPECT_GT(e.peak_force, 0);
  std::int64_t first = -1, last = -1;
  int touching = 0;
  for (const auto& r : t.interactions()) {
    touching += r.record.touching;
    if (r.record.touching || r.record.in_range) {
      if (first < 0) first = r.step;
      last = r.step;
    }
  }
  EXPECT_EQ(e.first, first);
  EXPECT_EQ(e.last, last);
  EXPECT_LT(touching, last - first + 1);  // the range begins before the solids touch
  t.write(dir / "t.h5");
  const auto back = io::Trajectory::read(dir / "t.h5");
  ASSERT_EQ(back.interactions().size(), t.interactions().size());
  for (std::size_t i = 0; i < t.interactions().size(); ++i)
    EXPECT_EQ(back.interactions()[i].record.in_range, t.interactions()[i].record.in_range) << i;
  ASSERT_TRUE(back.episodes_logged());
  ASSERT_EQ(back.episodes().size(), 1u);
  EXPECT_EQ(back.episodes()[0].first, e.first);
  EXPECT_EQ(back.episodes()[0].last, e.last);
  EXPECT_EQ(back.episodes()[0].min_gap, e.min_gap);
  EXPECT_EQ(back.episodes()[0].peak_force, e.peak_force);
  // A resume at a step inside the episode ends it there; one before it drops it.
  auto cut = t;
  cut.truncate_after(e.first);
  ASSERT_EQ(cut.episodes().size(), 1u);
  EXPECT_EQ(cut.episodes()[0].last, e.first);
  cut.truncate_after(e.first - 1);
  EXPECT_TRUE(cut.episodes().empty());
  // A file written before the log existed reads with episodes_logged() false.
  {
    io::h5::Handle f{H5Fopen((dir / "t.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(f.id, 0);
    ASSERT_GE(H5Ldelete(f.id, "/episodes", H5P_DEFAULT), 0);
  }
  const auto old = io::Trajectory::read(dir / "t.h5");
  EXPECT_FALSE(old.episodes_logged());
  EXPECT_TRUE(old.episodes().empty());
}

TEST(Trajectory, EpisodesRebuiltFromOutputRowsMatchTheLogWhenEveryStepIsARow) {
  // Rows every step: the episodes rebuilt from the interaction rows (for old files) are the log.
  const auto t = collide_and_record(30);
  const auto sampled = analysis::sampled_episodes(t);
  ASSERT_EQ(sampled.size(), t.episodes().size());
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    EXPECT_EQ(sampled[i].first, t.episodes()[i].first);
    EXPECT_EQ(sampled[i].last, t.episodes()[i].last);
    EXPECT_EQ(sampled[i].min_gap, t.episodes()[i].min_gap);
  }
}
