#pragma once

// Per-frame ground truth for perception by ray casting the world (sim/raycast/ray_scene.h); the
// label types and their file format are core/io/frame_labels.h.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/frame_labels.h"
#include "sim/raycast/ray_scene.h"

namespace semroad::sim {

struct LabelOptions {
  double max_range_m = 80.0;      // entities and samples further away are not labelled
  double epsilon_m = 0.03;        // occlusion rays stop this short of the point
  double own_tolerance_m = 0.30;  // a hit on the point's own object this close still sees it
  int threads = 2;                // for the instance image
  std::string Check() const;
};

/// Labels one frame: casts the instance image (returned in `instances` if given), then one ray
/// per keypoint, lane sample and dash corner. `objects` must be the traffic placed in `scene`.
FrameLabels ComputeLabels(const World& world,
                          const RayScene& scene,
                          const std::vector<DynamicObject>& objects,
                          const PinholeRadtanCamera& camera,
                          const SE3& T_world_cam,
                          int64_t t_ns,
                          const LabelOptions& options,
                          cv::Mat* instances = nullptr);

}  // namespace semroad::sim
