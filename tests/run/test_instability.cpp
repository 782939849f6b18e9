// `settler bench instability` on runs whose out-of-plane motion must not grow (issue 35): one
// sphere at Ga 30, far below the path instability of a sphere (Ga 155, Jenny et al. 2004),
// released 0.02 cells off the plane of symmetry, run through the same run_scene as production.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/strict_json.hpp"
#include "run/instability.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"

using namespace settler;
namespace fs = std::filesystem;

namespace {

fs::path run_example(const std::string& name) {
  std::ifstream in(fs::path(SETTLER_SOURCE_DIR) / "examples" / "scenes" / (name + ".json"));
  std::stringstream text;
  text << in.rdbuf();
  const auto s = scene::scene_from_json(io::parse_strict_json(text.str()));
  const fs::path dir = fs::temp_directory_path() / "settler-test-instability" / name;
  fs::remove_all(dir);
  run::RunOptions o;
  o.out = dir;
  o.progress = false;
  const auto r = run::run_scene(s, o);
  EXPECT_EQ(r.status, run::RunStatus::done) << r.message;
  return dir;
}

}  // namespace

TEST(Instability, ASphereBelowItsPathInstabilityReturnsToThePlane) {
  const auto j = run::instability_of_directory(run_example("instability-sphere"), {});
  const auto& fit = j.at("offset_cells");
  ASSERT_TRUE(fit.at("ok").get<bool>()) << j.dump(2);
  EXPECT_GT(j.at("fall_deq").get<double>(), 25);
  EXPECT_LT(fit.at("sigma_per_deq").get<double>(), -0.05) << j.dump(2);
  EXPECT_EQ(fit.at("window").at("chosen_by").get<std::string>().rfind("fixed", 0), 0u);
  EXPECT_FALSE(j.at("yaw_degrees").at("ok").get<bool>());  // a sphere has no axis
}

TEST(Instability, ADirectoryWithoutARunIsRefusedNamingTheFile) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-instability" / "empty";
  fs::create_directories(dir);
  try {
    run::instability_of_directory(dir, {});
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json"), std::string::npos) << e.what();
  }
}
