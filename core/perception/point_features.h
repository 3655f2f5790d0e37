#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/perception/detection.h"
#include "core/perception/detector.h"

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
  // The neighbourhood BRISK describes. GFTT reports its corners at the block size (3 px), where
  // BRISK's pattern sees noise: a corner followed one frame on (town_loop, 640x400) came out
  // 196 bits of 512 from itself, as far as from others (230); over 20 px, 42 against 208.
  double descriptor_size_px = 20.0;
  std::string Check() const;
};

struct PointFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_8U, one 64-byte BRISK row per keypoint
};

/// GFTT corners of an 8-bit grey or BGR image, described with BRISK. Corners BRISK cannot
/// describe (too near the border) are dropped. Deterministic for the same image.
PointFeatures DetectPointFeatures(const cv::Mat& image, const PointFeatureOptions& options = {});

int HammingDistance(const BriskDescriptor& a, const BriskDescriptor& b);

/// BRISK descriptors of corners found elsewhere (the tracker's), sampled over `size_px`: for
/// telling the same corner seen twice apart from another (re-identification, Sec. II-G). Holds
/// BRISK's sampling pattern, which takes time to build.
class PointDescriber {
 public:
  explicit PointDescriber(double size_px = PointFeatureOptions{}.descriptor_size_px);
  /// One descriptor per pixel of an 8-bit grey image; empty where BRISK cannot describe the
  /// corner (too near the border).
  std::vector<std::optional<BriskDescriptor>> Describe(const cv::Mat& gray,
                                                       const std::vector<Eigen::Vector2d>& pixels);

 private:
  cv::Ptr<cv::Feature2D> brisk_;
  double size_px_;
};

/// The conventional front end as a Detector: every frame's GFTT corners with their BRISK
/// descriptors (FrameDetections::points), nothing semantic. What localization on a point map
/// detects.
class PointFeatureDetector : public Detector {
 public:
  explicit PointFeatureDetector(const PointFeatureOptions& options = {});
  Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) override;

 private:
  PointFeatureOptions options_;
  // Built once: BRISK's sampling pattern takes longer to build than a frame to describe.
  cv::Ptr<cv::GFTTDetector> gftt_;
  cv::Ptr<cv::Feature2D> brisk_;
};

}  // namespace semroad
