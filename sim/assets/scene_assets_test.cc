#include "sim/assets/scene_assets.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "sim/assets/textures.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// scenes/ is made by `semroad scenes --out scenes`; if this fails, rerun that and commit.
TEST(SceneAssets, CommittedScenesMatchWhatTheCodeDraws) {
  const std::string dir = ::testing::TempDir() + "/scenes";
  ASSERT_TRUE(WriteSceneAssets(dir).ok());
  for (const std::string& name : TextureNames()) {
    const std::string file = "/textures/" + name + ".png";
    const cv::Mat committed =
        cv::imread(testing::SourcePath("scenes") + file, cv::IMREAD_UNCHANGED);
    const cv::Mat drawn = cv::imread(dir + file, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(committed.empty()) << "scenes" << file << " is missing";
    ASSERT_EQ(committed.size(), drawn.size()) << file;
    EXPECT_EQ(cv::norm(committed, drawn, cv::NORM_INF), 0.0) << file << " differs from the code";
  }
  EXPECT_EQ(Slurp(testing::SourcePath("scenes/catalog.glb")), Slurp(dir + "/catalog.glb"));
}

TEST(Textures, SignFacesCarryTheirColours) {
  // Centre pixels: white disc of the speed limit, yellow of the warning sign, red of the stop
  // sign, blue of the guide sign (BGR).
  const auto at = [](const std::string& name, int x, int y) {
    return MakeTexture(name).at<cv::Vec3b>(y, x);
  };
  EXPECT_GT(at("sign_circle", 128, 40)[0], 200);
  EXPECT_LT(at("sign_triangle", 80, 220)[0], 60);
  EXPECT_GT(at("sign_triangle", 80, 220)[2], 200);
  EXPECT_GT(at("sign_octagon", 30, 128)[2], 150);
  EXPECT_LT(at("sign_octagon", 30, 128)[0], 60);
  EXPECT_GT(at("sign_rectangle", 40, 128)[0], 120);
  EXPECT_THROW(MakeTexture("sign_hexagon"), CheckError);
}

}  // namespace
}  // namespace semroad::sim
