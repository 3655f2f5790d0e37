#pragma once

// What a detector reports for one camera frame, in the paper's representation (Sec. II-C):
// boxes with indexed keypoints for pole objects and ground signs, contour samples with an
// instance id for lanes, and corner pairs for dashed lanes. Pixels are in the distorted image
// (PinholeRadtanCamera: (0, 0) is the centre of the top-left pixel). Keypoint indices mean what
// the world generator's sim/world/keypoints.h says per class.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/semantic_class.h"

namespace semroad {

struct KeypointDetection {
  int index = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;  // measurement sigma (Eq. 5)
};

/// A pole object (lamp, sign pole, traffic light) or ground sign.
struct ObjectDetection {
  SemanticClass semantic_class = SemanticClass::kStreetLamp;
  std::array<double, 4> box = {0, 0, 0, 0};  // u_min, v_min, u_max, v_max
  double score = 1.0;
  std::vector<KeypointDetection> keypoints;
  int track_id = -1;  // set by the tracker (core/tracking); -1 before tracking
};

/// Samples along one contour of a painted line (each line has a left and a right contour).
struct LaneDetection {
  int lane_id = 0;  // instance within the frame: samples of one contour share it
  SemanticClass semantic_class = SemanticClass::kLaneSolid;  // or kLaneDashed
  // Which edge of its painted line the contour is, as the camera sees it: the left edge has the
  // paint on its right in the image. It tells the two contours of one line apart in the map.
  bool left_edge = true;
  std::vector<Eigen::Vector2d> samples;
  double sigma_px = 0.5;  // measurement sigma of each sample (Eq. 6)
  int track_id = -1;      // set by the tracker
};

/// The two corners across one end of a dash, ordered left to right in the image, with their
/// DashCornerIndex (core/common/semantic_class.h): 0 then 1 for the end nearer the camera (seen
/// from outside the dash), 1 then 0 for the far end (seen from inside it).
struct LaneCornerPair {
  int lane_id = 0;  // the LaneDetection of the dashed line it lies on, -1 if none
  std::array<KeypointDetection, 2> corners;
  int track_id = -1;  // set by the tracker
  /// The end of the dash nearer the camera.
  bool NearEnd() const { return corners[0].index == 0; }
};

using BriskDescriptor = std::array<uint8_t, 64>;  // 512 bits

/// A conventional point feature: a GFTT corner with its BRISK descriptor (what a point map holds,
/// core/pointmap), detected over the whole frame.
struct PointFeatureDetection {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  BriskDescriptor descriptor{};
  double sigma_px = 1.0;  // GFTT's (Sec. II-F)
};

struct FrameDetections {
  int64_t t_ns = 0;
  std::vector<ObjectDetection> objects;
  std::vector<LaneDetection> lanes;
  std::vector<LaneCornerPair> corner_pairs;
  std::vector<PointFeatureDetection> points;  // from the point-feature detector only
};

}  // namespace semroad
