#include "core/perception/point_features.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad {

std::string PointFeatureOptions::Check() const {
  if (max_corners < 1) return "max_corners: expected >= 1";
  if (!(quality_level > 0.0 && quality_level < 1.0)) return "quality_level: expected in (0, 1)";
  if (!(min_distance_px >= 0.0)) return "min_distance_px: expected >= 0";
  if (block_size < 3 || block_size % 2 == 0) return "block_size: expected odd, >= 3";
  return "";
}

PointFeatures DetectPointFeatures(const cv::Mat& image, const PointFeatureOptions& options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  SEMROAD_CHECK(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3))
      << "expected an 8-bit grey or BGR image";
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  PointFeatures out;
  cv::Ptr<cv::GFTTDetector> gftt = cv::GFTTDetector::create(
      options.max_corners, options.quality_level, options.min_distance_px, options.block_size);
  gftt->detect(gray, out.keypoints);
  cv::Ptr<cv::BRISK> brisk = cv::BRISK::create();
  brisk->compute(gray, out.keypoints, out.descriptors);
  return out;
}

}  // namespace semroad
