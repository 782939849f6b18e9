// The `settler` binary as a user meets it: help texts, the demo end to end, and every bad input
// refused with a message that names the option and a non-zero exit code.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/trajectory.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int code;
  std::string output;
};

// `env`: assignments put before the command ("NAME=value"), for the environment switches.
Run run_cli(const std::string& args, const std::string& env = "") {
  const std::string cmd =
      env + (env.empty() ? "" : " ") + std::string(SETTLER_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

}  // namespace

TEST(Cli, HelpListsTheVerbs) {
  const auto r = run_cli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "demo")) << r.output;
  EXPECT_TRUE(contains(r.output, "bench")) << r.output;
  const auto b = run_cli("bench lattice --help");
  EXPECT_EQ(b.code, 0);
  for (const char* opt : {"--size", "--collision", "--precision", "--threads", "--json"})
    EXPECT_TRUE(contains(b.output, opt)) << opt;
  EXPECT_NE(run_cli("").code, 0);  // a verb is required
}

TEST(Cli, DemoWritesFieldsAndAnIndex) {
  const fs::path out = fs::temp_directory_path() / "settler_cli_demo";
  fs::remove_all(out);
  const auto r = run_cli("demo --size 12 --steps 60 --snapshots 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "step")) << r.output;  // progress was shown
  EXPECT_TRUE(fs::exists(out / "fields.xmf"));
  EXPECT_TRUE(fs::exists(out / "fields_000000000.h5"));
  EXPECT_TRUE(fs::exists(out / "fields_000000060.h5"));
}

TEST(Cli, BadInputIsRefusedByName) {
  struct Case {
    const char* args;
    const char* needle;
  };
  const Case cases[] = {
      {"demo --re -5", "--re"},
      {"demo --size 4", "--size"},
      {"demo --re 100000 --size 16", "raise --size"},
      {"demo --collision lbgk", "--collision"},
      {"demo --precision half16", "--precision"},
      {"bench lattice --size 0", "--size"},
      {"bench lattice --repeat 0", "--repeat"},
      {"frobnicate", "frobnicate"},
      // Issue 20: saturated to INT64_MAX before; now refused naming the option.
      {"run /dev/null --out /tmp/x --steps 99999999999999999999", "--steps"},
      {"run /dev/null --out /tmp/x --steps 1.5", "--steps"},
      // Issue 38, 15: `scene two-disk --steps` saturated too, and -1 or 0 became the default;
      // an Re of 1e-310 or 1e-300 built a scene of infinite or absurd viscosity with exit 0.
      {"scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --steps "
       "99999999999999999999",
       "--steps"},
      {"scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --steps -1", "--steps"},
      {"scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --steps 0", "--steps"},
      {"scene two-disk --istar 5.97e-3 --re 1e-310 --theta0 60 --d2 2.82", "--re"},
      {"scene two-disk --istar 5.97e-3 --re 1e-300 --theta0 60 --d2 2.82", "--re"},
      // Issue 38, 15: read until the machine ran out of memory.
      {"submit /dev/zero --state /tmp/settler-test-cli-zero", "larger than 16 MiB"},
      {"run /dev/zero --out /tmp/settler-test-cli-zero-run", "larger than 16 MiB"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_TRUE(contains(r.output, c.needle)) << c.args << " -> " << r.output;
  }
}

TEST(Cli, CoupledBenchReportsTheRatioAndTheEffects) {
  const auto r = run_cli("bench coupled --deq 6 --repeat 1 --steps 2 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  // The step a campaign runs (scene::Simulation's effects, by their instance names).
  for (const char* key :
       {"\"fluid_step_ms\"", "\"coupled_step_ms\"", "\"ratio\"", "\"bounce_back+refill\"",
        "\"collide_stream\"", "\"periodic+walls\"", "\"contacts\""})
    EXPECT_TRUE(contains(r.output, key)) << key;
  const auto bad = run_cli("bench coupled --deq 2");
  EXPECT_NE(bad.code, 0);
  EXPECT_TRUE(contains(bad.output, "--deq")) << bad.output;
}

TEST(Cli, ContactBenchTimesTheNarrowPhaseAndAContactStep) {
  const auto r = run_cli("bench contacts --calls 10 --steps 10 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"full_search_us\"", "\"tracked_search_us\"", "\"contact_step_us\""})
    EXPECT_TRUE(contains(r.output, key)) << key;
  EXPECT_TRUE(contains(r.output, "\"substeps\":5")) << r.output;  // the pair was touching
  EXPECT_NE(run_cli("bench contacts --calls x").code, 0);
}

TEST(Cli, SceneTwoDiskPrintsAReadableSceneOrNamesTheKnob) {
  const auto r = run_cli("scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"settler_scene\"", "\"trailing\"", "\"leading\"", "\"istar\""})
    EXPECT_TRUE(contains(r.output, key)) << key;
  const auto bad =
      run_cli("scene two-disk --istar 5.97e-3 --re 1000 --theta0 60 --d2 2.82 --deq 6");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.output, "raise d_eq")) << bad.output;
  EXPECT_NE(run_cli("scene two-disk --istar 5.97e-3 --re 100 --theta0 60").code, 0);  // no --d2
  // A fidelity preset (--preset P, engine/scene/presets.hpp); --deq beside it wins.
  const auto survey =
      run_cli("scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 2.82 --preset survey");
  ASSERT_EQ(survey.code, 0) << survey.output;
  EXPECT_TRUE(contains(survey.output, "\"deq\": 6.0")) << survey.output.substr(0, 2000);
  const auto mixed = run_cli(
      "scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 2.82 --preset survey --deq 7");
  EXPECT_TRUE(contains(mixed.output, "\"deq\": 7.0")) << mixed.output.substr(0, 2000);
  const auto unknown =
      run_cli("scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 2.82 --preset x");
  EXPECT_NE(unknown.code, 0);
  EXPECT_TRUE(contains(unknown.output, "survey,standard,fine,finer,paper")) << unknown.output;
  // The bounce-back rule: the paper's quadratic unless asked, a wrong name refused.
  EXPECT_TRUE(contains(r.output, "\"interpolation\": \"quadratic\"")) << r.output.substr(0, 2000);
  const auto linear = run_cli(
      "scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 2.82 --interpolation linear");
  ASSERT_EQ(linear.code, 0) << linear.output;
  EXPECT_TRUE(contains(linear.output, "\"interpolation\": \"linear\"")) << linear.output;
  EXPECT_NE(run_cli("scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 2.82 "
                    "--interpolation cubic")
                .code,
            0);
}

// Issue 37: Fig 16 with the fine preset and no --u-ref gets rr and the linear rule (Re / d_eq
// 83, above the low-viscosity rules' 40), a named --collision or --interpolation keeps its
// value, and below 40 the preset's MRT and quadratic rule stand.
TEST(Cli, SceneTwoDiskChoosesRrAndTheLinearRuleAboveCellReynolds40UnlessNamed) {
  const std::string fig16 = "scene two-disk --istar 1.37e-1 --re 1000 --theta0 60 --d2 2.82 ";
  const auto fine = run_cli(fig16 + "--preset fine --steps 25000 --settle-cap 1");
  ASSERT_EQ(fine.code, 0) << fine.output;
  EXPECT_TRUE(contains(fine.output, "\"collision\": \"rr\"")) << fine.output.substr(0, 3000);
  EXPECT_TRUE(contains(fine.output, "\"interpolation\": \"linear\""));
  const auto named = run_cli(fig16 + "--preset fine --collision mrt --interpolation quadratic");
  ASSERT_EQ(named.code, 0) << named.output;
  EXPECT_TRUE(contains(named.output, "\"collision\": \"mrt\""));
  EXPECT_TRUE(contains(named.output, "\"interpolation\": \"quadratic\""));
  const auto low =
      run_cli("scene two-disk --istar 1.37e-1 --re 400 --theta0 60 --d2 2.82 --preset fine");
  ASSERT_EQ(low.code, 0) << low.output;
  EXPECT_TRUE(contains(low.output, "\"collision\": \"mrt\""));
  EXPECT_TRUE(contains(low.output, "\"interpolation\": \"quadratic\""));
}

// Issue 16: `settler scene presets` costs each preset's job from the builder's own scene: its
// updates are its cells x steps, and its minutes the updates at the MLUPS and threads asked for.
TEST(Cli, ScenePresetsCostEachJobFromItsCellsStepsAndSpeed) {
  const auto r = run_cli("scene presets --mlups 100 --threads 4");
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream in(r.output);
  std::string line;
  std::getline(in, line);  // the header
  int rows = 0;
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream row(line);
    std::string name, store;
    double deq = 0, u_ref = 0, cells = 0, steps = 0, updates = 0, per_thread = 0, minutes = 0;
    row >> name >> deq >> u_ref >> store >> cells >> steps >> updates >> per_thread >> minutes;
    ASSERT_FALSE(row.fail()) << line;
    EXPECT_NEAR(updates, cells * steps, 0.006 * updates) << line;  // printed to 3 digits
    // 16-bit storage is costed at the measured speed-up the footer states.
    double speedup = 1;
    if (store == "half") {
      const auto at = r.output.find("(x ");
      ASSERT_NE(at, std::string::npos) << r.output;
      speedup = std::stod(r.output.substr(at + 3));
      EXPECT_GT(speedup, 1);
    }
    EXPECT_NEAR(per_thread, updates / (100e6 * speedup), 0.5 + 0.006 * per_thread) << line;
    EXPECT_NEAR(minutes, per_thread / 4 / 60, 0.05 + 0.006 * minutes) << line;
    EXPECT_TRUE(store == "float" || store == "half" || store == "double") << line;
    ++rows;
  }
  EXPECT_EQ(rows, 6) << r.output;  // survey, standard, fine, finer, paper, refined
}

TEST(Cli, RunTakesASceneFromTheBuilderToItsResults) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-cli-run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto made = run_cli(
      "scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 "
      "--steps 20 --trajectory-every 5 > " +
      (dir / "scene.json").string());
  ASSERT_EQ(made.code, 0) << made.output;
  const auto r = run_cli("run " + (dir / "scene.json").string() + " --out " +
                         (dir / "out").string() + " --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  // The builder runs until the labels settle: 20 steps never do, so the run goes to its cap
  // of 2.5 x 20, and says so.
  EXPECT_TRUE(contains(r.output, "done after 50 steps")) << r.output;
  ASSERT_TRUE(fs::exists(dir / "out" / "result.json"));
  {
    std::ifstream in(dir / "out" / "result.json");
    const auto result = nlohmann::json::parse(in);
    EXPECT_EQ(result["until_settled"]["ended_by"], "cap") << result["until_settled"].dump();
    EXPECT_EQ(result["steps_requested"], 20);
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "trajectory.h5"));
  // `classify` re-analyses the directory: JSON with the labels (too short here) and features.
  const auto c = run_cli("classify " + (dir / "out").string());
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_TRUE(contains(c.output, "\"pattern\": \"unclassified\"")) << c.output;
  EXPECT_TRUE(contains(c.output, "too short")) << c.output;
  EXPECT_TRUE(contains(c.output, "\"features\"")) << c.output;
  const auto nodir = run_cli("classify " + (dir / "no-such-run").string());
  EXPECT_EQ(nodir.code, 2);
  EXPECT_TRUE(contains(nodir.output, "no-such-run")) << nodir.output;
  {
    std::FILE* f = std::fopen((dir / "bad.json").c_str(), "w");
    std::fputs("{\"settler_scene\": 1, \"domain\": {}}", f);
    std::fclose(f);
  }
  const auto bad =
      run_cli("run " + (dir / "bad.json").string() + " --out " + (dir / "o2").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.output, "scene.domain")) << bad.output;
  const auto missing = run_cli("run " + (dir / "none.json").string() + " --out x");
  EXPECT_NE(missing.code, 0);
}

TEST(Cli, RunRefusesASceneTheValidationRefusesUnlessForced) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-cli-refuse";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto made =
      run_cli("scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 2.82 --deq 4 --steps 5 > " +
              (dir / "scene.json").string());
  ASSERT_EQ(made.code, 0) << made.output;
  // Hand-edited to tau = 0.5003: the builder would have refused it.
  const auto edit = std::system(
      ("sed -i 's/\"viscosity\": [0-9.e-]*/\"viscosity\": 1e-4/' " + (dir / "scene.json").string())
          .c_str());
  ASSERT_EQ(edit, 0);
  const auto r = run_cli("run " + (dir / "scene.json").string() + " --out " +
                         (dir / "out").string() + " --quiet --threads 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "tau")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "result.json"));
  const auto forced = run_cli("run " + (dir / "scene.json").string() + " --out " +
                              (dir / "out").string() + " --quiet --threads 1 --force");
  EXPECT_TRUE(contains(forced.output, "error (forced)")) << forced.output;
  EXPECT_TRUE(forced.code == 0 || forced.code == 3) << forced.output;  // done or diverged
}

// Issue 21: an SI box that rounding to cells moves is warned of, refused with --strict; a run of
// an SI scene writes the conversion into result.json, to read it back in SI.
TEST(Cli, AnSiSceneIsWarnedOfRoundingRefusedWithStrictAndReadableInSi) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-cli-si";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << R"({"settler_scene": 1,
    "units": {"system": "si", "dx": 0.001, "tau": 0.8},
    "fluid": {"viscosity": 1e-6, "density": 1000},
    "domain": {"size": [0.0105, 0.008, 0.008]}, "run": {"steps": 5}})";
  const std::string scene = (dir / "scene.json").string(), out = (dir / "out").string();
  const auto strict = run_cli("run " + scene + " --out " + out + " --quiet --threads 1 --strict");
  EXPECT_EQ(strict.code, 2) << strict.output;
  EXPECT_TRUE(contains(strict.output, "warning (--strict): domain.size[0]")) << strict.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "result.json"));
  const auto r = run_cli("run " + scene + " --out " + out + " --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: domain.size[0]")) << r.output;
  EXPECT_TRUE(contains(r.output, "10.50 cells")) << r.output;
  std::ifstream in(dir / "out" / "result.json");
  const auto result = nlohmann::json::parse(in);
  ASSERT_TRUE(result.contains("si_frame")) << result.dump();
  EXPECT_DOUBLE_EQ(result["si_frame"]["dx_m"].get<double>(), 0.001);
  EXPECT_GT(result["si_frame"]["dt_s"].get<double>(), 0);
  EXPECT_NEAR(result["si_frame"]["size_simulated_m"][0].get<double>(), 0.011, 1e-12);
  std::ifstream scene_in(dir / "out" / "scene.json");
  EXPECT_TRUE(nlohmann::json::parse(scene_in).contains("si_frame"));
}

TEST(Cli, SigtermCheckpointsAndStopsThenResumeFinishes) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-cli-sigterm";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(run_cli("scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --steps 100000 "
                    "--settle-cap 0 --trajectory-every 10 > " +
                    (dir / "scene.json").string())
                .code,
            0);
  const std::string scene = (dir / "scene.json").string(), out = (dir / "out").string();
  const char* argv[] = {SETTLER_BINARY, "run",       scene.c_str(), "--out", out.c_str(),
                        "--quiet",      "--threads", "1",           nullptr};
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, SETTLER_BINARY, nullptr, nullptr, const_cast<char**>(argv), environ),
            0);
  // Wait for the run to be under way (its scene.json is written before the first step).
  for (int i = 0; i < 200 && !fs::exists(dir / "out" / "scene.json"); ++i) usleep(50000);
  usleep(500000);
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  std::printf("stopped %.2f s after SIGTERM\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4);
  EXPECT_TRUE(fs::exists(dir / "out" / "checkpoint.h5"));
  std::FILE* f = std::fopen((dir / "out" / "result.json").c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
  std::fclose(f);
  EXPECT_TRUE(contains(text, "\"interrupted\"")) << text;
  // Resume and finish three steps later than where it stopped.
  const auto at = text.find("\"steps\": ");
  ASSERT_NE(at, std::string::npos) << text;
  const long stopped = std::stol(text.substr(at + 9));
  EXPECT_GT(stopped, 0);
  const auto r = run_cli("run " + scene + " --out " + out + " --resume --quiet --threads 1 " +
                         "--steps " + std::to_string(stopped + 3));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "done after " + std::to_string(stopped + 3) + " steps"))
      << r.output;
}

TEST(Cli, BenchPrintsJsonWithTheCeiling) {
  const auto r = run_cli("bench lattice --size 16 --repeat 1 --seconds 0.05 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"mlups\"", "\"bandwidth_gbs\"", "\"fraction_of_ceiling\"",
                          "\"bytes_per_cell_update\"", "\"memory_bytes_per_cell\""})
    EXPECT_TRUE(contains(r.output, key)) << key;
}

// Found by bench/soak.sh (4 of 8 jobs differed from an undisturbed run): at a checkpoint step
// the trajectory was written before that step's row was recorded, so a worker killed after the
// checkpoint and before the trajectory's next write resumed without that row. Killed with
// SIGKILL right after its checkpoint at step 60 (the next write would be at step 100), the
// resumed run's trajectory must equal a straight run's, row for row.
TEST(Cli, AWorkerKilledAfterACheckpointResumesToTheSameTrajectory) {
  const fs::path dir = fs::temp_directory_path() / "settler-test-cli-kill-after-checkpoint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = (dir / "scene.json").string();
  ASSERT_EQ(run_cli("scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --steps 200 "
                    "--settle-cap 0 --trajectory-every 1 --checkpoint-every 60 > " +
                    scene)
                .code,
            0);
  const std::string straight = (dir / "straight").string(), killed = (dir / "killed").string();
  ASSERT_EQ(run_cli("run " + scene + " --out " + straight + " --quiet --threads 1").code, 0);
  const char* argv[] = {SETTLER_BINARY, "run",       scene.c_str(), "--out", killed.c_str(),
                        "--quiet",      "--threads", "1",           nullptr};
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, SETTLER_BINARY, nullptr, nullptr, const_cast<char**>(argv), environ),
            0);
  for (int i = 0; i < 30000 && !fs::exists(dir / "killed" / "checkpoint.h5"); ++i) usleep(1000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(dir / "killed" / "result.json"));  // killed before its end
  const auto r = run_cli("run " + scene + " --out " + killed + " --resume --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto a = settler::io::Trajectory::read(dir / "straight" / "trajectory.h5");
  const auto b = settler::io::Trajectory::read(dir / "killed" / "trajectory.h5");
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(a.bodies()[k].size(), 200u);
    ASSERT_EQ(b.bodies()[k].size(), 200u) << "body " << k;
    for (std::size_t i = 0; i < 200; ++i) {
      ASSERT_EQ(a.bodies()[k][i].step, b.bodies()[k][i].step);
      EXPECT_EQ(a.bodies()[k][i].pose.position, b.bodies()[k][i].pose.position) << i;
    }
  }
}

TEST(Cli, TheVersionNamesTheSimdTargetAndTheSwitchLimitsIt) {
  const auto v = run_cli("--version");
  ASSERT_EQ(v.code, 0) << v.output;
  EXPECT_TRUE(contains(v.output, "SIMD target ")) << v.output;
  EXPECT_TRUE(contains(v.output, "SCALAR")) << v.output;  // the fallback is always built
  const auto scalar = run_cli("--version", "SETTLER_SIMD_TARGET=scalar");
  ASSERT_EQ(scalar.code, 0) << scalar.output;
  EXPECT_TRUE(contains(scalar.output, "SIMD target SCALAR (")) << scalar.output;
  const auto bad = run_cli("--version", "SETTLER_SIMD_TARGET=avx9000");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.output, "SETTLER_SIMD_TARGET: 'avx9000'")) << bad.output;
}

TEST(Cli, ARunWithTheWidestTargetDisabledGivesTheSameTrajectory) {
  // The best target here and the next one (AVX3 and AVX2 on this machine's CPUs): a coupled
  // two-disk run on each, the same trajectory to the bit and the target in result.json.
  const auto v = run_cli("--version");
  const auto at = v.output.find("runnable here: ");
  ASSERT_NE(at, std::string::npos) << v.output;
  std::vector<std::string> targets;
  std::string list = v.output.substr(at + 15, v.output.find(')', at) - at - 15);
  for (std::size_t p = 0; p <= list.size();) {
    const auto e = std::min(list.find(", ", p), list.size());
    targets.push_back(list.substr(p, e - p));
    p = e + 2;
  }
  // Bit for bit needs fused multiply-add on both (tests/lattice/test_dispatch.cpp).
  if (targets.size() < 2 || (targets[1] != "AVX2" && targets[1] != "AVX3"))
    GTEST_SKIP() << "fewer than two targets with FMA on this CPU: " << v.output;
  const fs::path dir = fs::temp_directory_path() / "settler-test-cli-targets";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(run_cli("scene two-disk --istar 2.86e-2 --re 30 --theta0 60 --d2 1.5 --deq 4 "
                    "--steps 120 --trajectory-every 10 --settle-cap 0 > " +
                    (dir / "scene.json").string())
                .code,
            0);
  std::vector<settler::io::Trajectory> runs;
  for (std::size_t k = 0; k < 2; ++k) {
    std::string name = targets[k];
    for (auto& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
    const fs::path out = dir / name;
    const auto r = run_cli(
        "run " + (dir / "scene.json").string() + " --out " + out.string() + " --quiet --threads 2",
        "SETTLER_SIMD_TARGET=" + name);
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(out / "result.json");
    EXPECT_EQ(nlohmann::json::parse(in)["code"]["simd_target"], targets[k]);
    runs.push_back(settler::io::Trajectory::read(out / "trajectory.h5"));
  }
  const auto& a = runs[0].bodies();
  const auto& b = runs[1].bodies();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t r = 0; r < a[i].size(); ++r) {
      EXPECT_EQ(a[i][r].pose.position, b[i][r].pose.position) << i << " row " << r;
      EXPECT_EQ(a[i][r].hydro.force, b[i][r].hydro.force) << i << " row " << r;
    }
  }
}

// Issue 38, 14: settler serve started on a damaged store, said ok, and answered every read with
// 500. It refuses to start now (exit 2) and says how to recover.
TEST(Cli, ServeRefusesADamagedStoreAndSaysHowToRecover) {
  const fs::path state = fs::temp_directory_path() / "settler-test-cli-damaged";
  fs::remove_all(state);
  const fs::path sweep = state.string() + ".json";
  std::ofstream(sweep) << R"({"settler_sweep": 1, "name": "damaged", "istar": [0.0286],
                              "re": [30, 70, 300], "fidelity": {"deq": 6}})";
  ASSERT_EQ(run_cli("submit " + sweep.string() + " --state " + state.string()).code, 0);
  {
    std::fstream f(state / "settler.db", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    for (int i = 0; i < 200; ++i) f.put(char((i * 73 + 11) & 0xff));
  }
  const auto r = run_cli("serve --state " + state.string() + " --port 0", "timeout 20");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "damaged")) << r.output;
  EXPECT_TRUE(contains(r.output, ".recover")) << r.output;
}

// Issue 38, 7: the memory guard on the CLI: settler submit exits 2 naming the memory, and
// settler serve --max-memory lowers what its --submit accepts.
TEST(Cli, SweepsThatWouldNotFitInMemoryAreRefusedAtSubmit) {
  const fs::path state = fs::temp_directory_path() / "settler-test-cli-memory";
  fs::remove_all(state);
  const fs::path huge = state.string() + "-huge.json", small = state.string() + "-small.json";
  std::ofstream(huge) << R"({"settler_sweep": 1, "name": "huge", "istar": [0.0286],
                             "re": [30], "fidelity": {"deq": 64}})";
  std::ofstream(small) << R"({"settler_sweep": 1, "name": "small", "istar": [0.0286],
                              "re": [30, 70], "fidelity": {"deq": 12}})";
  auto r = run_cli("submit " + huge.string() + " --state " + state.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "GB")) << r.output;
  // d_eq 12 in float: ~0.6 GB a job, two at once on two cores: more than 80 % of 1 GB.
  r = run_cli("serve --state " + state.string() + " --port 0 --cores 2 --max-memory 1 --submit " +
                  small.string(),
              "timeout 20");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "1.0 GB")) << r.output;
}
