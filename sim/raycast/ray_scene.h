#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "sim/trajectory/traffic.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// The world's meshes (every entity and painted line) and the traffic as an Embree 3 scene, for
/// exact visibility and instance labels. Static geometry is built once; SetDynamicObjects()
/// moves the traffic (instances of the vehicle prototypes) for a frame.
class RayScene {
 public:
  /// `threads`: Embree's build threads (fixed, so that the scene is the same on every machine).
  RayScene(const World& world, int threads);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Places the traffic of one frame (replaces the previous frame's).
  void SetDynamicObjects(const std::vector<DynamicObject>& objects);

  struct Hit {
    double distance_m = 0.0;
    int instance_id = 0;  // of the entity, painted line or vehicle hit
  };
  /// The first surface along the ray from `origin` in `direction` (unit) within max_distance_m.
  std::optional<Hit> Intersect(const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction,
                               double max_distance_m) const;
  /// True when something lies on the segment from `origin` to `target`, `epsilon_m` short of it.
  bool Occluded(const Eigen::Vector3d& origin,
                const Eigen::Vector3d& target,
                double epsilon_m) const;

  /// The instance id seen through every pixel of the (distorted) camera (CV_16U, 0 where the
  /// ray meets nothing within `max_distance_m`), and optionally the distance along each ray.
  /// Rows are split over `threads` threads.
  cv::Mat InstanceImage(const PinholeRadtanCamera& camera,
                        const SE3& T_world_cam,
                        double max_distance_m,
                        int threads,
                        cv::Mat* distance_m = nullptr) const;

 private:
  void* device_ = nullptr;  // RTCDevice
  /// The instance id of a hit: on the static world's instance, by its geometry; else the vehicle.
  int InstanceOf(unsigned top_geometry, unsigned geometry) const;

  void* scene_ = nullptr;          // RTCScene: the static world's instance and the vehicles
  void* static_scene_ = nullptr;   // RTCScene: every entity and painted line
  unsigned static_instance_ = 0;   // its geometry id in scene_
  std::vector<void*> prototypes_;  // RTCScene per vehicle prototype
  std::vector<unsigned> instance_geometries_;
  std::vector<int> instance_of_geometry_;          // static geometry id -> instance id
  std::vector<int> instance_of_dynamic_;           // instance geometry id -> vehicle instance id
  mutable std::vector<Eigen::Vector3f> rays_cam_;  // unit ray per pixel of the last camera
  mutable PinholeRadtanCamera rays_camera_;
};

}  // namespace semroad::sim
