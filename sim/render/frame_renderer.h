#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/render/camera_sensor.h"
#include "sim/render/scene_renderer.h"

namespace semroad::sim {

/// Everything about how frames are made.
struct RenderOptions {
  SceneRenderOptions scene;
  CameraEffectOptions effects;
  std::string Check() const;
};

/// Camera frames of a world: the rasterizer through the ideal pinhole, then the lens and sensor
/// of the calibrated camera.
class FrameRenderer {
 public:
  FrameRenderer(const World& world,
                const PinholeRadtanCamera& camera,
                const RenderOptions& options);

  /// The 8-bit BGR frame. `T_world_cam_exposure` holds the camera's poses over the exposure
  /// (one pose without motion blur, else motion_blur_samples of them, averaged).
  cv::Mat Render(const std::vector<SE3>& T_world_cam_exposure,
                 const Appearance& appearance,
                 const std::vector<DynamicObject>& objects,
                 uint64_t noise_seed);

  SceneRenderer& scene() { return scene_; }
  const CameraSensor& sensor() const { return sensor_; }
  const RenderOptions& options() const { return options_; }

 private:
  RenderOptions options_;
  CameraSensor sensor_;
  SceneRenderer scene_;
};

}  // namespace semroad::sim
