// Every bad parameter of the fluid engine is refused with a message that names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lattice/fluid_lattice.hpp"

using namespace settler::lattice;

namespace {

template <class F>
void expect_refused(F&& build, const std::string& needle) {
  try {
    build();
    ADD_FAILURE() << "accepted, expected an error mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

FluidConfig ok_config() {
  FluidConfig c;
  c.shape = {4, 4, 4};
  return c;
}

}  // namespace

TEST(Params, TauAtOrBelowHalfIsRefused) {
  for (double tau : {0.5, 0.3, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity(), 51.0}) {
    auto c = ok_config();
    c.collision.tau = tau;
    expect_refused([&] { FluidLattice<double> l(c); }, "collision.tau");
  }
}

TEST(Params, NonPositiveSizesAreRefused) {
  for (auto s : {GridShape{0, 4, 4}, GridShape{4, -1, 4}, GridShape{4, 4, 0}}) {
    auto c = ok_config();
    c.shape = s;
    expect_refused([&] { FluidLattice<float> l(c); }, "shape");
  }
  expect_refused([] { Layout l({0, 1, 1}, 8); }, "positive");
}

TEST(Params, RatesOutsideTheStableRangeAreRefused) {
  auto c = ok_config();
  c.collision.mrt.s_q = 2.0;
  expect_refused([&] { FluidLattice<double> l(c); }, "mrt.s_q");
  c = ok_config();
  c.collision.mrt.s_e = std::numeric_limits<double>::quiet_NaN();
  expect_refused([&] { FluidLattice<double> l(c); }, "mrt.s_e");
  c = ok_config();
  c.collision.trt_magic = 0;
  expect_refused([&] { FluidLattice<double> l(c); }, "trt_magic");
}

TEST(Params, InconsistentBoundariesAreRefused) {
  auto c = ok_config();
  c.boundaries.faces[y_lo].kind = FaceKind::wall;  // y_hi stays periodic
  expect_refused([&] { FluidLattice<double> l(c); }, "periodic opposite");
  c = ok_config();
  c.boundaries.faces[z_lo].kind = c.boundaries.faces[z_hi].kind = FaceKind::wall;
  c.boundaries.faces[z_hi].velocity = {0, 0, 0.01};
  expect_refused([&] { FluidLattice<double> l(c); }, "tangentially");
  c = ok_config();
  c.boundaries.faces[x_lo].kind = c.boundaries.faces[x_hi].kind = FaceKind::wall;
  c.boundaries.faces[x_lo].velocity = {0, 0.5, 0};
  expect_refused([&] { FluidLattice<double> l(c); }, "boundaries.x_lo.velocity");
  c = ok_config();
  c.boundaries.faces[x_lo].kind = FaceKind::velocity_inlet;
  c.boundaries.faces[x_hi].kind = FaceKind::pressure_outlet;
  c.boundaries.faces[x_hi].density = std::numeric_limits<double>::quiet_NaN();
  expect_refused([&] { FluidLattice<double> l(c); }, "boundaries.x_hi.density");
}

TEST(Params, BadBodyForceIsRefused) {
  auto c = ok_config();
  c.body_force = {0, std::numeric_limits<double>::quiet_NaN(), 0};
  expect_refused([&] { FluidLattice<double> l(c); }, "body_force");
}

TEST(Params, UnknownNamesAreRefused) {
  expect_refused([] { settler::enum_from_name<CollisionKind>("lbgk", "collision"); },
                 "bgk, trt, mrt");
  expect_refused([] { settler::enum_from_name<Precision>("float16", "precision"); },
                 "float, double, half");
  EXPECT_EQ(settler::enum_from_name<Precision>("half", "precision"), Precision::half);
  expect_refused([] { settler::enum_from_name<Precision>("half-c", "precision"); },
                 "float, double, half");  // FP16C was measured and removed (issue 16)
  expect_refused([] { settler::enum_from_name<FaceKind>("slip", "x_lo"); }, "periodic, wall");
  EXPECT_EQ(settler::enum_from_name<CollisionKind>("trt", "collision"), CollisionKind::trt);
  // One name per value, the same the documents use: "single" was accepted here only.
  expect_refused([] { settler::enum_from_name<Precision>("single", "precision"); },
                 "float, double, half");
  EXPECT_EQ(settler::name_of(Precision::single), "float");
  for (auto k : {CollisionKind::bgk, CollisionKind::trt, CollisionKind::mrt})
    EXPECT_EQ(settler::enum_from_name<CollisionKind>(settler::name_of(k), "collision"), k);
}

TEST(Health, NonFiniteAndRunawayValuesAreReportedWithTheirCell) {
  FluidConfig c = ok_config();
  FluidLattice<double> lat(c);
  lat.initialize([](int, int, int) { return std::array<double, 4>{0, 0.01, 0, 0}; });
  EXPECT_TRUE(lat.check_health().ok);
  lat.set_post_collision(2, 3, 1, 1, std::numeric_limits<double>::quiet_NaN());
  const Health h = lat.check_health();
  EXPECT_FALSE(h.ok);
  EXPECT_EQ(h.quantity, "non-finite value");
  EXPECT_EQ(h.cell, (std::array<int, 3>{2, 3, 1}));
  lat.initialize([](int, int, int) { return std::array<double, 4>{0, 0.5, 0, 0}; });
  const Health fast = lat.check_health(0.35);
  EXPECT_FALSE(fast.ok);
  EXPECT_EQ(fast.quantity, "speed");
  EXPECT_NEAR(fast.value, 0.5, 1e-12);
}
