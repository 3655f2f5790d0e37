#include "core/eval/bounds.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/common/file_io.h"
#include "tests/test_support.h"

namespace semroad {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path =
      ::testing::TempDir() + "/semroad_bounds_" + std::to_string(getpid()) + "_" + name;
  EXPECT_TRUE(WriteFileAtomic(path, text).ok());
  return path;
}

TEST(BoundsTest, EachFigureIsJudgedAgainstItsBoundAndAMissingOneFails) {
  const nlohmann::json results = nlohmann::json::parse(R"({
    "map": {"kb_per_km": 9.5},
    "localization": {"loc_summer": {"rmse_after_lock_m": 0.049, "failed": false}},
    "table_ii": [{"size_ratio": 1.0}, {"size_ratio": 14.2}]})");
  const auto bounds = ReadBounds(TempFile("ok.yaml",
                                          "map.kb_per_km: {max: 12}\n"
                                          "localization.loc_summer.rmse_after_lock_m: {max: 0.04}\n"
                                          "localization.loc_summer.failed: {max: 0}\n"
                                          "table_ii.1.size_ratio: {min: 5, max: 100}\n"
                                          "localization.loc_winter.rmse_after_lock_m: {max: 1}\n"));
  ASSERT_TRUE(bounds.ok()) << bounds.error().message;
  const std::vector<BoundCheck> checks = CheckBounds(results, bounds.value());
  ASSERT_EQ(checks.size(), 5u);
  EXPECT_TRUE(checks[0].passed);
  EXPECT_FALSE(checks[1].passed);  // 0.049 > 0.04
  EXPECT_EQ(checks[1].message,
            "localization.loc_summer.rmse_after_lock_m = 0.049, expected <= 0.04");
  EXPECT_TRUE(checks[2].passed);  // false is 0
  EXPECT_TRUE(checks[3].passed);
  EXPECT_FALSE(checks[4].passed);  // no such drive
  EXPECT_NE(checks[4].message.find("not a number in results.json"), std::string::npos);
  const std::string xml = JunitXml("town_loop", checks);
  EXPECT_NE(xml.find("<testsuite name=\"town_loop\" tests=\"5\" failures=\"2\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase classname=\"town_loop\" name=\"map.kb_per_km\"/>"),
            std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"localization.loc_summer.rmse_after_lock_m = 0.049, "
                     "expected &lt;= 0.04\"/>"),
            std::string::npos)
      << xml;
}

TEST(BoundsTest, AMalformedBoundsFileIsRefusedWithItsLine) {
  const auto error = [](const std::string& text) {
    const auto b = ReadBounds(TempFile("bad.yaml", text));
    return b.ok() ? std::string("(accepted)") : b.error().message;
  };
  EXPECT_NE(error("a: {max: 1}\nb: {most: 2}\n").find("bad.yaml:2: b: unknown key 'most'"),
            std::string::npos);
  EXPECT_NE(error("a: {max: low}\n").find("bad.yaml:1: a: max: expected a number"),
            std::string::npos);
  EXPECT_NE(error("a: {min: 2, max: 1}\n").find("min above max"), std::string::npos);
  EXPECT_NE(error("a: 3\n").find("expected {min: X}, {max: X} or both"), std::string::npos);
  EXPECT_NE(error("- a\n").find("expected a mapping of figures to bounds"), std::string::npos);
  EXPECT_NE(ReadBounds("/nonexistent/b.yaml").error().message.find("/nonexistent/b.yaml"),
            std::string::npos);
}

// Every scenario's shipped bounds read back, each beside the scenario it bounds: a typo in one
// would otherwise surface only in a run of that scenario, an hour later for long_route.
TEST(BoundsTest, EveryShippedBoundsFileReadsBack) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SourcePath("scenarios"))) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = ".bounds.yaml";
    if (name.size() <= suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    ++files;
    const auto bounds = ReadBounds(entry.path().string());
    ASSERT_TRUE(bounds.ok()) << bounds.error().message;
    EXPECT_FALSE(bounds->empty()) << name;
    const std::string scenario = name.substr(0, name.size() - suffix.size()) + ".yaml";
    EXPECT_TRUE(std::filesystem::exists(entry.path().parent_path() / scenario)) << name;
  }
  EXPECT_GE(files, 6);
}

}  // namespace
}  // namespace semroad
