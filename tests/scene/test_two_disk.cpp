// The paper's two-disk set-up as a scene: Table 1 through eq 1.1, the section 3 geometry, the
// viscosity and gravity from (Re, u_ref), and the validity limits with their knobs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "body/drag_correlation.hpp"
#include "scene/presets.hpp"
#include "scene/two_disk.hpp"

using namespace settler;

TEST(TwoDisk, TableOneAspectRatiosAtTheSphereVolume) {
  // (I*, AR) of Table 1; the AR 0.7 row's printed I* belongs to AR 0.7036 (docs/BODIES.md).
  const double rows[][2] = {{5.97e-3, 0.1}, {2.86e-2, 0.4}, {6.88e-2, 0.7036}, {1.37e-1, 1.0}};
  for (const auto& r : rows) {
    scene::TwoDiskParameters p;
    p.istar = r[0];
    p.deq = 16;
    const auto s = scene::two_disk_scene(p);
    ASSERT_EQ(s.bodies.size(), 2u);
    const auto& b = s.bodies[0];
    EXPECT_NEAR(b.length / b.diameter, r[1], 0.01 * r[1]) << r[0];
    const double volume = std::numbers::pi / 4 * b.diameter * b.diameter * b.length;
    EXPECT_NEAR(volume, std::numbers::pi / 6 * 16 * 16 * 16, 1e-9) << r[0];
  }
}

TEST(TwoDisk, SectionThreeGeometryAndTheFluidForRe) {
  scene::TwoDiskParameters p;  // I* 5.97e-3, Re 100, theta0 60, d2 2.82, d_eq 8, u_ref 0.04
  const auto s = scene::two_disk_scene(p);
  EXPECT_EQ(s.shape.nx, 75);
  EXPECT_EQ(s.shape.ny, 301);
  EXPECT_EQ(s.faces[lattice::x_lo], lattice::FaceKind::wall);
  EXPECT_EQ(s.faces[lattice::y_lo], lattice::FaceKind::periodic);
  const auto &trail = s.bodies[0], &lead = s.bodies[1];
  EXPECT_EQ(trail.name, "trailing");
  EXPECT_NEAR(trail.initial.position.y(), 301 - 6.27 * 8, 1e-12);
  EXPECT_NEAR(trail.initial.position.y() - lead.initial.position.y(), 2.82 * 8, 1e-12);
  // Pitch theta0: the axis makes 60 degrees with y in the y-z plane.
  const body::Vec3 axis = trail.initial.orientation * body::Vec3::UnitZ();
  EXPECT_NEAR(std::acos(axis.y()) * 180 / std::numbers::pi, 60, 1e-9);
  EXPECT_NEAR(axis.x(), 0, 1e-12);
  // nu = u_ref d_eq / Re, and the weight balances Clift's drag at u_ref.
  EXPECT_NEAR(s.viscosity, 0.04 * 8 / 100, 1e-15);
  const double dc = trail.diameter, volume = std::numbers::pi / 6 * 512;
  const double drag = body::terminal_drag_force(body::clift_disk_drag(100 * dc / 8), 1, 0.04, dc);
  EXPECT_NEAR(-s.gravity.y() * 0.2 * volume, drag, 1e-12);
  EXPECT_EQ(s.parameters["istar"], 5.97e-3);
  EXPECT_TRUE(scene::check_validity(s, 24e9).empty());
  // The scene document reads back as written.
  EXPECT_EQ(scene::to_json(scene::scene_from_json(scene::to_json(s))), scene::to_json(s));
}

// Issue 20: the Mach, thickness and size findings named the quantity but not the JSON path.
TEST(TwoDisk, ValidityFindingsNameTheirJsonPath) {
  auto field_of = [](const std::vector<scene::Finding>& f, const std::string& text) {
    for (const auto& x : f)
      if (x.message.find(text) != std::string::npos) return x.field;
    return std::string("(no such finding)");
  };
  scene::TwoDiskParameters p;
  p.re = 1000;
  p.deq = 6;
  auto s = scene::two_disk_scene(p);
  EXPECT_EQ(field_of(scene::check_validity(s), "cells thick"), "fidelity.deq");
  EXPECT_EQ(field_of(scene::check_validity(s), "stability edge"), "fidelity.deq");
  // The same scene as a hand-written document: the document's own keys.
  s.parameters = nlohmann::json::object();
  s.bodies[1].initial.velocity = body::Vec3(0, -0.3, 0);
  const auto f = scene::check_validity(s);
  EXPECT_EQ(field_of(f, "cells thick"), "bodies[0].shape.length");
  EXPECT_EQ(field_of(f, "Mach number"), "bodies[1].velocity");
  EXPECT_EQ(field_of(f, "stability edge"), "fluid.viscosity");
  s.shape.nx = 10;
  EXPECT_EQ(field_of(scene::check_validity(s), "enlarge the domain"), "domain.cells");
}

// Issue 16: half storage is measured down to Re_dc 50 only; slower flows are warned about.
TEST(TwoDisk, HalfStorageAtLowReIsWarnedAboutNamingThePrecision) {
  const auto half_finding = [](double re, lattice::Precision precision) {
    scene::TwoDiskParameters p;
    p.re = re;
    p.deq = 12;
    p.istar = 2.86e-2;
    auto s = scene::two_disk_scene(p);
    s.fidelity.precision = precision;
    for (const auto& f : scene::check_validity(s))
      if (f.message.find("half storage") != std::string::npos) return f;
    return scene::Finding{false, "", "(none)"};
  };
  const auto slow = half_finding(20, lattice::Precision::half);
  EXPECT_EQ(slow.field, "fidelity.precision") << slow.message;
  EXPECT_FALSE(slow.error);
  EXPECT_EQ(half_finding(100, lattice::Precision::half).field, "(none)");
  EXPECT_EQ(half_finding(20, lattice::Precision::single).field, "(none)");
}

TEST(TwoDisk, ValidityLimitsNameTheKnob) {
  auto has = [](const std::vector<scene::Finding>& f, bool error, const std::string& text) {
    for (const auto& x : f)
      if (x.error == error && x.message.find(text) != std::string::npos) return true;
    return false;
  };
  scene::TwoDiskParameters p;
  p.re = 1000;
  p.deq = 6;
  auto f = scene::check_validity(scene::two_disk_scene(p), 24e9);
  EXPECT_TRUE(has(f, true, "raise d_eq or u_ref"));  // tau 0.5007
  EXPECT_TRUE(has(f, true, "cells thick"));          // l_c 1.13 < sqrt 2
  p = {};
  p.deq = 48;
  f = scene::check_validity(scene::two_disk_scene(p), 1e9);  // 48^3 * 9.4^2 * 37.6 cells
  EXPECT_TRUE(has(f, true, "lower d_eq or use float"));
  p = {};
  p.u_ref = 0.12;
  EXPECT_TRUE(has(scene::check_validity(scene::two_disk_scene(p), 24e9), false, "Mach"));
  // The hard cases' findings (docs/ACCURACY.md): disks overlapping at release are refused; an
  // exactly coaxial release is warned about, a tilted one is not.
  p = {};
  p.istar = 2.86e-2, p.deq = 4, p.d2 = 0.94;
  EXPECT_TRUE(has(scene::check_validity(scene::two_disk_scene(p)), true, "overlap at release"));
  p = {};
  p.theta0 = 0;
  EXPECT_TRUE(has(scene::check_validity(scene::two_disk_scene(p)), false, "coaxial"));
  p.theta0 = 1;
  EXPECT_FALSE(has(scene::check_validity(scene::two_disk_scene(p)), false, "coaxial"));
  p = {};
  p.theta0 = 120;
  EXPECT_THROW(scene::two_disk_scene(p), std::invalid_argument);
  p = {};
  p.re = -1;
  try {
    scene::two_disk_scene(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--re"), std::string::npos);
  }
}

TEST(FidelityPresets, AScenesPresetGivesTheNumericalDefaultsAndKeysBesideItWin) {
  scene::TwoDiskParameters p;
  p.deq = 8;
  auto doc = scene::to_json(scene::two_disk_scene(p));
  doc["fidelity"] = {{"preset", "standard"}, {"collision", "trt"}};
  const auto s = scene::scene_from_json(doc);
  EXPECT_EQ(s.fidelity.collision, lattice::CollisionKind::trt);
  EXPECT_EQ(s.fidelity.interpolation, coupling::Interpolation::quadratic);
  doc["fidelity"] = {{"preset", "sloppy"}};
  try {
    scene::scene_from_json(doc);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("preset"), std::string::npos) << e.what();
  }
  // Every preset names a purpose and builds the paper's set-up at its d_eq.
  for (const auto& q : scene::fidelity_presets()) {
    EXPECT_FALSE(q.purpose.empty()) << q.name;
    scene::TwoDiskParameters t;
    t.istar = 2.86e-2, t.deq = q.deq, t.u_ref = q.u_ref;
    EXPECT_NO_THROW(scene::two_disk_scene(t)) << q.name;
  }
}
