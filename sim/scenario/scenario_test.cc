#include "sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <tuple>

#include "tests/test_support.h"

namespace semroad::sim {
namespace {

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"town_loop", "hills", "season_cross", "heavy_traffic"}) {
    const Result<Scenario> s =
        LoadScenario(testing::SourcePath(std::string("scenarios/") + name + ".yaml"));
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->name, name);
    EXPECT_GE(s->drives.size(), 2u);
    EXPECT_EQ(s->rig.camera.width, 640);  // scaled for CI
    EXPECT_EQ(s->rig.camera.height, 400);
    bool mapping = false, localization = false;
    for (const DriveOptions& d : s->drives) {
      mapping |= d.role == DriveRole::kMapping;
      localization |= d.role == DriveRole::kLocalization;
    }
    EXPECT_TRUE(mapping && localization);
  }
}

// The learned detector is judged on the scenarios' worlds: it must never have trained on one.
TEST(Scenario, TrainingWorldsAreNoScenariosWorlds) {
  namespace fs = std::filesystem;
  std::set<uint64_t> scenario_seeds, training_seeds;
  int scenarios = 0, training = 0;
  for (const auto& [folder, seeds, count] :
       {std::tuple{"scenarios", &scenario_seeds, &scenarios},
        std::tuple{"models/training", &training_seeds, &training}}) {
    for (const auto& entry : fs::directory_iterator(testing::SourcePath(folder))) {
      const std::string path = entry.path().string();
      if (entry.path().extension() != ".yaml" || path.find(".bounds.") != std::string::npos)
        continue;
      const Result<Scenario> s = LoadScenario(path);
      ASSERT_TRUE(s.ok()) << s.error().message;
      seeds->insert(s->world.seed);
      ++*count;
    }
  }
  EXPECT_GE(scenarios, 10);
  EXPECT_GE(training, 4);
  for (uint64_t seed : training_seeds) EXPECT_EQ(scenario_seeds.count(seed), 0u) << seed;
}

// A small valid scenario; each error case below edits one line of it.
const char* kValid = R"(version: 1
name: tiny
world:
  seed: 3
  lanes: {per_direction: 2}
routes:
  - name: r
    road: loop
    laps: 1
drives:
  - name: d
    route: r
    role: mapping
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  SEMROAD_CHECK(at != std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& yaml) {
  const Result<Scenario> s = ParseScenario(yaml, "test.yaml");
  return s.ok() ? "(accepted)" : s.error().message;
}

TEST(Scenario, ValidTextParsesWithDefaults) {
  const Result<Scenario> s = ParseScenario(kValid, "test.yaml");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->world.seed, 3u);
  EXPECT_EQ(s->world.lanes_per_direction, 2);
  EXPECT_EQ(s->routes[0].laps, 1.0);
  EXPECT_NEAR(s->world.origin.latitude_deg, 30.274, 1e-12);  // Hangzhou by default
}

TEST(Scenario, ErrorsNameFileLineKeyAndExpectation) {
  EXPECT_EQ(ErrorOf(Replace(kValid, "  seed: 3", "  sead: 3")),
            "test.yaml:4: world.sead: unknown key");
  EXPECT_EQ(ErrorOf(Replace(kValid, "{per_direction: 2}", "{per_direction: two}")),
            "test.yaml:5: world.lanes.per_direction: expected an integer, got 'two'");
  EXPECT_EQ(ErrorOf(Replace(kValid, "{per_direction: 2}", "{per_direction: 5}")),
            "test.yaml:5: world.lanes.per_direction: expected an integer in [1, 4], got 5");
  EXPECT_EQ(ErrorOf(Replace(kValid, "    route: r", "    route: nowhere")),
            "test.yaml:12: drives[0].route: no route named 'nowhere'");
  EXPECT_EQ(ErrorOf(Replace(kValid, "    role: mapping", "    role: tourism")),
            "test.yaml:13: drives[0].role: expected one of mapping, localization, got 'tourism'");
  EXPECT_EQ(ErrorOf(Replace(kValid, "version: 1", "version: 2")),
            "test.yaml:1: version: expected 1 (the only scenario format so far)");
  EXPECT_EQ(ErrorOf(Replace(kValid, "    laps: 1\n", "")),
            "test.yaml:7: routes[0]: give exactly one of length_m and laps");
  EXPECT_EQ(ErrorOf(Replace(kValid, "  seed: 3", "  seed: -3")),
            "test.yaml:4: world.seed: expected a non-negative integer seed, got '-3'");
  EXPECT_EQ(ErrorOf(Replace(kValid, "name: tiny\n", "")), "test.yaml:1: name: is required");
  EXPECT_NE(ErrorOf(Replace(kValid, "  lanes: {per_direction: 2}", "  lanes: {per_direction: 2"))
                .find("test.yaml:"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(""), "test.yaml: empty file, expected a scenario");
  EXPECT_EQ(ErrorOf(Replace(kValid, "    role: mapping\n",
                            "    role: mapping\n    rtk_float: [{at_s: 10, duration_s: 20}, "
                            "{at_s: 25}]\n")),
            "test.yaml:14: drives[0].rtk_float[1].at_s: expected after the end of the episode "
            "before it");
  EXPECT_EQ(ErrorOf(Replace(kValid, "    role: mapping\n",
                            "    role: localization\n    rtk_float: [{at_s: 10}]\n")),
            "test.yaml:11: drives[0].rtk_float: float episodes need the rtk receiver");
  EXPECT_EQ(
      ErrorOf(Replace(kValid, "  - name: d\n", "  - name: r2\n") + "  - name: r2\n    route: r\n"),
      "test.yaml:14: drives[1].name: duplicate drive name 'r2'");
}

// season_cross drives town_loop's world with town_loop's rig and the seasons' routes.
TEST(Scenario, SectionsFromAnotherFileAreThatFilesSections) {
  const Result<Scenario> shared = LoadScenario(testing::SourcePath("scenarios/season_cross.yaml"));
  const Result<Scenario> town = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml"));
  ASSERT_TRUE(shared.ok() && town.ok()) << shared.error().message << town.error().message;
  EXPECT_EQ(shared->world.seed, town->world.seed);
  EXPECT_EQ(shared->world.loop_width_m, town->world.loop_width_m);
  EXPECT_EQ(shared->rig.camera.width, town->rig.camera.width);
  EXPECT_NE(shared->FindRoute("loop_second_visit"), nullptr);
  EXPECT_EQ(shared->shared_from.size(), 3u);
  // Errors name the including file and the key, and what is wrong with the other file.
  const std::string dir = testing::SourcePath("scenarios") + "/";
  const auto error = [&](const std::string& yaml) {
    const Result<Scenario> s = ParseScenario(yaml, dir + "inline.yaml");
    return s.ok() ? std::string("(accepted)") : s.error().message;
  };
  const std::string missing = error(Replace(
      kValid, "world:\n  seed: 3\n  lanes: {per_direction: 2}", "world: {from: nowhere.yaml}"));
  EXPECT_NE(missing.find("inline.yaml:3: world.from: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.yaml"), std::string::npos) << missing;
  const std::string chained =
      error(Replace(kValid, "world:\n  seed: 3\n  lanes: {per_direction: 2}",
                    "world: {from: season_cross.yaml}"));
  EXPECT_NE(chained.find("is itself from another file"), std::string::npos) << chained;
  const std::string none = error(Replace(kValid, "world:\n  seed: 3\n  lanes: {per_direction: 2}",
                                         "world: {from: season_cross.yaml, seed: 4}"));
  EXPECT_NE(none.find("world.seed: unknown key"), std::string::npos) << none;
}

TEST(Scenario, MissingFileIsNamed) {
  const Result<Scenario> s = LoadScenario("/nonexistent/x.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message.rfind("/nonexistent/x.yaml: cannot open", 0), 0u)
      << s.error().message;
}

}  // namespace
}  // namespace semroad::sim
