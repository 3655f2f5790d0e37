#include "sim/oracle/oracle_map.h"

#include "core/common/semantic_class.h"
#include "core/geometry/se3.h"

namespace semroad::sim {

OracleMap MakeOracleMap(const World& world, const Dataset& mapping_drive) {
  OracleMap out;
  out.map.origin = mapping_drive.origin;
  const SE3 T_imu_cam = Inverse(mapping_drive.imu_calibration.T_body_imu) *
                        mapping_drive.camera_calibration.T_body_cam;
  std::vector<SE3> cameras;
  for (const GroundTruthState& s : mapping_drive.ground_truth) {
    const SE3 T_world_cam = MakeSE3(s.q_world_imu, s.p_world_imu) * T_imu_cam;
    if (!cameras.empty() && (T_world_cam.translation() - cameras.back().translation()).norm() < 5.0)
      continue;
    cameras.push_back(T_world_cam);
    MapObserver o;
    o.t_ns = s.t_ns;
    o.p_world_cam = T_world_cam.translation();
    const Eigen::AngleAxisd aa(T_world_cam.linear());
    o.rotvec_world_cam = aa.angle() * aa.axis();
    o.p_world_fix = o.p_world_cam;
    out.map.observers.push_back(o);
  }
  const PinholeRadtanCamera& camera = mapping_drive.camera_calibration.camera;
  const auto seen_by = [&](const Eigen::Vector3d& p) {
    std::vector<int> observers;
    for (size_t o = 0; o < cameras.size(); ++o) {
      const Eigen::Vector3d p_cam = Inverse(cameras[o]) * p;
      const auto px = camera.Project(p_cam, nullptr, 1.0);
      if (px && p_cam.z() < 60.0 && camera.InImage(*px)) observers.push_back(static_cast<int>(o));
    }
    return observers;
  };
  int entity = 0;
  const auto add = [&](SemanticClass c, int index, const Eigen::Vector3d& p, TruthKey truth) {
    MapLandmark l;
    l.semantic_class = c;
    l.index = index;
    l.p_world = p;
    l.entity = entity;
    l.observers = seen_by(p);
    if (l.observers.empty()) return;
    out.map.landmarks.push_back(l);
    out.truth.push_back(truth);
  };
  for (const Entity& e : world.entities) {
    if (!IsMapClass(e.semantic_class) || e.keypoints.empty()) continue;
    for (const Keypoint& k : e.keypoints)
      add(e.semantic_class, k.index, k.p_world, {e.instance_id, k.index});
    ++entity;
  }
  for (const LaneMarking& m : world.lanes) {
    for (size_t d = 0; d < m.dash_corners.size(); ++d) {
      for (int end = 0; end < 2; ++end) {
        const int64_t code = 2 * (static_cast<int64_t>(m.instance_id) * 100000 + d) + end;
        for (int around = 2 * end; around < 2 * end + 2; ++around)
          add(SemanticClass::kLaneDashed, DashCornerIndex(around), m.dash_corners[d][around],
              {code, DashCornerIndex(around)});
        ++entity;
      }
    }
    for (const auto* contour : {&m.left_contour, &m.right_contour}) {
      if (contour->size() < 9) continue;
      MapSpline s;
      s.semantic_class = m.semantic_class;
      s.paint_left = contour == &m.right_contour;  // contours run along +s; left is +l
      // C_1 and C_M+2 continue the first and last steps (the curve's end directions).
      std::vector<Eigen::Vector3d> points;
      for (size_t i = 0; i < contour->size(); i += 8) points.push_back((*contour)[i]);
      s.control_points.push_back(2.0 * points[0] - points[1]);
      s.control_points.insert(s.control_points.end(), points.begin(), points.end());
      s.control_points.push_back(2.0 * points.back() - points[points.size() - 2]);
      s.observers = {0};
      out.map.splines.push_back(s);
    }
  }
  return out;
}

}  // namespace semroad::sim
