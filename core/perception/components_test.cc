#include "core/perception/components.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace semroad {
namespace {

// Lines, blobs and single pixels on an empty field, touching the borders, from a fixed seed:
// what paint and colour masks look like, with components that meet only at corners.
cv::Mat Mask() {
  cv::Mat mask(300, 400, CV_8U, cv::Scalar(0));
  cv::RNG rng(11);
  for (int i = 0; i < 60; ++i) {
    const cv::Point a(rng.uniform(-20, 420), rng.uniform(-20, 320));
    const cv::Point b = a + cv::Point(rng.uniform(-60, 60), rng.uniform(-60, 60));
    cv::line(mask, a, b, cv::Scalar(255), rng.uniform(1, 4));
    cv::circle(mask, b, rng.uniform(1, 12), cv::Scalar(255), cv::FILLED);
    mask.at<uint8_t>(rng.uniform(0, 300), rng.uniform(0, 400)) = 255;
  }
  return mask;
}

// The labels, boxes and areas are OpenCV's own, exactly: the detectors were tuned on those.
TEST(LabelComponentsTest, GivesOpenCvsLabelsBoxesAndAreas) {
  const cv::Mat mask = Mask();
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  ASSERT_GT(n, 20);
  const Components components = LabelComponents(mask);
  ASSERT_EQ(components.count(), n);
  EXPECT_EQ(cv::countNonZero(components.labels != labels), 0);
  for (int k = 1; k < n; ++k) {
    EXPECT_EQ(components.boxes[k],
              cv::Rect(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                       stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT)))
        << "label " << k;
    EXPECT_EQ(components.areas[k], stats.at<int>(k, cv::CC_STAT_AREA)) << "label " << k;
  }
}

TEST(LabelComponentsTest, AnEmptyMaskHasTheBackgroundOnly) {
  const Components components = LabelComponents(cv::Mat(20, 30, CV_8U, cv::Scalar(0)));
  EXPECT_EQ(components.count(), 1);
}

}  // namespace
}  // namespace semroad
