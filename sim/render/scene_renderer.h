#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "sim/render/appearance.h"
#include "sim/render/gl_context.h"
#include "sim/render/render_mesh.h"
#include "sim/trajectory/traffic.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// How the rasterizer draws.
struct SceneRenderOptions {
  int threads = 2;                 // llvmpipe rasterizer threads (fixed: byte-identical frames)
  int shadow_map_px = 2048;        // 0: no shadows
  double shadow_extent_m = 140.0;  // side of the shadowed square ahead of the camera
  double near_m = 0.25, far_m = 1500.0;
  double draw_distance_m = 450.0;  // chunks further away are not drawn (fog hides them)
  double chunk_size_m = 48.0;
  std::string Check() const;
};

/// Draws the world through an ideal pinhole camera (no distortion) into linear radiance, with
/// shadow mapping, sky, fog and night lights, on OSMesa. The world's meshes are uploaded once.
/// Not thread-safe: one renderer per thread, and every renderer of a process uses the same
/// thread count.
class SceneRenderer {
 public:
  /// Uploads the world and the traffic's VehiclePrototypes().
  SceneRenderer(const World& world,
                const PinholeRadtanCamera& pinhole,
                const SceneRenderOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  const PinholeRadtanCamera& camera() const { return camera_; }
  std::string Description() const { return context_.Description(); }

  /// Renders one frame seen from T_world_cam. `radiance` receives linear RGBA as CV_32FC4, top
  /// row first; `depth_m`, if given, the depth along the optical axis (CV_32F, +inf on sky).
  void Render(const SE3& T_world_cam,
              const Appearance& appearance,
              const std::vector<DynamicObject>& objects,
              cv::Mat* radiance,
              cv::Mat* depth_m = nullptr);

 private:
  struct GpuMesh;
  void Upload(const RenderChunk& chunk, GpuMesh* out);
  void DrawShadows(const SE3& T_world_cam,
                   const Appearance& appearance,
                   const std::vector<DynamicObject>& objects,
                   Eigen::Matrix4d* shadow_from_rel);
  bool Visible(const GpuMesh& mesh, const SE3& T_cam_world) const;
  /// Sets the uniforms of a colour pass program for one frame.
  void SetFrameUniforms(unsigned program,
                        const SE3& T_world_cam,
                        const Appearance& appearance,
                        bool shadows,
                        const Eigen::Matrix4d& shadow_from_rel);

  PinholeRadtanCamera camera_;
  SceneRenderOptions options_;
  GlContext context_;
  std::vector<GpuMesh> chunks_;
  std::vector<GpuMesh> prototypes_;
  std::vector<Eigen::Vector3d> lamps_world_;
  std::array<unsigned, kMaterialGroups> scene_programs_{};  // one per material group
  unsigned shadow_program_ = 0, sky_program_ = 0;
  unsigned framebuffer_ = 0, color_buffer_ = 0, depth_buffer_ = 0;
  unsigned shadow_framebuffer_ = 0, shadow_texture_ = 0;
  unsigned textures_ = 0, empty_vao_ = 0;
};

}  // namespace semroad::sim
