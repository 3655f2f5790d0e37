#include "core/perception/image_detector.h"

#include <algorithm>

namespace semroad {
namespace {

// A ground sign's paint is not a lane's: an arrow's stem is a short stripe as narrow as a dash,
// and the lane detector takes it for one. Lanes whose samples lie mostly within a ground sign's
// box are dropped, with their corner pairs; lane ids are renumbered.
void DropLanesOnGroundSigns(FrameDetections* out) {
  const auto on_sign = [&](const Eigen::Vector2d& p) {
    return std::any_of(out->objects.begin(), out->objects.end(), [&](const ObjectDetection& o) {
      return IsGroundClass(o.semantic_class) && p.x() >= o.box[0] && p.x() <= o.box[2] &&
             p.y() >= o.box[1] && p.y() <= o.box[3];
    });
  };
  std::vector<int> new_id(out->lanes.size(), -1);
  std::vector<LaneDetection> kept;
  for (size_t i = 0; i < out->lanes.size(); ++i) {
    LaneDetection& lane = out->lanes[i];
    const auto inside = std::count_if(lane.samples.begin(), lane.samples.end(), on_sign);
    if (2 * inside >= static_cast<long>(lane.samples.size())) continue;
    new_id[i] = static_cast<int>(kept.size());
    lane.lane_id = new_id[i];
    kept.push_back(std::move(lane));
  }
  out->lanes = std::move(kept);
  std::vector<LaneCornerPair> pairs;
  for (LaneCornerPair& pair : out->corner_pairs) {
    if (pair.lane_id >= 0 && new_id[pair.lane_id] < 0) continue;
    if (pair.lane_id >= 0) pair.lane_id = new_id[pair.lane_id];
    pairs.push_back(pair);
  }
  out->corner_pairs = std::move(pairs);
}

}  // namespace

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
  DropLanesOnGroundSigns(&out);
  poles_.Detect(image_bgr, &out);
  return out;
}

}  // namespace semroad
