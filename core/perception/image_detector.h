#pragma once

#include "core/io/dataset.h"
#include "core/perception/detector.h"
#include "core/perception/lane_detector.h"

namespace semroad {

/// The detector from pixels alone, for any dataset with a camera calibration. So far it finds
/// lanes and dash corners (LaneDetector); pole objects and ground signs are not detected yet.
class ImageDetector : public Detector {
 public:
  explicit ImageDetector(const CameraCalibration& calibration,
                         const LaneDetectorOptions& lanes = {});
  Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) override;

 private:
  LaneDetector lanes_;
};

}  // namespace semroad
