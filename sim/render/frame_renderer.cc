#include "sim/render/frame_renderer.h"

#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad::sim {

std::string RenderOptions::Check() const {
  if (std::string s = scene.Check(); !s.empty()) return s;
  if (supersampling < 1 || supersampling > 4) return "supersampling: expected 1 to 4";
  return effects.Check();
}

FrameRenderer::FrameRenderer(const World& world,
                             const PinholeRadtanCamera& camera,
                             const RenderOptions& options)
    : options_(options),
      sensor_(camera, options.effects),
      scene_(world, sensor_.render_camera().Scaled(options.supersampling), options.scene) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
}

cv::Mat FrameRenderer::RenderPinhole(const SE3& T_world_cam,
                                     const Appearance& appearance,
                                     const std::vector<DynamicObject>& objects) {
  cv::Mat radiance;
  scene_.Render(T_world_cam, appearance, objects, &radiance);
  if (options_.supersampling == 1) return radiance;
  // INTER_AREA at an integer factor: the plain mean of each block of samples.
  cv::Mat pixels;
  const PinholeRadtanCamera& pinhole = sensor_.render_camera();
  cv::resize(radiance, pixels, cv::Size(pinhole.width, pinhole.height), 0, 0, cv::INTER_AREA);
  return pixels;
}

cv::Mat FrameRenderer::Render(const std::vector<SE3>& T_world_cam_exposure,
                              const Appearance& appearance,
                              const std::vector<DynamicObject>& objects,
                              uint64_t noise_seed) {
  SEMROAD_CHECK(!T_world_cam_exposure.empty()) << "no camera pose";
  cv::Mat sum = RenderPinhole(T_world_cam_exposure.front(), appearance, objects);
  for (size_t i = 1; i < T_world_cam_exposure.size(); ++i)
    sum += RenderPinhole(T_world_cam_exposure[i], appearance, objects);
  if (T_world_cam_exposure.size() > 1) sum /= static_cast<double>(T_world_cam_exposure.size());
  return sensor_.Expose(sum, noise_seed);
}

}  // namespace semroad::sim
