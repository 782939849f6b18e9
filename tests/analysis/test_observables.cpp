// Section 5 observables on hand-made trajectories whose answers are known.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "analysis/observables.hpp"

using namespace settler;
using body::Vec3;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

body::Quat axis_to(const Vec3& a) {
  return body::Quat::FromTwoVectors(Vec3::UnitZ(), a);
}

}  // namespace

TEST(Observables, PitchAndYawFollowFigureSix) {
  EXPECT_NEAR(analysis::pitch_degrees(Vec3(0, std::cos(30 * kDeg), std::sin(30 * kDeg))), 30,
              1e-12);
  EXPECT_NEAR(analysis::pitch_degrees(Vec3(0, -1, 0)), 0, 1e-12);  // a line: a and -a agree
  EXPECT_NEAR(analysis::pitch_degrees(Vec3(0, -std::cos(0.3), std::sin(0.3))), -0.3 / kDeg, 1e-12);
  EXPECT_NEAR(analysis::yaw_degrees(Vec3(std::sin(10 * kDeg), std::cos(10 * kDeg), 0)), 10, 1e-12);
  EXPECT_NEAR(analysis::yaw_degrees(Vec3(0, 0.6, 0.8)), 0, 1e-12);  // in the y-z plane
}

TEST(Observables, PairSeriesFromAKnownTrajectory) {
  io::Trajectory t({"trailing", "leading"});
  const double deq = 8, nu = 0.01, weight = 2.0;
  for (int k = 0; k < 10; ++k) {
    std::vector<body::RigidBody> bodies;
    auto shape = std::make_shared<body::Cylinder>(15, 1.5);
    body::Pose up, lo;
    lo.position = Vec3(10, 100 - 0.05 * k, 20);
    lo.velocity = Vec3(0, -0.05, 0);
    up.position = Vec3(10, 130 - 0.05 * k, 20 + 0.8 * k);  // drifting in z
    up.velocity = Vec3(0, -0.05, 0.8);
    up.orientation = axis_to(Vec3(0, std::cos(20 * kDeg), std::sin(20 * kDeg)));
    const Vec3 a = up.orientation * Vec3::UnitZ(), d = a.unitOrthogonal();
    up.angular_velocity = 3 * a + 1.5 * d;  // spin twice the tumbling rate
    bodies.emplace_back(shape, 1.2, up);
    bodies.emplace_back(shape, 1.2, lo);
    // F_H on the trailing disk: 1 along -y; on the leading: 0.5 along +y.
    const std::vector<body::Wrench> hydro{{Vec3(0, -1, 0), Vec3::Zero()},
                                          {Vec3(0, 0.5, 0), Vec3::Zero()}};
    t.record(10 * (k + 1), 10.0 * (k + 1), bodies, hydro, nullptr);
  }
  const auto o = analysis::observables(t, deq, weight, nu);
  ASSERT_EQ(o.step.size(), 10u);
  EXPECT_EQ(o.leading, 1);
  EXPECT_NEAR(o.y_star[9], 9 * 0.05 / deq, 1e-12);
  EXPECT_NEAR(o.bodies[0].z_star[9], 9 * 0.8 / deq, 1e-12);
  EXPECT_NEAR(o.bodies[1].z_star[9], 0, 1e-12);
  EXPECT_NEAR(o.bodies[0].theta[3], 20, 1e-9);
  EXPECT_NEAR(o.bodies[0].phi[3], 0, 1e-9);
  EXPECT_NEAR(o.bodies[0].omega_ratio[3], 2, 1e-12);
  const double dist = std::hypot(30.0, 0.8 * 3);
  EXPECT_NEAR(o.d_star[3], dist / deq, 1e-12);
  // n_ji for the trailing disk points up (from the leading one): F_H* = -1 * (30/dist) / 2.
  EXPECT_NEAR(o.bodies[0].fh_star[3], -30 / dist / weight, 1e-12);
  EXPECT_NEAR(o.bodies[1].fh_star[3], -0.5 * 30 / dist / weight, 1e-12);
  EXPECT_NEAR(o.re_measured, 0.05 * deq / nu, 1e-9);  // eq 5.2 on the leading disk
  const auto csv = std::filesystem::temp_directory_path() / "settler-observables.csv";
  analysis::write_csv(o, csv);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("theta_trailing"), std::string::npos) << header;
  EXPECT_NE(header.find("F_L*_leading"), std::string::npos) << header;
  EXPECT_NE(header.find("D*"), std::string::npos) << header;
}

// Issue 21: Re was -u_y whatever the gravity; a body falling along -z read ~0.
TEST(Observables, ReIsMeasuredAlongGravityAndSiColumnsAreWritten) {
  io::Trajectory t({"upper", "lower"});
  const double deq = 6, nu = 0.02;
  auto shape = std::make_shared<body::Sphere>(6.0);
  for (int k = 0; k < 8; ++k) {
    body::Pose up, lo;
    up.position = Vec3(10, 10 + 0.3 * k, 80 - 0.04 * k);  // drifting in y
    up.velocity = Vec3(0, 0.3, -0.04);
    lo.position = Vec3(10, 10, 60 - 0.05 * k);
    lo.velocity = Vec3(0, 0, -0.05);
    std::vector<body::RigidBody> bodies;
    bodies.emplace_back(shape, 2.0, up);
    bodies.emplace_back(shape, 2.0, lo);
    const std::vector<body::Wrench> hydro{{Vec3(0, 0, 0.5), Vec3::Zero()},
                                          {Vec3(0, 0, 0.25), Vec3::Zero()}};
    t.record(10 * k, 10.0 * k, bodies, hydro, nullptr);
  }
  const auto o = analysis::observables(t, deq, 1.0, nu, Vec3(0, 0, -9.8));
  EXPECT_EQ(o.leading, 1);  // the lower along z, though the upper one is lower in y
  EXPECT_NEAR(o.settling_speed, 0.05, 1e-12);
  EXPECT_NEAR(o.re_measured, 0.05 * deq / nu, 1e-9);
  const analysis::SiScale si{1e-3, 1e-4, 1e3 * 1e-9};  // 1 mm, 0.1 ms, water
  const auto csv = std::filesystem::temp_directory_path() / "settler-observables-si.csv";
  analysis::write_csv(o, csv, &si);
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::getline(in, row);  // k = 1
  for (const char* col : {"t_s", "z_lower", "w_m/s_lower", "z_m_lower", "Fz_N_lower"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  // Pick the lower body's z in metres and its force in newtons by column name.
  auto column = [&](const std::string& name) -> double {
    std::vector<std::string> h, r;
    std::stringstream hs(header), rs(row);
    for (std::string c; std::getline(hs, c, ',');) h.push_back(c);
    for (std::string c; std::getline(rs, c, ',');) r.push_back(c);
    for (std::size_t i = 0; i < h.size(); ++i)
      if (h[i] == name) return std::stod(r[i]);
    return NAN;
  };
  EXPECT_NEAR(column("t_s"), 10 * 1e-4, 1e-12);
  EXPECT_NEAR(column("z_m_lower"), (60 - 0.05) * 1e-3, 1e-9);
  EXPECT_NEAR(column("w_m/s_lower"), -0.05 * 1e-3 / 1e-4, 1e-9);
  EXPECT_NEAR(column("Fz_N_lower"), 0.25 * 1e-6 * 1e-3 / 1e-8, 1e-9);
}
