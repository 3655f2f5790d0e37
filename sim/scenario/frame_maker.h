#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/raycast/labeler.h"
#include "sim/raycast/ray_scene.h"
#include "sim/render/frame_renderer.h"
#include "sim/scenario/scenario.h"
#include "sim/trajectory/traffic.h"

namespace semroad::sim {

/// One rendered camera frame with its ground truth.
struct RenderedFrame {
  cv::Mat image;      // 8-bit BGR, the distorted camera image
  cv::Mat instances;  // CV_16U instance ids per pixel
  FrameLabels labels;
};

/// Makes the camera frames of a scenario's drives: the world uploaded to the rasterizer and the
/// ray caster once, then per drive its appearance and traffic, then per frame the image and its
/// labels. One per process (llvmpipe's thread count is process-wide).
class FrameMaker {
 public:
  FrameMaker(const Scenario& scenario, const World& world);

  /// Sets the drive whose frames come next: its appearance preset, time of day, paint wear, and
  /// its traffic (checked against the ego's trajectory at `frame_times_s`).
  void StartDrive(const DriveOptions& drive,
                  const Trajectory& trajectory,
                  const std::vector<double>& frame_times_s);
  /// The same drive under another appearance (for contact sheets).
  void SetAppearance(const Appearance& appearance) { appearance_ = appearance; }
  const Appearance& appearance() const { return appearance_; }

  /// The frame at time t of the current drive; `t_ns` stamps its labels, `frame_index` seeds
  /// its sensor noise.
  RenderedFrame Make(double t_s, int64_t t_ns, uint64_t frame_index);

  FrameRenderer& renderer() { return renderer_; }
  const RayScene& ray_scene() const { return ray_scene_; }
  /// The traffic of the current drive at time t.
  std::vector<DynamicObject> TrafficAt(double t_s) const;

 private:
  const Scenario& scenario_;
  const World& world_;
  FrameRenderer renderer_;
  RayScene ray_scene_;
  const DriveOptions* drive_ = nullptr;
  const Trajectory* trajectory_ = nullptr;
  std::unique_ptr<Traffic> traffic_;
  Appearance appearance_;
};

}  // namespace semroad::sim
