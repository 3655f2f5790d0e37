#pragma once

// The mapping's planes against the world (Sec. II-F's G and V_a are estimated, not stored in the
// map, so they are judged from the mapping result): each keyframe's ground plane against the
// true road it looks at, each pole's vertical plane against its pole's true keypoints.

#include "core/eval/map_eval.h"
#include "core/io/dataset.h"
#include "core/mapping/ground_initialization.h"
#include "core/mapping/mapping_pipeline.h"

namespace semroad {

struct GroundPlaneErrors {
  int keyframes = 0;
  double normal_median_deg = 0.0, normal_max_deg = 0.0;
  MapErrors::Stats offset;
};

struct PlaneErrors {
  // Per keyframe that sees enough of the road (true lane contours 3-20 m ahead, spread across):
  // the angle between its plane's normal and the normal of the plane fitted to those true points,
  // and the distance of their centroid from its plane.
  GroundPlaneErrors ground;
  // The same of the initial planes (ground_initialization.h), per source, in the adjusted
  // keyframes' cameras (a plane is held relative to its camera; RTK moves the poses by cm).
  std::vector<std::pair<GroundPlaneSource, GroundPlaneErrors>> initial_ground;
  // Per pole plane, of the pole it was fitted to (the instance most of its points lie nearest
  // to): its farthest true keypoint from the plane (`to_keypoints`); the largest distance
  // between the plane and the one the same fit (FitVerticalPlane) gives on those true keypoints,
  // over the keypoints (`to_true_plane`: the estimate's own error); and the farthest true
  // keypoint from that true plane (`true_off_plane`: how far the object itself is from planar,
  // a floor under `to_keypoints`; a sign's pole stands 8 cm behind its panel, a traffic light's
  // face hangs 15 cm before its arm).
  struct PoleErrors {
    MapErrors::Stats to_keypoints, to_true_plane, true_off_plane;
  };
  PoleErrors poles;
  std::vector<std::pair<SemanticClass, PoleErrors>> poles_by_class;
};

/// Judges the result's ground and pole planes; the dataset's ground truth gives the true camera
/// pose of each keyframe (keyframes without it are skipped).
PlaneErrors EvaluatePlanes(const Dataset& dataset,
                           const MappingResult& result,
                           const WorldTruth& truth);

}  // namespace semroad
