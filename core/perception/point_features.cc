#include "core/perception/point_features.h"

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad {

std::string PointFeatureOptions::Check() const {
  if (max_corners < 1) return "max_corners: expected >= 1";
  if (!(quality_level > 0.0 && quality_level < 1.0)) return "quality_level: expected in (0, 1)";
  if (!(min_distance_px >= 0.0)) return "min_distance_px: expected >= 0";
  if (block_size < 3 || block_size % 2 == 0) return "block_size: expected odd, >= 3";
  if (!(descriptor_size_px > 0.0)) return "descriptor_size_px: expected > 0";
  return "";
}

namespace {

cv::Ptr<cv::GFTTDetector> MakeGftt(const PointFeatureOptions& options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  return cv::GFTTDetector::create(options.max_corners, options.quality_level,
                                  options.min_distance_px, options.block_size);
}

PointFeatures DetectWith(const cv::Mat& image,
                         const PointFeatureOptions& options,
                         cv::GFTTDetector* gftt,
                         cv::Feature2D* brisk) {
  SEMROAD_CHECK(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3))
      << "expected an 8-bit grey or BGR image";
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  PointFeatures out;
  gftt->detect(gray, out.keypoints);
  for (cv::KeyPoint& k : out.keypoints) k.size = static_cast<float>(options.descriptor_size_px);
  brisk->compute(gray, out.keypoints, out.descriptors);
  return out;
}

}  // namespace

PointFeatures DetectPointFeatures(const cv::Mat& image, const PointFeatureOptions& options) {
  return DetectWith(image, options, MakeGftt(options).get(), cv::BRISK::create().get());
}

PointFeatureDetector::PointFeatureDetector(const PointFeatureOptions& options)
    : options_(options), gftt_(MakeGftt(options)), brisk_(cv::BRISK::create()) {}

Result<FrameDetections> PointFeatureDetector::Detect(int64_t t_ns, const cv::Mat& image_bgr) {
  if (image_bgr.empty()) return Error{"point features: an empty frame"};
  const PointFeatures features = DetectWith(image_bgr, options_, gftt_.get(), brisk_.get());
  FrameDetections out;
  out.t_ns = t_ns;
  for (size_t i = 0; i < features.keypoints.size(); ++i) {
    PointFeatureDetection p;
    p.pixel = {features.keypoints[i].pt.x, features.keypoints[i].pt.y};
    std::copy(features.descriptors.ptr<uint8_t>(static_cast<int>(i)),
              features.descriptors.ptr<uint8_t>(static_cast<int>(i)) + p.descriptor.size(),
              p.descriptor.begin());
    out.points.push_back(p);
  }
  return out;
}

int HammingDistance(const BriskDescriptor& a, const BriskDescriptor& b) {
  return cv::hal::normHamming(a.data(), b.data(), static_cast<int>(a.size()));
}

PointDescriber::PointDescriber(double size_px) : brisk_(cv::BRISK::create()), size_px_(size_px) {}

std::vector<std::optional<BriskDescriptor>> PointDescriber::Describe(
    const cv::Mat& gray, const std::vector<Eigen::Vector2d>& pixels) {
  SEMROAD_CHECK(gray.type() == CV_8U) << "expected an 8-bit grey image";
  std::vector<std::optional<BriskDescriptor>> out(pixels.size());
  if (pixels.empty()) return out;
  std::vector<cv::KeyPoint> keypoints;
  for (size_t i = 0; i < pixels.size(); ++i) {
    keypoints.emplace_back(static_cast<float>(pixels[i].x()), static_cast<float>(pixels[i].y()),
                           static_cast<float>(size_px_), -1.0f, 0.0f, 0, static_cast<int>(i));
  }
  cv::Mat descriptors;
  // The whole image: OpenCV 4.6's BRISK reads a region of interest as if it were continuous
  // (the same corner in two crops got descriptors 21 bits apart).
  brisk_->compute(gray.isContinuous() ? gray : gray.clone(), keypoints, descriptors);
  for (size_t r = 0; r < keypoints.size(); ++r) {
    BriskDescriptor d;
    std::copy(descriptors.ptr<uint8_t>(static_cast<int>(r)),
              descriptors.ptr<uint8_t>(static_cast<int>(r)) + d.size(), d.begin());
    out[keypoints[r].class_id] = d;
  }
  return out;
}

}  // namespace semroad
