#include "core/perception/image_detector.h"

namespace semroad {

ImageDetector::ImageDetector(const CameraCalibration& calibration,
                             const LaneDetectorOptions& lanes,
                             const GroundSignDetectorOptions& ground_signs,
                             const PoleDetectorOptions& poles)
    : lanes_(calibration.camera, calibration.T_body_cam, lanes, calibration.inverse_response),
      ground_signs_(calibration.camera, calibration.T_body_cam, ground_signs),
      poles_(calibration.camera, calibration.T_body_cam, poles) {}

Result<FrameDetections> ImageDetector::Detect(int64_t t_ns, const cv::Mat& image_bgr) {
  const PinholeRadtanCamera& c = lanes_.camera();
  if (image_bgr.type() != CV_8UC3 || image_bgr.cols != c.width || image_bgr.rows != c.height) {
    return Error{"frame " + std::to_string(t_ns) + ": expected a " + std::to_string(c.width) + "x" +
                 std::to_string(c.height) + " colour image (the calibration's), got " +
                 std::to_string(image_bgr.cols) + "x" + std::to_string(image_bgr.rows)};
  }
  FrameDetections out;
  out.t_ns = t_ns;
  lanes_.Detect(image_bgr, &out);
  ground_signs_.Detect(image_bgr, &out);
  poles_.Detect(image_bgr, &out);
  return out;
}

}  // namespace semroad
