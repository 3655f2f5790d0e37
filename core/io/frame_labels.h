#pragma once

// Per-frame ground truth for perception: what the camera sees of every semantic entity, by ray
// casting the world (sim/raycast/ray_scene.h). Written beside each frame as
// mav0/cam0/labels/<t_ns>.json, with the instance-id image as mav0/cam0/instances/<t_ns>.png
// (16-bit, 0 = sky or nothing). Pixel coordinates are those of the distorted camera image
// (PinholeRadtanCamera: (0, 0) is the centre of the top-left pixel). JSON layout:
//   {"format": "semroad-labels", "version": 1, "t_ns": ..., "appearance": "summer", "width": W,
//    "height": H,
//    "objects": [{"instance_id", "class", "subtype", "distance_m", "visible_px",
//                 "box": [u_min, v_min, u_max, v_max],          // of the visible pixels
//                 "keypoints": [{"index", "u", "v", "depth_m", "visible"}]}],
//    "lanes":   [{"instance_id", "class", "yellow", "side": "left"|"right",
//                 "samples": [[index, u, v, depth_m, visible], ...]}],  // index along +s, 0.5 m
//                 apart; on a dashed line only the samples on its dashes
//    "corners": [{"lane_id", "dash", "corner", "u", "v", "depth_m", "visible"}],
//    "others":  [{"instance_id", "class", "distance_m", "visible_px", "box"}]}
// `objects` are the pole objects and ground signs (keypoints indexed as in
// sim/world/keypoints.h); `others` are background objects and traffic, boxes only. Keypoints,
// samples and corners are listed when they project into the image in front of the camera within
// the label range; `visible` says whether the camera sees them (nothing in between).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/common/semantic_class.h"

namespace semroad {

struct KeypointLabel {
  int index = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double depth_m = 0.0;  // along the optical axis
  bool visible = false;
};

struct ObjectLabel {
  int instance_id = 0;
  SemanticClass semantic_class = SemanticClass::kRoad;
  std::string subtype;
  double distance_m = 0.0;  // from the camera to the nearest keypoint (or the box's surface)
  int visible_px = 0;
  std::array<int, 4> box = {0, 0, -1, -1};  // u_min, v_min, u_max, v_max (inclusive)
  std::vector<KeypointLabel> keypoints;
};

struct LaneLabel {
  int instance_id = 0;
  SemanticClass semantic_class = SemanticClass::kLaneSolid;
  bool yellow = false;
  bool left = true;                    // the left (+l) or right contour of the painted line
  std::vector<KeypointLabel> samples;  // index: the sample's index along the contour
};

struct CornerLabel {
  int lane_id = 0;
  int dash = 0;    // index into LaneMarking::dash_corners
  int corner = 0;  // 0 start-left, 1 start-right, 2 end-right, 3 end-left; see DashCornerIndex
  KeypointLabel point;
};

struct FrameLabels {
  int64_t t_ns = 0;
  std::string appearance;  // the appearance preset the frame was rendered in ("summer", ...)
  int width = 0, height = 0;
  std::vector<ObjectLabel> objects;
  std::vector<LaneLabel> lanes;
  std::vector<CornerLabel> corners;
  std::vector<ObjectLabel> others;
};

/// True for the classes labelled with keypoints (pole objects and ground signs).
bool HasKeypoints(SemanticClass c);

/// The visible samples of a lane contour within `max_depth_m`, split where something hides
/// them (or they leave the range) into runs of consecutive samples; shorter runs than
/// `min_samples` are dropped.
std::vector<std::vector<KeypointLabel>> VisibleRuns(
    const LaneLabel& lane,
    int min_samples,
    double max_depth_m = std::numeric_limits<double>::infinity());

/// Whether the camera looks along the contour's +s (its samples recede): then the +l contour is
/// the left edge in the image (LaneDetection::left_edge).
bool ContourRecedes(const LaneLabel& lane);

/// The JSON text above (compact, pixel coordinates to 1/1000 px).
std::string LabelsToJson(const FrameLabels& labels);
/// Reads it back; errors name `source` and the field.
Result<FrameLabels> ParseLabels(const std::string& text, const std::string& source);

}  // namespace semroad
