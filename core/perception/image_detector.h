#pragma once

#include "core/io/dataset.h"
#include "core/perception/detector.h"
#include "core/perception/ground_sign_detector.h"
#include "core/perception/lane_detector.h"
#include "core/perception/pole_detector.h"

namespace semroad {

/// The detector from pixels alone, for any dataset with a camera calibration: lanes and dash
/// corners (LaneDetector), ground signs (GroundSignDetector), pole objects (PoleDetector). Lanes
/// found on a ground sign are the sign's paint, and dropped.
class ImageDetector : public Detector {
 public:
  explicit ImageDetector(const CameraCalibration& calibration,
                         const LaneDetectorOptions& lanes = {},
                         const GroundSignDetectorOptions& ground_signs = {},
                         const PoleDetectorOptions& poles = {});
  Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) override;

 private:
  LaneDetector lanes_;
  GroundSignDetector ground_signs_;
  PoleDetector poles_;
};

}  // namespace semroad
