#include "core/perception/point_features.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace semroad {
namespace {

// Blobs of random grey on a dark field, drawn from a fixed seed.
cv::Mat Texture() {
  cv::Mat image(400, 640, CV_8U, cv::Scalar(30));
  cv::RNG rng(7);
  for (int i = 0; i < 300; ++i) {
    cv::circle(image, cv::Point(rng.uniform(0, 640), rng.uniform(0, 400)), rng.uniform(3, 15),
               cv::Scalar(rng.uniform(60, 250)), cv::FILLED);
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

TEST(PointDescriberTest, TheSameCornerMovedIsNearerToItselfThanToOthers) {
  const cv::Mat image = Texture();
  cv::Mat moved;
  const double du = 3.25, dv = -1.5;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, du, 0, 1, dv);
  cv::warpAffine(image, moved, shift, image.size());
  const PointFeatures features = DetectPointFeatures(image);
  std::vector<Eigen::Vector2d> here, there;
  for (const cv::KeyPoint& k : features.keypoints) {
    here.emplace_back(k.pt.x, k.pt.y);
    there.emplace_back(k.pt.x + du, k.pt.y + dv);
  }
  ASSERT_GT(here.size(), 100u);
  PointDescriber describer;
  const auto a = describer.Describe(image, here);
  const auto b = describer.Describe(moved, there);
  std::vector<int> same, other;
  for (size_t i = 0; i < here.size(); ++i) {
    const size_t j = (i + 1) % here.size();
    if (!a[i] || !b[i] || !b[j]) continue;
    same.push_back(HammingDistance(*a[i], *b[i]));
    other.push_back(HammingDistance(*a[i], *b[j]));
  }
  ASSERT_GT(same.size(), 50u);
  std::sort(same.begin(), same.end());
  std::sort(other.begin(), other.end());
  // A sub-pixel shift leaves a corner well within the re-identification's 60 bits of 512;
  // another corner is about as far as chance (256).
  EXPECT_LT(same[same.size() / 2], 40);
  EXPECT_GT(other[other.size() / 10], 100);

  // A corner's descriptor does not depend on which others are described with it.
  const auto alone = describer.Describe(image, {here[5]});
  ASSERT_TRUE(alone[0] && a[5]);
  EXPECT_EQ(HammingDistance(*alone[0], *a[5]), 0);
  // Too near the border to describe: empty, and the others keep their place.
  const auto with_edge = describer.Describe(image, {{1.0, 1.0}, here[5]});
  EXPECT_FALSE(with_edge[0]);
  ASSERT_TRUE(with_edge[1]);
  EXPECT_EQ(HammingDistance(*with_edge[1], *a[5]), 0);
}

}  // namespace
}  // namespace semroad
