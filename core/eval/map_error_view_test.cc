#include "core/eval/map_error_view.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

TEST(MapErrorViewTest, ColoursEachPointByItsError) {
  // A lane point 3 cm off and a landmark 30 cm off beside a drive along y = -3 m. At 4 px/m with
  // a 100 m margin the box is x in [-105, 115], y in [-103, 100] m: (0, 0) is pixel (420, 400),
  // (10, 0) is (460, 400), below the legend in the top left.
  MapErrors errors;
  errors.lane_points.push_back({Eigen::Vector2d(0.0, 0.0), 0.03});
  errors.landmark_points.push_back({Eigen::Vector2d(10.0, 0.0), 0.30});
  MapViewOptions options;
  options.margin_m = 100.0;
  const cv::Mat image = DrawMapErrors(errors, {{-5.0, -3.0}, {15.0, -3.0}}, options);
  ASSERT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.cols, 880);
  EXPECT_EQ(image.rows, 812);
  const cv::Vec3b lane = image.at<cv::Vec3b>(400, 420), landmark = image.at<cv::Vec3b>(400, 460);
  EXPECT_GT(lane[1], 150);  // green (BGR)
  EXPECT_LT(lane[2], 100);
  EXPECT_GT(landmark[2], 200);  // red
  EXPECT_LT(landmark[1], 60);
}

}  // namespace
}  // namespace semroad
