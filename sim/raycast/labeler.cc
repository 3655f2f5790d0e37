#include "sim/raycast/labeler.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/check.h"

namespace semroad::sim {
namespace {

// Projects a world point and tests whether the camera sees it. A hit on the point's own
// instance within `own_tolerance_m` of it does not hide it (keypoints on a pole's axis lie
// inside the pole).
class Visibility {
 public:
  Visibility(const RayScene& scene,
             const PinholeRadtanCamera& camera,
             const SE3& T_world_cam,
             const LabelOptions& options)
      : scene_(scene),
        camera_(camera),
        T_world_cam_(T_world_cam),
        T_cam_world_(Inverse(T_world_cam)),
        options_(options) {}

  std::optional<KeypointLabel> Label(const Eigen::Vector3d& p_world,
                                     int index,
                                     int own_instance,
                                     double own_tolerance_m) const {
    const Eigen::Vector3d p_cam = T_cam_world_ * p_world;
    if (p_cam.norm() > options_.max_range_m) return std::nullopt;
    const std::optional<Eigen::Vector2d> pixel = camera_.Project(p_cam, nullptr, 0.1);
    if (!pixel || !camera_.InImage(*pixel)) return std::nullopt;
    KeypointLabel k;
    k.index = index;
    k.pixel = *pixel;
    k.depth_m = p_cam.z();
    const Eigen::Vector3d origin = T_world_cam_.translation();
    const double distance = p_cam.norm();
    const std::optional<RayScene::Hit> hit =
        scene_.Intersect(origin, (p_world - origin) / distance, distance - options_.epsilon_m);
    k.visible =
        !hit || (hit->instance_id == own_instance && distance - hit->distance_m < own_tolerance_m);
    return k;
  }

 private:
  const RayScene& scene_;
  const PinholeRadtanCamera& camera_;
  SE3 T_world_cam_, T_cam_world_;
  const LabelOptions& options_;
};

}  // namespace

std::string LabelOptions::Check() const {
  if (!(max_range_m > 1.0)) return "max_range_m: expected more than 1 m";
  if (!(epsilon_m > 0.0 && epsilon_m < 1.0)) return "epsilon_m: expected in (0, 1) m";
  if (!(own_tolerance_m >= 0.0)) return "own_tolerance_m: expected >= 0";
  if (threads < 1 || threads > 16) return "threads: expected 1 to 16";
  return "";
}

FrameLabels ComputeLabels(const World& world,
                          const RayScene& scene,
                          const std::vector<DynamicObject>& objects,
                          const PinholeRadtanCamera& camera,
                          const SE3& T_world_cam,
                          int64_t t_ns,
                          const LabelOptions& options,
                          cv::Mat* instances) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  FrameLabels labels;
  labels.t_ns = t_ns;
  labels.width = camera.width;
  labels.height = camera.height;
  cv::Mat distance;
  const cv::Mat ids =
      scene.InstanceImage(camera, T_world_cam, options.max_range_m, options.threads, &distance);
  if (instances) *instances = ids;

  // Visible pixels, boxes and nearest distance per instance id.
  struct Extent {
    int count = 0;
    std::array<int, 4> box = {1 << 30, 1 << 30, -1, -1};
    float nearest_m = std::numeric_limits<float>::infinity();
  };
  std::vector<Extent> extents(65536);
  for (int v = 0; v < ids.rows; ++v) {
    const uint16_t* row = ids.ptr<uint16_t>(v);
    const float* d = distance.ptr<float>(v);
    for (int u = 0; u < ids.cols; ++u) {
      if (row[u] == 0) continue;
      Extent& e = extents[row[u]];
      e.count += 1;
      e.box = {std::min(e.box[0], u), std::min(e.box[1], v), std::max(e.box[2], u),
               std::max(e.box[3], v)};
      e.nearest_m = std::min(e.nearest_m, d[u]);
    }
  }

  const Visibility visibility(scene, camera, T_world_cam, options);
  for (const Entity& e : world.entities) {
    const Extent& extent = extents.at(e.instance_id);
    if (extent.count == 0) continue;
    ObjectLabel o;
    o.instance_id = e.instance_id;
    o.semantic_class = e.semantic_class;
    o.subtype = e.subtype;
    o.visible_px = extent.count;
    o.box = extent.box;
    o.distance_m = extent.nearest_m;
    if (HasKeypoints(e.semantic_class)) {
      // Ground signs are paint on the road: only their own surface may be that close.
      const bool pole = IsPoleClass(e.semantic_class);
      const double tolerance = pole ? options.own_tolerance_m : 0.05;
      for (const Keypoint& k : e.keypoints) {
        if (auto label = visibility.Label(k.p_world, k.index, e.instance_id, tolerance))
          o.keypoints.push_back(*label);
      }
      labels.objects.push_back(std::move(o));
    } else if (e.semantic_class != SemanticClass::kRoad &&
               e.semantic_class != SemanticClass::kTerrain) {
      labels.others.push_back(std::move(o));
    }
  }
  for (const DynamicObject& d : objects) {
    const Extent& extent = extents.at(d.instance_id);
    if (extent.count == 0) continue;
    ObjectLabel o;
    o.instance_id = d.instance_id;
    o.semantic_class = SemanticClass::kParkedCar;  // a vehicle; "subtype" says it moves
    o.subtype = std::string("traffic_") + VehiclePrototypes().at(d.prototype).name;
    o.visible_px = extent.count;
    o.box = extent.box;
    o.distance_m = extent.nearest_m;
    labels.others.push_back(std::move(o));
  }

  const Eigen::Vector3d camera_world = T_world_cam.translation();
  for (const LaneMarking& m : world.lanes) {
    for (bool left : {true, false}) {
      const std::vector<Eigen::Vector3d>& contour = left ? m.left_contour : m.right_contour;
      LaneLabel lane;
      lane.instance_id = m.instance_id;
      lane.semantic_class = m.semantic_class;
      lane.yellow = m.yellow;
      lane.left = left;
      for (size_t i = 0; i < contour.size(); ++i) {
        if ((contour[i] - camera_world).squaredNorm() > options.max_range_m * options.max_range_m)
          continue;
        // A dashed line's contour runs through its gaps; only samples on paint are labelled.
        if (!m.dash_s_m.empty()) {
          const double s_i =
              m.s_begin_m + (m.s_end_m - m.s_begin_m) * i / std::max<size_t>(1, contour.size() - 1);
          const bool on_paint = std::any_of(m.dash_s_m.begin(), m.dash_s_m.end(),
                                            [&](const std::array<double, 2>& d) {
                                              return s_i >= d[0] - 1e-6 && s_i <= d[1] + 1e-6;
                                            });
          if (!on_paint) continue;
        }
        if (auto label = visibility.Label(contour[i], static_cast<int>(i), m.instance_id, 0.05))
          lane.samples.push_back(*label);
      }
      if (!lane.samples.empty()) labels.lanes.push_back(std::move(lane));
    }
    for (size_t d = 0; d < m.dash_corners.size(); ++d) {
      for (int c = 0; c < 4; ++c) {
        if (auto label = visibility.Label(m.dash_corners[d][c], c, m.instance_id, 0.05)) {
          labels.corners.push_back({m.instance_id, static_cast<int>(d), c, *label});
        }
      }
    }
  }
  return labels;
}

}  // namespace semroad::sim
