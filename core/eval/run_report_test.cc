#include "core/eval/run_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/common/file_io.h"

namespace semroad {
namespace {

// Two drives of two tight frames, one judged against the world: the report shows its share of
// right associations, and the other a dash.
TEST(RunReportTest, ReportsTheShareOfRightAssociationsWhereJudged) {
  RunDriveEntry judged{"judged", {}, LocalizationErrors{}};
  for (int k = 0; k < 2; ++k) {
    LocalizedFrame f;
    f.t_ns = 100000000LL * k;
    f.state = LocalizerState::kTightTracking;
    judged.run.frames.push_back(f);
    judged.run.perception_s.push_back(0.01);
  }
  judged.run.drive_seconds = 0.1;
  judged.run.seconds = 0.05;
  judged.errors->associations.emplace();
  (*judged.errors->associations)[3] = {200, 199, 5};
  RunDriveEntry unjudged = judged;
  unjudged.drive = "unjudged";
  unjudged.errors->associations.reset();
  const std::string dir = ::testing::TempDir() + "/semroad_run_report_" + std::to_string(getpid());
  ASSERT_TRUE(WriteRunReport("test", RunMapEntry{"map", 1000, 10, 2, 100.0, {}, {}},
                             {judged, unjudged}, {}, {}, dir)
                  .ok());
  const std::string md = ReadFile(dir + "/report.md").value();
  const auto row = [&](const std::string& drive) {
    const size_t at = md.find("| " + drive + " |");
    return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
  };
  EXPECT_NE(row("judged").find("| 99.50 % |"), std::string::npos) << row("judged");
  EXPECT_NE(row("unjudged").find("| 0 | - |"), std::string::npos) << row("unjudged");
  const nlohmann::json results = nlohmann::json::parse(ReadFile(dir + "/results.json").value());
  EXPECT_EQ(results["drives"][0]["tight_associations"]["right"].get<int>(), 199);
  EXPECT_FALSE(results["drives"][1].contains("tight_associations"));
  std::filesystem::remove_all(dir);
}

// Table II: the semantic map's drive tracked throughout, a point map's drive searching after its
// first fix: the first shows its RMSE, the second fails, and the size ratio is the files'.
TEST(RunReportTest, TableTwoComparesSizesAndFailsADriveThatDoesNotTrack) {
  const auto drive = [](LocalizerState state) {
    RunDriveEntry d{"loc", {}, LocalizationErrors{}};
    d.run.first_fix_ns = 0;
    for (int k = 0; k < 10; ++k) {
      LocalizedFrame f;
      f.t_ns = 100000000LL * k;
      f.state = state;
      d.run.frames.push_back(f);
      d.run.perception_s.push_back(0.01);
    }
    d.errors->after_lock.rmse_m = state == LocalizerState::kTightTracking ? 0.05 : std::nan("");
    return d;
  };
  const RunDriveEntry tracked = drive(LocalizerState::kTightTracking);
  const RunDriveEntry searching = drive(LocalizerState::kLocalSearch);
  EXPECT_FALSE(LocalizationFailed(tracked));
  EXPECT_TRUE(LocalizationFailed(searching));
  const std::string dir = ::testing::TempDir() + "/semroad_table_ii_" + std::to_string(getpid());
  const RunMapRow points{RunMapRow::Kind::kConventional, 25, false, 5000, 400, {searching}};
  ASSERT_TRUE(WriteRunReport("test", RunMapEntry{"map", 1000, 10, 2, 100.0, {}, {}}, {tracked},
                             {points}, {}, dir)
                  .ok());
  const std::string md = ReadFile(dir + "/report.md").value();
  EXPECT_NE(md.find("| semantic (full) | 1.0 KB | 1.0 | 0.050 m |"), std::string::npos) << md;
  EXPECT_NE(md.find("| conventional, K = 25 (400 points) | 4.9 KB | 5.00 | failed (0 % tracked) |"),
            std::string::npos)
      << md;
  const nlohmann::json results = nlohmann::json::parse(ReadFile(dir + "/results.json").value());
  ASSERT_EQ(results["table_ii"].size(), 2u);
  EXPECT_DOUBLE_EQ(results["table_ii"][1]["size_ratio"].get<double>(), 5.0);
  EXPECT_TRUE(results["table_ii"][1]["drives"][0]["failed"].get<bool>());
  std::filesystem::remove_all(dir);
}

// A drive that leaves the mapped roads is judged on the frames on them: searching off the map is
// no failure, and a drive never on it is "off the map".
TEST(RunReportTest, OnlyFramesOnTheMappedRoadsCount) {
  RunDriveEntry d{"loc", {}, LocalizationErrors{}};
  d.run.first_fix_ns = 0;
  for (int k = 0; k < 10; ++k) {
    LocalizedFrame f;
    f.t_ns = 100000000LL * k;
    // Tight on the map for 6 frames, then 4 frames off it searching.
    f.state = k < 6 ? LocalizerState::kTightTracking : LocalizerState::kLocalSearch;
    d.run.frames.push_back(f);
    d.run.perception_s.push_back(0.01);
    d.errors->on_map.push_back(k < 6);
  }
  d.errors->after_lock.rmse_m = 3.0;  // GPS-inertial off the map
  d.errors->after_lock_on_map.rmse_m = 0.05;
  EXPECT_FALSE(LocalizationFailed(d));  // 100 % of the frames on the map; 60 % of them all
  d.errors->on_map.assign(10, 1);
  EXPECT_TRUE(LocalizationFailed(d));
  d.errors->on_map.assign(10, 0);
  EXPECT_FALSE(LocalizationFailed(d));
  const std::string dir = ::testing::TempDir() + "/semroad_off_map_" + std::to_string(getpid());
  const RunMapRow points{RunMapRow::Kind::kConventional, 25, false, 5000, 400, {d}};
  ASSERT_TRUE(
      WriteRunReport("test", RunMapEntry{"map", 1000, 10, 2, 100.0, {}, {}}, {d}, {points}, {}, dir)
          .ok());
  const std::string md = ReadFile(dir + "/report.md").value();
  EXPECT_NE(md.find("| semantic (full) | 1.0 KB | 1.0 | off the map |"), std::string::npos) << md;
  const nlohmann::json results = nlohmann::json::parse(ReadFile(dir + "/results.json").value());
  EXPECT_TRUE(results["table_ii"][0]["drives"][0]["tracking_share"].is_null());
  for (int k = 0; k < 10; ++k) d.errors->on_map[k] = k < 6;
  ASSERT_TRUE(
      WriteRunReport("test", RunMapEntry{"map", 1000, 10, 2, 100.0, {}, {}}, {d}, {points}, {}, dir)
          .ok());
  // Table II's RMSE is the one on the map, whatever the GPS-inertial pose did off it.
  EXPECT_NE(
      ReadFile(dir + "/report.md").value().find("| semantic (full) | 1.0 KB | 1.0 | 0.050 m |"),
      std::string::npos);
  std::filesystem::remove_all(dir);
}

// Wall times differ from run to run and machine to machine: they go to timing.json, and
// results.json of the same figures is byte-identical.
TEST(RunReportTest, ResultsDoNotDependOnWallTimes) {
  RunDriveEntry d{"loc", {}, LocalizationErrors{}};
  for (int k = 0; k < 3; ++k) {
    LocalizedFrame f;
    f.t_ns = 100000000LL * k;
    f.state = LocalizerState::kTightTracking;
    d.run.frames.push_back(f);
    d.run.perception_s.push_back(0.01);
  }
  d.run.drive_seconds = 0.2;
  const std::string dir = ::testing::TempDir() + "/semroad_timing_" + std::to_string(getpid());
  std::string results[2], timing[2];
  for (int run = 0; run < 2; ++run) {
    d.run.seconds = run == 0 ? 0.05 : 0.5;
    d.run.perception_s.assign(3, run == 0 ? 0.01 : 0.04);
    RunStages stages;
    stages.stages.push_back({"map", run == 0 ? 10.0 : 30.0, 100.0});
    ASSERT_TRUE(
        WriteRunReport("test", RunMapEntry{"map", 1000, 10, 2, 100.0, {}, {}}, {d}, {}, stages, dir)
            .ok());
    results[run] = ReadFile(dir + "/results.json").value();
    timing[run] = ReadFile(dir + "/timing.json").value();
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_NE(timing[0], timing[1]);
  EXPECT_NE(timing[0].find("latency_mean_ms"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semroad
