#include "sim/render/frame_renderer.h"

#include "core/common/check.h"

namespace semroad::sim {

std::string RenderOptions::Check() const {
  if (std::string s = scene.Check(); !s.empty()) return s;
  return effects.Check();
}

FrameRenderer::FrameRenderer(const World& world,
                             const PinholeRadtanCamera& camera,
                             const RenderOptions& options)
    : options_(options),
      sensor_(camera, options.effects),
      scene_(world, sensor_.render_camera(), options.scene) {}

cv::Mat FrameRenderer::Render(const std::vector<SE3>& T_world_cam_exposure,
                              const Appearance& appearance,
                              const std::vector<DynamicObject>& objects,
                              uint64_t noise_seed) {
  SEMROAD_CHECK(!T_world_cam_exposure.empty()) << "no camera pose";
  cv::Mat sum, radiance;
  scene_.Render(T_world_cam_exposure.front(), appearance, objects, &sum);
  for (size_t i = 1; i < T_world_cam_exposure.size(); ++i) {
    scene_.Render(T_world_cam_exposure[i], appearance, objects, &radiance);
    sum += radiance;
  }
  if (T_world_cam_exposure.size() > 1) sum /= static_cast<double>(T_world_cam_exposure.size());
  return sensor_.Expose(sum, noise_seed);
}

}  // namespace semroad::sim
