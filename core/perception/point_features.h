#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semroad {

/// The conventional point features the paper compares against and uses inside objects (Sec.
/// II-C): Shi-Tomasi (GFTT) corners with binary descriptors. The paper uses FREAK, which lives
/// in opencv_contrib's xfeatures2d; Debian's OpenCV has no contrib, so the descriptor is BRISK
/// (features2d), the same family of binary sampling-pattern descriptors and the one maplab uses.
struct PointFeatureOptions {
  int max_corners = 500;         // per keyframe (Sec. II-C)
  double quality_level = 0.001;  // of the strongest corner's response (rendered frames are smooth)
  double min_distance_px = 8.0;  // at 640x400; scale with the image
  int block_size = 3;
  std::string Check() const;
};

struct PointFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_8U, one 64-byte BRISK row per keypoint
};

/// GFTT corners of an 8-bit grey or BGR image, described with BRISK. Corners BRISK cannot
/// describe (too near the border) are dropped. Deterministic for the same image.
PointFeatures DetectPointFeatures(const cv::Mat& image, const PointFeatureOptions& options = {});

}  // namespace semroad
