// A scene builds only the effects it calls for: no contacts for one disk, no integrator or
// refilling for fixed bodies, no periodic exchange in a closed box; and it runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "scene/contacts.hpp"
#include "scene/effect_registry.hpp"
#include "scene/refinement.hpp"
#include "scene/reynolds_control.hpp"
#include "scene/simulation.hpp"

using namespace settler;
using nlohmann::json;
using Names = std::vector<std::string>;

namespace {

json disk(const std::string& name, double y, const std::string& motion = "free") {
  return {{"name", name},
          {"shape", {{"diameter", 8}, {"length", 1.6}}},
          {"density", 1.2},
          {"position", {10, y, 10}},
          {"motion", motion}};
}

scene::Scene make(json bodies, json boundaries, json extra = json::object()) {
  json d = {{"settler_scene", 1},
            {"domain", {{"cells", {20, 40, 20}}}},
            {"fluid", {{"viscosity", 0.05}}},
            {"boundaries", boundaries},
            {"gravity", {0, -1e-5, 0}},
            {"bodies", bodies},
            {"run", {{"steps", 10}}}};
  d.update(extra);
  return scene::scene_from_json(d);
}

const json paper_faces = {{"x_lo", "wall"}, {"x_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}};
const json closed = {{"x_lo", "wall"}, {"x_hi", "wall"}, {"y_lo", "wall"},
                     {"y_hi", "wall"}, {"z_lo", "wall"}, {"z_hi", "wall"}};

}  // namespace

TEST(Simulation, SingleDiskInAPeriodicBoxBuildsNoLubricationOrContact) {
  scene::Simulation<float> sim(make(json::array({disk("a", 25)}), json::object()));
  EXPECT_EQ(sim.active_effects(), (Names{"gravity_buoyancy", "bounce_back+refill", "periodic",
                                         "collide_stream", "integrate_bodies"}));
  EXPECT_EQ(sim.contacts(), nullptr);
  for (int s = 0; s < 20; ++s) sim.step();
  EXPECT_LT(sim.bodies()[0].pose().velocity.y(), 0);  // it falls
  EXPECT_TRUE(sim.fluid().check_health().ok);
}

TEST(Simulation, FixedBodyBuildsNoIntegratorOrRefilling) {
  scene::Simulation<double> sim(make(json::array({disk("a", 20, "fixed")}), json::object()));
  EXPECT_EQ(sim.active_effects(), (Names{"bounce_back", "periodic", "collide_stream"}));
  sim.step();
  EXPECT_EQ(sim.bodies()[0].pose().position.y(), 20);
}

TEST(Simulation, ClosedBoxBuildsNoPeriodicExchange) {
  scene::Simulation<float> sim(make(json::array(), closed));
  EXPECT_EQ(sim.active_effects(), (Names{"walls", "collide_stream"}));
  const auto& counts = sim.fluid().boundary_links().count_by_kind;
  EXPECT_EQ(counts[int(lattice::FaceKind::periodic)], 0u);
  EXPECT_GT(counts[int(lattice::FaceKind::wall)], 0u);
}

TEST(Simulation, TwoFreeDisksGetContactsAndTheTankBottomBalancesTheirWeight) {
  auto s = make(json::array({disk("lead", 15), disk("trail", 27)}), paper_faces,
                {{"tank_bottom", true}});
  scene::Simulation<float> sim(s);
  EXPECT_EQ(sim.active_effects().back(), "contacts");
  ASSERT_NE(sim.contacts(), nullptr);
  EXPECT_EQ(sim.contacts()->settings().walls.size(), 4u);
  EXPECT_DOUBLE_EQ(sim.contacts()->settings().pair.viscosity, 0.05);
  // The fluid is pushed up by the bodies' buoyant weight spread over the fluid cells.
  const double v = 3.14159265358979323846 / 4 * 64 * 1.6;
  const auto cfg_force = sim.fluid().config().body_force;
  EXPECT_NEAR(cfg_force[1] * (20.0 * 40 * 20 - 2 * v), 2 * 0.2 * v * 1e-5, 1e-12);
  s.contacts.mode = scene::ContactsMode::off;
  EXPECT_EQ(scene::Simulation<float>(s).contacts(), nullptr);
}

// fluid.acceleration and fluid.velocity (issue 39: the validation cases as scenes): the fluid's
// own force is added to the tank bottom's, and only the tank bottom's follows gravity's scale
// (the Reynolds controller's); the fluid starts at the given velocity.
TEST(Simulation, TheFluidsOwnForceAddsToTheTankBottomsAndGravitysScaleLeavesIt) {
  auto s = make(
      json::array({disk("lead", 15)}), json::object(),
      {{"tank_bottom", true},
       {"fluid",
        {{"viscosity", 0.05}, {"acceleration", {2e-6, 0, -1e-6}}, {"velocity", {0.01, 0, 0.02}}}}});
  scene::Simulation<double> sim(s);
  const double v = 3.14159265358979323846 / 4 * 64 * 1.6;
  const double tank = 0.2 * v * 1e-5 / (20.0 * 40 * 20 - v);
  auto f = sim.fluid().config().body_force;
  EXPECT_NEAR(f[0], 2e-6, 1e-18);
  EXPECT_NEAR(f[1], tank, 1e-18);
  EXPECT_NEAR(f[2], -1e-6, 1e-18);
  // The populations start at the equilibrium of that velocity (the reported velocity takes off
  // half a step of the force, as it does for every forced cell).
  const auto m = sim.fluid().macroscopic_at(3, 5, 7);
  EXPECT_NEAR(m[1] + 0.5 * f[0], 0.01, 1e-12);
  EXPECT_NEAR(m[3] + 0.5 * f[2], 0.02, 1e-12);
  sim.loop().world().shared.get<scene::GravityScale>().now = 0.5;  // as the controller sets it
  sim.step();
  f = sim.fluid().config().body_force;
  EXPECT_NEAR(f[0], 2e-6, 1e-18);
  EXPECT_NEAR(f[1], 0.5 * tank, 1e-18);
  EXPECT_NEAR(f[2], -1e-6, 1e-18);
}

// Issue 21: contacts "auto" is on when a body can come within the model's reach of a wall or
// another body during the run. (It gave one free body, or a body driven into a wall, neither
// lubrication nor solid contact.)
TEST(ContactsAuto, AFreeBodyInABoxWithWallsGetsContacts) {
  scene::Simulation<float> sim(make(json::array({disk("a", 25)}), paper_faces));
  ASSERT_NE(sim.contacts(), nullptr);
  EXPECT_EQ(sim.active_effects().back(), "contacts");
  EXPECT_EQ(sim.contacts()->settings().walls.size(), 4u);
}

TEST(ContactsAuto, APrescribedBodyHeadingIntoAWallGetsContacts) {
  json b = disk("p", 20, "prescribed");
  b["velocity"] = {0, -0.01, 0};  // 10 steps of 0.01 from y = 20 never reach the floor...
  auto s = make(json::array({b}), closed);
  EXPECT_FALSE(scene::wants_contacts(s));
  s.steps = 1600;  // ...1600 steps bring its rim (y - 4) to 0
  EXPECT_TRUE(scene::wants_contacts(s));
  EXPECT_NE(scene::Simulation<float>(s).contacts(), nullptr);
}

TEST(ContactsAuto, APrescribedBodyPassingAFixedOneGetsContactsOnlyIfItComesClose) {
  json fixed = disk("f", 20, "fixed"), mover = disk("m", 20, "prescribed");
  mover["position"] = {10, 20, 2};  // 8 cells before f along z...
  mover["velocity"] = {0, 0, 0.01};
  auto s = make(json::array({fixed, mover}), json::object());
  s.steps = 2000;  // ...and through it: the least distance is 0 in the middle of the run
  EXPECT_TRUE(scene::wants_contacts(s));
  s.bodies[1].initial.position = {10, 32, 2};  // the same path 12 cells higher: 4 cells apart
  EXPECT_FALSE(scene::wants_contacts(s));
}

TEST(ContactsAuto, FixedBodiesAndPathsThatStayAwayGetNoContactEffect) {
  auto s = make(json::array({disk("a", 20, "fixed"), disk("b", 30, "fixed")}), closed);
  EXPECT_FALSE(scene::wants_contacts(s));
  scene::Simulation<float> sim(s);
  EXPECT_EQ(sim.contacts(), nullptr);
  for (const auto& e : sim.active_effects()) EXPECT_EQ(e.find("contacts"), std::string::npos);
  json away = disk("p", 20, "prescribed");
  away["velocity"] = {0, 0.001, 0};  // 10 steps up the middle of a closed box
  EXPECT_FALSE(scene::wants_contacts(make(json::array({away}), closed)));
  // Asked for, the model is there whatever the geometry, as the integrator of the moving body.
  auto on = make(json::array({away}), closed, {{"contacts", {{"mode", "on"}}}});
  EXPECT_TRUE(scene::wants_contacts(on));
  EXPECT_NE(scene::Simulation<float>(on).contacts(), nullptr);
}

TEST(Simulation, PrescribedBodyMovesAtItsVelocity) {
  json b = disk("p", 20, "prescribed");
  b["velocity"] = {0, 0.01, 0};
  scene::Simulation<double> sim(make(json::array({b}), json::object()));
  for (int s = 0; s < 10; ++s) sim.step();
  EXPECT_NEAR(sim.bodies()[0].pose().position.y(), 20.1, 1e-12);
  EXPECT_EQ(sim.active_effects().front(), "bounce_back+refill");
}

TEST(Simulation, ADiskFallingOntoTheFloorRestsOnItsContactLayerInsideTheDomain) {
  // The contact model's wall planes must be where the fluid's walls are (half a cell outside
  // the outer nodes): a disk that settles onto the floor rests on the lubrication / contact
  // layer at y = 0, and never reaches a cell beyond the wall (with the planes half a cell off it
  // reached cell -1 before the first contact force).
  json b = disk("a", 8);
  b["density"] = 1.5;
  // One free disk in a closed box gets its wall contacts by default (issue 21).
  auto s = make(json::array({b}), closed, {{"gravity", {0, -3e-3, 0}}});
  scene::Simulation<double> sim(s);
  ASSERT_NE(sim.contacts(), nullptr);
  double lowest = 1e9;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_NO_THROW(sim.step()) << "step " << k;
    lowest = std::min(lowest, sim.bodies()[0].pose().position.y() - 4.0);
  }
  const auto& p = sim.bodies()[0].pose();
  const double bottom = p.position.y() - 4.0;  // on its rim: the axis (z) lies horizontal
  EXPECT_LT(bottom, 0.15) << "it did not reach the floor";
  EXPECT_GT(lowest, -0.05) << "it sank into the floor";
  EXPECT_LT(std::abs(p.velocity.y()), 1e-4) << "it is not at rest";
  EXPECT_TRUE(sim.fluid().check_health().ok);
}

// Issue 18: effects come from one registry and the assembled list is checked before a step.
TEST(EffectList, TheRegistryListsEveryEffectOnceInTheOrderTheyRun) {
  const auto& r = scene::effect_registry<float>();
  std::vector<std::string> names;
  for (const auto& e : r) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"reynolds_control", "gravity_buoyancy", "refinement",
                                             "bounce_back", "walls", "collide_stream", "contacts",
                                             "integrate_bodies"}));
}

// Each registration names the scene keys it reads, and they are the scene's keys: a renamed
// key fails here. Every fidelity key but the preset, and the contacts and Reynolds-control
// sections, belong to an effect (what `settler scene effects` prints).
TEST(EffectList, EveryEffectsKnobsAreKeysOfTheSceneAndEveryFidelityKeyHasAnEffect) {
  std::set<std::string> owned;
  for (const auto& r : scene::effect_registry<float>())
    for (const char* key : r.knobs) {
      EXPECT_NO_THROW(scene::scene_key_schema(key)) << r.name << ": " << key;
      owned.insert(key);
    }
  EXPECT_THROW(scene::scene_key_schema("fidelity.no_such_key"), std::out_of_range);
  for (const auto& [key, _] : scene::scene_key_schema("fidelity")["properties"].items())
    if (key != "preset") {
      EXPECT_TRUE(owned.count("fidelity." + key)) << "fidelity." << key;
    }
  EXPECT_TRUE(owned.count("contacts"));
  EXPECT_TRUE(owned.count("reynolds_control"));
}

// What one effect hands another is a kind declared beside its producer; a scene without the
// producer reads the kind's initial value, and a reader cannot change what it reads.
TEST(EffectList, SharedStateReadsTheProducersInitialValueUntilItRuns) {
  scene::SharedState shared;
  const auto& reader = shared;
  EXPECT_EQ(reader.get<scene::GravityScale>().now, 1.0);
  EXPECT_TRUE(std::isnan(reader.get<scene::GravityScale>().window_mean));
  shared.get<scene::GravityScale>().now = 0.8;
  EXPECT_EQ(reader.get<scene::GravityScale>().now, 0.8);
  EXPECT_EQ(reader.get<scene::FineWindow>().moves, 0u);
  // In a run: the controller hands on the scale of the step and, past its early fall, the
  // mean the labels scale forces by: both what its report says.
  auto s = make(json::array({disk("a", 25)}), json::object(),
                {{"reynolds_control", {{"target", 5}, {"block", 0.5}}}, {"run", {{"steps", 100}}}});
  scene::Simulation<double> sim(s);
  for (int k = 0; k < 60; ++k) sim.step();  // past the early fall (40 steps)
  const auto& handed = sim.loop().world().shared.get<scene::GravityScale>();
  const auto timings = sim.loop().timings();
  ASSERT_EQ(timings.front().name, "reynolds_control");
  const auto& report = timings.front().report;
  ASSERT_TRUE(std::isfinite(handed.window_mean));
  EXPECT_EQ(double(report["gravity_scale_after_fast"]["mean"]), handed.window_mean);
  // Found in review: World::shared is not in checkpoints, so a run resumed at its end (no step
  // left) read no window and labelled at scale 1; the controller hands its kinds on again.
  scene::State saved;
  sim.loop().save(saved);
  scene::Simulation<double> resumed(s);
  resumed.loop().restore(saved);
  const auto& again = resumed.loop().world().shared.get<scene::GravityScale>();
  EXPECT_EQ(again.window_mean, handed.window_mean);
}

// The Reynolds controller sets the scale gravity_buoyancy reads: without it there is nothing to
// scale, and after it the scale would come a step late.
TEST(EffectList, TheReynoldsControllerNeedsGravityAfterIt) {
  using scene::EffectTiming;
  const EffectTiming sweep{"collide_stream", scene::kSweep, 0};
  const EffectTiming control{"reynolds_control", scene::kGeometry, 0};
  const EffectTiming gravity{"gravity_buoyancy", scene::kGeometry | scene::kForces, 0};
  const EffectTiming integrate{"integrate_bodies", scene::kIntegrate, 0};
  EXPECT_NO_THROW(scene::check_effect_list({control, gravity, sweep, integrate}, true));
  auto refusal = [](const std::vector<EffectTiming>& list) {
    try {
      scene::check_effect_list(list, true);
    } catch (const std::logic_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal({control, sweep, integrate}).find("no gravity"), std::string::npos);
  EXPECT_NE(refusal({gravity, control, sweep, integrate}).find("before gravity_buoyancy"),
            std::string::npos);
  // The rule is data of the registry, naming registered effects in the registry's own order.
  const auto& registry = scene::effect_registry<float>();
  const auto index = [&](const std::string& name) {
    for (std::size_t i = 0; i < registry.size(); ++i)
      if (registry[i].name == name) return int(i);
    return -1;
  };
  for (const auto& rule : scene::effect_order_rules()) {
    EXPECT_GE(index(rule.first), 0) << rule.first;
    EXPECT_GT(index(rule.then), index(rule.first)) << rule.first << " then " << rule.then;
  }
}

TEST(EffectList, AListThatCannotRunIsRefusedWithItsReason) {
  using scene::EffectTiming;
  const EffectTiming sweep{"collide_stream", scene::kSweep, 0};
  const EffectTiming integrate{"integrate_bodies", scene::kIntegrate, 0};
  const EffectTiming walls{"walls", scene::kBoundaries, 0};
  auto refused = [](const std::vector<EffectTiming>& list, bool moving, const std::string& why) {
    try {
      scene::check_effect_list(list, moving);
      ADD_FAILURE() << "accepted; expected: " << why;
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  EXPECT_NO_THROW(scene::check_effect_list({walls, sweep, integrate}, true));
  EXPECT_NO_THROW(scene::check_effect_list({walls, sweep}, false));
  refused({walls, sweep, walls}, false, "twice");
  refused({walls}, false, "exactly one sweep");
  refused({walls, sweep, integrate, {"other_integrator", scene::kIntegrate, 0}}, true,
          "two effects integrate");
  refused({walls, sweep}, true, "stand still");
  refused({walls, sweep, {"idle", 0u, 0}}, false, "joins no stage");
}

// An effect's memory is keyed by its registration's name, not by what its instance calls
// itself ("periodic+walls" by the faces, "bounce_back+refill" when a body moves); checkpoints
// keyed by those names, and by the contact integrator's former name, still restore.
TEST(StepLoop, AnEffectsMemoryIsKeyedByItsRegistrationAndFormerKeysStillRestore) {
  const auto s = make(json::array({disk("a", 25), disk("b", 12)}), paper_faces);
  scene::Simulation<float> a(s);
  EXPECT_EQ(a.active_effects(), (Names{"gravity_buoyancy", "bounce_back+refill", "periodic+walls",
                                       "collide_stream", "contacts"}));
  for (int k = 0; k < 5; ++k) a.step();
  scene::State saved;
  a.loop().save(saved);
  for (const char* id : {"walls", "bounce_back", "contacts"})
    EXPECT_TRUE(saved.count(std::string("effect/") + id + "/seconds")) << id;
  EXPECT_FALSE(saved.count("effect/periodic+walls/seconds"));
  ASSERT_TRUE(saved.count("effect/contacts/contact_normals"));
  // The keys of the checkpoints written before: instance names, and the contact model inside
  // "contacts+integrate_bodies".
  const std::map<std::string, std::string> before = {{"walls", "periodic+walls"},
                                                     {"bounce_back", "bounce_back+refill"},
                                                     {"contacts", "contacts+integrate_bodies"}};
  scene::State old;
  for (const auto& [key, value] : saved) {
    std::string k = key;
    for (const auto& [id, name] : before)
      if (key.rfind("effect/" + id + "/", 0) == 0) k = "effect/" + name + key.substr(7 + id.size());
    old[k] = value;
  }
  ASSERT_FALSE(old.count("effect/contacts/seconds"));
  scene::Simulation<float> b(s);
  ASSERT_NO_THROW(b.loop().restore(old));
  scene::State again;
  b.loop().save(again);
  EXPECT_EQ(again, saved);
}

// Found in review: effect memory was keyed by position ("effect3/gravity_buoyancy/..."), so
// moving an effect in the registry made every older checkpoint unreadable. Keys are by name now;
// a checkpoint in the older form, with other positions, still restores to the same memory.
TEST(StepLoop, ACheckpointKeyedByTheOldPositionsStillRestores) {
  const auto s = make(json::array({disk("a", 25), disk("b", 12)}), paper_faces);
  scene::Simulation<float> a(s);
  for (int k = 0; k < 5; ++k) a.step();
  scene::State saved;
  a.loop().save(saved);
  ASSERT_TRUE(saved.count("effect/gravity_buoyancy/seconds"));
  // The same memory as an older checkpoint wrote it, effects numbered in another order.
  scene::State old;
  int position = 7;
  for (const auto& [key, value] : saved) {
    if (key.rfind("effect/", 0) != 0) {
      old[key] = value;
      continue;
    }
    const std::string rest = key.substr(7), name = rest.substr(0, rest.find('/'));
    old["effect" + std::to_string(position + int(name.size() % 5)) + "/" + rest] = value;
  }
  scene::Simulation<float> b(s);
  ASSERT_NO_THROW(b.loop().restore(old));
  scene::State again;
  b.loop().save(again);
  EXPECT_EQ(again, saved);
  // A checkpoint lacking an effect's memory is refused, naming it.
  scene::State without;
  for (const auto& [key, value] : old)
    if (key.find("/gravity_buoyancy/") == std::string::npos) without[key] = value;
  scene::Simulation<float> c(s);
  try {
    c.loop().restore(without);
    FAIL() << "a checkpoint without gravity_buoyancy's memory was restored";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gravity_buoyancy"), std::string::npos) << e.what();
  }
}
