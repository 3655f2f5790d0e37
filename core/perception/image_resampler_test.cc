#include "core/perception/image_resampler.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace semroad {
namespace {

// A grid that looks at an image from every side: inside, across its edges (the half pixel
// beyond the first and last centres), at the detectors' "no pixel" (-1, -1), and far outside,
// here and there and in whole bands.
TEST(ImageResamplerTest, IsRemapWithAZeroBorderToTheBit) {
  cv::Mat image(40, 60, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::Mat map_x(50, 70, CV_32F), map_y(50, 70, CV_32F);
  cv::RNG rng(5);
  for (int v = 0; v < map_x.rows; ++v) {
    for (int u = 0; u < map_x.cols; ++u) {
      // Whole bands and the ends of rows see nothing, as a bird's-eye view's near rows.
      const int kind = v < 12 ? 0 : (v >= 40 && u > 35) ? 1 : rng.uniform(0, 5);
      map_x.at<float>(v, u) = kind == 0 ? -1.0f : kind == 1 ? -7.0f : rng.uniform(-0.5f, 59.5f);
      map_y.at<float>(v, u) = kind == 0 ? -1.0f : kind == 1 ? 80.0f : rng.uniform(-0.5f, 39.5f);
    }
  }
  cv::Mat expected;
  cv::remap(image, expected, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  const auto differing = [](const cv::Mat& a, const cv::Mat& b) {
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.type(), b.type());
    if (a.size() != b.size() || a.type() != b.type()) return -1;
    cv::Mat differs;
    cv::compare(a.reshape(1), b.reshape(1), differs, cv::CMP_NE);
    return cv::countNonZero(differs);
  };
  const ImageResampler resampler(map_x, map_y, image.size());
  EXPECT_EQ(differing(resampler.Apply(image), expected), 0);
  // A part of the grid, from the framed image.
  const cv::Rect part(13, 7, 21, 30);
  EXPECT_EQ(differing(resampler.Apply(ImageResampler::Frame(image), part), expected(part)), 0);
}

}  // namespace
}  // namespace semroad
