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
  // Each pixel is the mean of supersampling x supersampling rasterized samples: a camera's pixel
  // integrates the light over its area, so a thin line far away stays a faint line. Sampled
  // once per pixel, a line thinner than a pixel breaks into dashes (aliasing).
  int supersampling = 2;
  std::string Check() const;
};

/// Camera frames of a world: the rasterizer through the ideal pinhole (supersampled), then the
/// lens and sensor of the calibrated camera.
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

  /// The linear radiance (CV_32FC4) of one pose through the sensor's pinhole (render_camera()):
  /// drawn at `supersampling` times its resolution and averaged down.
  cv::Mat RenderPinhole(const SE3& T_world_cam,
                        const Appearance& appearance,
                        const std::vector<DynamicObject>& objects);

  const CameraSensor& sensor() const { return sensor_; }
  const RenderOptions& options() const { return options_; }

 private:
  RenderOptions options_;
  CameraSensor sensor_;
  SceneRenderer scene_;
};

}  // namespace semroad::sim
