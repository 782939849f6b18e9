// Scene documents: a full document round-trips, every bad field is named with what is allowed,
// SI input keeps the Reynolds number, and the schema in schema/ documents exactly the fields
// settler writes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <set>

#include "contact/interaction_law.hpp"
#include "scene/contacts.hpp"
#include "scene/effects.hpp"
#include "scene/scene.hpp"
#include "scene/two_disk.hpp"

using namespace settler;
using nlohmann::json;

namespace {

json minimal() {
  return json::parse(R"({
    "settler_scene": 1,
    "domain": {"cells": [24, 48, 24]},
    "fluid": {"viscosity": 0.01},
    "boundaries": {"x_lo": "wall", "x_hi": "wall", "z_lo": "wall", "z_hi": "wall"},
    "gravity": [0, -1e-4, 0],
    "bodies": [{"name": "lead", "shape": {"diameter": 10, "length": 1.2}, "density": 1.2,
                "position": [12, 30, 12], "orientation": {"axis": [1, 0, 0], "angle_deg": -30}}],
    "run": {"steps": 100}
  })");
}

// Expects scene_from_json to refuse doc with a message starting with `field`.
void refused(const json& doc, const std::string& field, const std::string& also = "") {
  try {
    scene::scene_from_json(doc);
    ADD_FAILURE() << "accepted; expected an error at " << field;
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(field, 0), 0u) << m;
    if (!also.empty()) {
      EXPECT_NE(m.find(also), std::string::npos) << m;
    }
  }
}

}  // namespace

TEST(Scene, MinimalDocumentReadsWithDefaults) {
  const auto s = scene::scene_from_json(minimal());
  EXPECT_EQ(s.shape.nx, 24);
  EXPECT_EQ(s.faces[lattice::x_lo], lattice::FaceKind::wall);
  EXPECT_EQ(s.faces[lattice::y_lo], lattice::FaceKind::periodic);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.bodies[0].shape, "cylinder");
  EXPECT_EQ(s.bodies[0].motion, body::Motion::free);
  // Axis of symmetry tilted 30 degrees from z towards y... by a rotation about x.
  const body::Vec3 axis = s.bodies[0].initial.orientation * body::Vec3::UnitZ();
  EXPECT_NEAR(axis.y(), std::sin(30 * std::numbers::pi / 180), 1e-12);
  EXPECT_EQ(s.fidelity.precision, lattice::Precision::single);
  EXPECT_EQ(s.fidelity.impulse_relaxation, 16);
  EXPECT_EQ(s.contacts.mode, scene::ContactsMode::automatic);
  EXPECT_EQ(s.output.trajectory_every, 100);
}

// contacts.lubrication_scale (a diagnostic): the model's lubrication with that multiple of the
// viscosity, so its force scales with it; the fluid's own viscosity is untouched.
TEST(Scene, TheLubricationScaleMultipliesTheModelsLubricationOnly) {
  auto doc = minimal();
  const auto plain = scene::scene_from_json(doc);
  doc["contacts"] = {{"lubrication_scale", 3.0}};
  const auto scaled = scene::scene_from_json(doc);
  EXPECT_EQ(scaled.viscosity, plain.viscosity);
  const auto a = scene::contact_settings(plain), b = scene::contact_settings(scaled);
  EXPECT_DOUBLE_EQ(b.pair.viscosity, 3 * a.pair.viscosity);
  EXPECT_DOUBLE_EQ(b.wall.viscosity, 3 * a.wall.viscosity);
  const double gap = 0.3, vn = -0.01, rc = 5, r_star = 2.5, me = 100;
  const auto fa = contact::normal_force(contact::Partner::body, a.pair, gap, vn, rc, r_star, me);
  const auto fb = contact::normal_force(contact::Partner::body, b.pair, gap, vn, rc, r_star, me);
  EXPECT_GT(fa.lubrication, 0);
  EXPECT_NEAR(fb.lubrication, 3 * fa.lubrication, 1e-12 * fb.lubrication);
  doc["contacts"] = {{"lubrication_scale", -1.0}};
  refused(doc, "scene.contacts.lubrication_scale");
}

TEST(Scene, WrittenDocumentReadsBackTheSame) {
  auto doc = minimal();
  doc["output"] = {{"trajectory_every", 10}, {"slices", {{{"axis", "x"}, {"index", 12}}}}};
  doc["contacts"] = {{"mode", "on"}, {"restitution", 0.9}};
  doc["fidelity"] = {{"precision", "double"}, {"collision", "trt"}};
  doc["parameters"] = {{"istar", 5.97e-3}, {"re", 100}};
  const auto s = scene::scene_from_json(doc);
  const json once = scene::to_json(s);
  const json twice = scene::to_json(scene::scene_from_json(once));
  EXPECT_EQ(once, twice);
  EXPECT_EQ(once["parameters"]["re"], 100);
  EXPECT_EQ(once["contacts"]["restitution"], 0.9);
}

TEST(Scene, EveryBadFieldIsNamedWithWhatIsAllowed) {
  auto d = minimal();
  d["bodies"][0]["shpe"] = 1;
  refused(d, "scene.bodies[0].shpe", "allowed here");
  d = minimal();
  d["bodies"][0]["shape"]["diameter"] = -2;
  refused(d, "scene.bodies[0].shape.diameter", "> 0");
  d = minimal();
  d["run"].erase("steps");
  refused(d, "scene.run.steps", "missing");
  d = minimal();
  d["fidelity"] = {{"collision", "lbgk"}};
  refused(d, "scene.fidelity.collision", "bgk, trt, mrt");
  d = minimal();
  d["fidelity"] = {{"cover_impulses", "maybe"}};
  refused(d, "scene.fidelity.cover_impulses", "auto, on, off");
  d = minimal();
  d["boundaries"] = {{"y_lo", "wall"}};
  refused(d, "scene.boundaries.y_lo", "both periodic");
  d = minimal();
  d["bodies"].push_back(d["bodies"][0]);
  refused(d, "scene.bodies[1].name", "twice");
  d = minimal();
  d["bodies"][0]["position"] = {12, 60, 12};
  refused(d, "scene.bodies[0].position", "outside");
  d = minimal();
  d["bodies"][0]["shape"] = {{"kind", "sphere"}, {"diameter", 4}, {"length", 2}};
  refused(d, "scene.bodies[0].shape.length", "sphere");
  d = minimal();
  d["domain"]["cells"] = {24, 2, 24};
  refused(d, "scene.domain.cells[1]", "4 to 4096");
  d = minimal();
  d["settler_scene"] = 2;
  refused(d, "scene.settler_scene");
  d = minimal();
  d["units"] = {{"system", "lattice"}, {"dx", 1e-3}};
  refused(d, "scene.units", "si");
  d = minimal();
  d["contacts"] = {{"layers_body", {0.1, 0.2, -0.005}}};
  refused(d, "scene.contacts.layers_body", "eps0 > eps1");
  refused(json::array(), "scene", "object");
}

TEST(Scene, SiUnitsFollowAppendixBAndKeepTheReynoldsNumber) {
  // The paper's two-disk experiment (Appendix A4): d_c = 9 mm, AR 0.1, rho_f 1010, rho_s 1020.
  const double dc = 9e-3, dx = dc / 18, nu = 1e-6 * 8, u = 0.1;  // an assumed fluid and speed
  json d = json::parse(R"({"settler_scene": 1, "units": {"system": "si"}, "run": {"steps": 10}})");
  d["units"]["dx"] = dx;
  d["units"]["tau"] = 0.56;
  d["domain"] = {{"size", {40 * dx, 80 * dx, 40 * dx}}};
  d["fluid"] = {{"viscosity", nu}, {"density", 1010}};
  d["gravity"] = {0, -9.81, 0};
  d["bodies"] = {{{"shape", {{"diameter", dc}, {"length", 0.1 * dc}}},
                  {"density", 1020},
                  {"position", {20 * dx, 60 * dx, 20 * dx}},
                  {"velocity", {0, -u, 0}}}};
  const auto s = scene::scene_from_json(d);
  EXPECT_EQ(s.shape.ny, 80);
  EXPECT_NEAR(s.bodies[0].diameter, 18, 1e-9);
  EXPECT_NEAR(s.bodies[0].density, 1020.0 / 1010.0, 1e-12);
  EXPECT_NEAR(lattice::tau_from_viscosity(s.viscosity), 0.56, 1e-12);
  // Same Reynolds number in both unit systems.
  const double re_si = u * dc / nu;
  const double re_lattice = -s.bodies[0].initial.velocity.y() * s.bodies[0].diameter / s.viscosity;
  EXPECT_NEAR(re_lattice / re_si, 1.0, 1e-12);
  // Same Froude-like group u^2 / (g d) too: gravity scales with the time step squared.
  const double fr_si = u * u / (9.81 * dc);
  const double v = s.bodies[0].initial.velocity.y();
  EXPECT_NEAR(v * v / (-s.gravity.y() * s.bodies[0].diameter) / fr_si, 1.0, 1e-12);
  // Issue 21: one mapping for scene, coupler, contacts and fields. Cell i spans [i, i + 1]
  // with its centre at i + 0.5 (where the coupler and the field output put it), the box faces
  // (the walls of the fluid and of the contact model) at 0 and n: SI x = 20 dx is lattice 20,
  // the face between cells 19 and 20, and the SI centre of the box is its lattice centre.
  EXPECT_NEAR(s.bodies[0].initial.position.x(), 20.0, 1e-9);
  EXPECT_NEAR(s.bodies[0].initial.position.y(), 60.0, 1e-9);
  {
    json centred = d;
    centred["bodies"][0]["position"] = {20 * dx, 40 * dx, 20 * dx};
    centred["boundaries"] = {{"x_lo", "wall"}, {"x_hi", "wall"}, {"y_lo", "wall"},
                             {"y_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}};
    const auto c = scene::scene_from_json(centred);
    const auto walls = scene::domain_walls(scene::fluid_config(c));
    ASSERT_EQ(walls.size(), 6u);
    const body::Vec3 p = c.bodies[0].initial.position;
    for (int a = 0; a < 3; ++a) {
      const double low = (p - walls[2 * a].point).dot(walls[2 * a].normal);
      const double high = (p - walls[2 * a + 1].point).dot(walls[2 * a + 1].normal);
      EXPECT_NEAR(low, high, 1e-9) << "axis " << a;
    }
  }
  json bad = d;
  bad["fluid"].erase("density");
  refused(bad, "scene.fluid.density", "kg/m^3");
  bad = d;
  bad["domain"] = {{"cells", {40, 80, 40}}, {"size", {1, 1, 1}}};
  refused(bad, "scene.domain", "either");
}

namespace {

// Every key of `written` must be a property the schema documents, recursively.
void documented(const json& written, const json& schema, const std::string& path) {
  if (written.is_object() && schema.contains("properties")) {
    for (const auto& [key, value] : written.items()) {
      ASSERT_TRUE(schema["properties"].contains(key)) << path << "." << key << " not in the schema";
      if (path.find("parameters") == std::string::npos)
        documented(value, schema["properties"][key], path + "." + key);
    }
  } else if (written.is_array() && schema.contains("items") && schema["items"].is_object()) {
    for (const auto& item : written) documented(item, schema["items"], path + "[]");
  }
}

}  // namespace

TEST(Scene, SchemaDocumentsEveryFieldWritten) {
  std::ifstream in(SETTLER_SCHEMA_DIR "/scene.schema.json");
  ASSERT_TRUE(in) << "schema/scene.schema.json not found";
  const json schema = json::parse(in);
  auto doc = minimal();
  doc["output"] = {{"slices", {{{"axis", "z"}, {"index", 3}}}}};
  documented(scene::to_json(scene::scene_from_json(doc)), schema, "scene");
  // And everything the schema lists at the top is a field the reader accepts.
  for (const auto& [key, value] : schema["properties"].items()) {
    auto d = minimal();
    if (d.contains(key)) continue;
    d[key] = json::object();
    try {
      scene::scene_from_json(d);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).find("unknown field"), std::string::npos)
          << key << ": " << e.what();
    }
  }
}

namespace {

// A value for a schema leaf other than `current` (the value a reader gives when the key is
// absent), or null for a leaf this walk cannot vary on its own.
json other_value(const json& prop, const json& current) {
  if (prop.contains("enum")) {
    for (const auto& v : prop["enum"])
      if (v != current) return v;
    return nullptr;
  }
  const std::string type = prop.value("type", "");
  if (type == "boolean") return !current.get<bool>();
  if (type == "string") return current == "x" ? "y" : "x";
  if (type == "integer") {
    const std::int64_t x = current.is_number() ? current.get<std::int64_t>() : 1;
    const std::int64_t hi = prop.value("maximum", std::int64_t(1) << 40);
    return x + 1 <= hi ? x + 1 : x - 1;
  }
  if (type == "number" && current.is_number()) return current.get<double>() * 0.875;
  if (type == "array" && current.is_array() && current.size() == 3 && current[0].is_number()) {
    json v = current;
    for (auto& x : v) x = x.get<double>() * 1.25;
    return v;
  }
  return nullptr;
}

const json* at_path(const json& doc, const std::vector<std::string>& path) {
  const json* j = &doc;
  for (const auto& k : path) {
    if (j->is_array()) {
      j = &(*j)[std::stoul(k)];
      continue;
    }
    if (!j->contains(k)) return nullptr;
    j = &(*j)[k];
  }
  return j;
}

json& put(json& doc, const std::vector<std::string>& path) {
  json* j = &doc;
  for (const auto& k : path) j = j->is_array() ? &(*j)[std::stoul(k)] : &(*j)[k];
  return *j;
}

}  // namespace

TEST(Scene, EveryAcceptedKeyWithANonDefaultValueSurvivesReadWriteRead) {
  // Every leaf the schema documents is set, one at a time, to a value other than what the
  // reader gives without it; the document written from the scene must hold the key with that
  // value, and reading it back must write the same document again. Left out, with the reason:
  // fidelity.preset (a preset is written as the keys it sets), units and domain.size and
  // fluid.density (SI input is written in lattice units), settler_scene (a constant),
  // orientation and slices (their own tests above), parameters (free-form, kept as given),
  // si_frame (a record written only for scenes read from SI: its own test below).
  const json schema = scene::scene_schema();
  const json base = scene::to_json(scene::scene_from_json(minimal()));
  const std::set<std::string> skipped = {
      "settler_scene", "units",         "parameters",           "fidelity.preset",
      "domain.size",   "fluid.density", "bodies.0.orientation", "output.slices",
      "domain.cells",  "si_frame"};
  std::vector<std::vector<std::string>> leaves;
  std::function<void(const json&, std::vector<std::string>)> walk =
      [&](const json& s, std::vector<std::string> p) {
        if (s.contains("properties")) {
          for (const auto& [k, sub] : s["properties"].items()) {
            auto q = p;
            q.push_back(k);
            walk(sub, q);
          }
        } else if (s.value("type", "") == "array" && s.contains("items") &&
                   s["items"].contains("properties")) {
          p.push_back("0");
          walk(s["items"], p);
        } else {
          leaves.push_back(p);
        }
      };
  walk(schema, {});
  int varied = 0;
  for (const auto& path : leaves) {
    std::string name;
    for (const auto& k : path) name += (name.empty() ? "" : ".") + k;
    bool skip = false;
    for (const auto& s : skipped) skip = skip || name == s || name.rfind(s + ".", 0) == 0;
    if (skip) continue;
    const json* current = at_path(base, path);
    if (!current) {
      ADD_FAILURE() << name << ": documented, but not written for the minimal scene";
      continue;
    }
    const json prop = [&] {
      const json* p = &schema;
      for (const auto& k : path) p = k == "0" ? &(*p)["items"] : &(*p)["properties"][k];
      return *p;
    }();
    const json value = other_value(prop, *current);
    if (value.is_null()) continue;
    json doc = minimal();
    put(doc, path) = value;
    if (name == "bodies.0.shape.kind") doc["bodies"][0]["shape"].erase("length");  // a sphere
    if (path[0] == "boundaries")  // opposite faces alike
      for (const char* f : {"x", "y", "z"})
        if (path[1][0] == *f)
          doc["boundaries"][std::string(f) + "_lo"] = value,
                                             doc["boundaries"][std::string(f) + "_hi"] = value;
    if (name == "contacts.layers_body" || name == "contacts.layers_wall") {
      json& l = put(doc, path);
      l[2] = l[2].get<double>() / 1.25 / 1.25;  // eps2 stays below zero either way
    }
    json written;
    try {
      written = scene::to_json(scene::scene_from_json(doc));
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " = " << value << " refused: " << e.what();
      continue;
    }
    const json* got = at_path(written, path);
    if (!got) {
      ADD_FAILURE() << name << " is accepted but not written back";
      continue;
    }
    EXPECT_EQ(*got, put(doc, path)) << name;
    EXPECT_EQ(scene::to_json(scene::scene_from_json(written)), written) << name;
    ++varied;
  }
  EXPECT_GE(varied, 25);
}

TEST(Scene, TheCommittedSchemaIsTheOneTheReaderTablesGive) {
  // schema/scene.schema.json is written by scripts/write-schemas.sh from the same tables the
  // reader uses: a key added to the reader and not to the file (or the other way) fails here.
  std::ifstream in(SETTLER_SCHEMA_DIR "/scene.schema.json");
  ASSERT_TRUE(in);
  EXPECT_EQ(json::parse(in), scene::scene_schema())
      << "run bash scripts/write-schemas.sh and commit schema/";
}

TEST(Scene, BodyNamesAreWhatTheSchemaAllows) {
  auto d = minimal();
  d["bodies"][0]["name"] = "lead disk";
  refused(d, "scene.bodies[0].name", "letters, digits");
}

TEST(Scene, ADocumentWrittenBeforeAKeyExistedIsTheSameScene) {
  // A run's scene.json from before cover_impulses was written back: it lacks the key, and must
  // still match the scene it was started with (the resume check compares meanings).
  const json now = scene::to_json(scene::scene_from_json(minimal()));
  json before = now;
  before["fidelity"].erase("cover_impulses");
  EXPECT_NE(before, now);
  EXPECT_TRUE(scene::same_scene(before, now));
  json other = now;
  other["fidelity"]["cover_impulses"] = "on";
  EXPECT_FALSE(scene::same_scene(other, now));
}

// Issue 21 items 4 and 5: an SI box rounded to whole cells is said (a warning naming the field,
// the cells and the metres simulated), and the conversion is kept in scene.json to read back.
TEST(Scene, AnSiBoxRoundedToCellsIsWarnedOfAndTheConversionIsKept) {
  json d = json::parse(R"({"settler_scene": 1, "units": {"system": "si", "tau": 0.8},
    "fluid": {"viscosity": 1e-6, "density": 1000}, "run": {"steps": 10}})");
  d["units"]["dx"] = 15e-3 / 16;  // 16 cells per 15 mm: 100 mm is 106.67 cells
  d["domain"] = {{"size", {0.1, 0.08, 0.075}}};
  const auto s = scene::scene_from_json(d);
  EXPECT_EQ(s.shape.nx, 107);
  ASSERT_TRUE(s.si.on);
  EXPECT_DOUBLE_EQ(s.si.dx, 15e-3 / 16);
  EXPECT_DOUBLE_EQ(s.si.size_requested.x(), 0.1);
  std::vector<scene::Finding> rounding;
  for (const auto& f : scene::check_validity(s))
    if (f.field.rfind("domain.size", 0) == 0) rounding.push_back(f);
  // x: 106.67 -> 107 (+0.33); y: 85.33 -> 85 (-0.33); z: 80 exactly, no warning.
  ASSERT_EQ(rounding.size(), 2u);
  EXPECT_FALSE(rounding[0].error);
  EXPECT_EQ(rounding[0].field, "domain.size[0]");
  EXPECT_NE(rounding[0].message.find("106.67 cells"), std::string::npos) << rounding[0].message;
  EXPECT_NE(rounding[0].message.find("+0.33 cells"), std::string::npos) << rounding[0].message;
  EXPECT_EQ(rounding[1].field, "domain.size[1]");
  // scene.json keeps the conversion and both boxes; read back, the record is the same.
  const json written = scene::to_json(s);
  ASSERT_TRUE(written.contains("si_frame"));
  EXPECT_DOUBLE_EQ(written["si_frame"]["dx_m"].get<double>(), 15e-3 / 16);
  EXPECT_NEAR(written["si_frame"]["dt_s"].get<double>(), s.si.dt, 1e-18);
  EXPECT_NEAR(written["si_frame"]["mass_unit_kg"].get<double>(), 1000 * std::pow(15e-3 / 16, 3),
              1e-18);
  EXPECT_NEAR(written["si_frame"]["size_simulated_m"][0].get<double>(), 107 * 15e-3 / 16, 1e-15);
  const auto again = scene::scene_from_json(written);
  EXPECT_TRUE(again.si.on);
  EXPECT_DOUBLE_EQ(again.si.dt, s.si.dt);
  EXPECT_EQ(again.si.size_requested, s.si.size_requested);
  EXPECT_TRUE(scene::same_scene(written, scene::to_json(again)));
  // A box dx divides is not warned of; a lattice scene has no frame.
  d["domain"] = {{"size", {0.075, 0.075, 0.075}}};
  for (const auto& f : scene::check_validity(scene::scene_from_json(d)))
    EXPECT_NE(f.field.rfind("domain.size", 0), 0u) << f.message;
  json lattice = d;
  lattice.erase("units");
  lattice["fluid"] = {{"viscosity", 0.1}};
  lattice["domain"] = {{"cells", {8, 8, 8}}};
  EXPECT_FALSE(scene::to_json(scene::scene_from_json(lattice)).contains("si_frame"));
}

// fluid.acceleration and fluid.velocity: lattice units as given, SI converted like gravity and
// a body's velocity; a start the lattice cannot carry is refused naming the key.
TEST(Scene, TheFluidsAccelerationAndVelocityReadInEitherUnits) {
  json d = minimal();
  d["fluid"]["acceleration"] = {1e-6, 0, 0};
  d["fluid"]["velocity"] = {0, 0.02, 0};
  const auto s = scene::scene_from_json(d);
  EXPECT_EQ(s.fluid_acceleration, body::Vec3(1e-6, 0, 0));
  EXPECT_EQ(s.fluid_velocity, body::Vec3(0, 0.02, 0));
  EXPECT_EQ(scene::fluid_config(s).body_force[0], 1e-6);
  const json si = {{"settler_scene", 1},
                   {"units", {{"system", "si"}, {"dx", 1e-3}, {"tau", 0.8}}},
                   {"fluid",
                    {{"viscosity", 1e-6},
                     {"density", 1000},
                     {"acceleration", {0, 0, 1e-4}},
                     {"velocity", {1e-4, 0, 0}}}},
                   {"domain", {{"cells", {8, 8, 8}}}},
                   {"run", {{"steps", 1}}}};
  const auto t = scene::scene_from_json(si);
  const double dt = 1e-3 * 1e-3 * (0.3 / 3) / 1e-6;                     // dx^2 nu_lattice / nu_SI
  EXPECT_NEAR(t.fluid_acceleration.z(), 1e-4 * dt * dt / 1e-3, 1e-15);  // 1e-3 lattice
  EXPECT_NEAR(t.fluid_velocity.x(), 1e-4 * dt / 1e-3, 1e-15);           // 0.01 lattice
  d["fluid"]["velocity"] = {0, 0, 0.18};  // Ma 0.31: past check_validity's 0.3
  try {
    scene::scene_from_json(d);
    ADD_FAILURE() << "a fluid at Ma 0.31 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scene.fluid.velocity", 0), 0u) << e.what();
  }
  d["fluid"]["velocity"] = {0, 0, 0};
  d["fluid"]["acceleration"] = {0, 0.02, 0};
  try {
    scene::scene_from_json(d);
    ADD_FAILURE() << "a fluid force of 0.02 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scene.fluid.acceleration", 0), 0u) << e.what();
  }
}
