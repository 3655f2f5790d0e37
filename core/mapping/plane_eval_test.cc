// Plane errors on a flat straight road: two lines 3.5 m apart on z = 0, a camera 1.5 m above it
// looking down the road, a pole beside it.

#include "core/mapping/plane_eval.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/se3.h"

namespace semroad {
namespace {

struct FlatRoad {
  Dataset dataset;
  MappingResult result;
  WorldTruth truth;
  SE3 T_world_cam;

  FlatRoad() {
    // The camera looks along world x: its z is x, its x is -y, its y is -z.
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    dataset.camera_calibration.T_body_cam = MakeSE3(Eigen::Quaterniond(R), {0.0, 0.0, 1.5});
    GroundTruthState s;
    s.t_ns = 0;
    dataset.ground_truth.push_back(s);
    T_world_cam = dataset.camera_calibration.T_body_cam;
    KeyframeState k;
    k.q_world_cam = Eigen::Quaterniond(T_world_cam.linear());
    k.p_world_cam = T_world_cam.translation();
    result.keyframes.push_back(k);
    // z = 0 in the camera: n_c = R^T (0, 0, 1), d_c = (0, 0, 1) . t = 1.5.
    result.ground_planes.push_back(
        (Eigen::Vector4d() << R.transpose() * Eigen::Vector3d::UnitZ(), 1.5).finished());
    for (double y : {-1.75, 1.75}) {
      WorldTruth::Contour c;
      for (double x = 0.0; x <= 30.0; x += 0.5) c.points.emplace_back(x, y, 0.0);
      truth.contours.push_back(c);
    }
    // A street lamp at x = 10 whose arm reaches 0.3 m farther along x than its pole.
    for (const auto& [index, p] : std::vector<std::pair<int, Eigen::Vector3d>>{
             {0, {10.0, 4.0, 0.0}}, {1, {10.0, 4.0, 8.0}}, {2, {10.3, 4.0, 8.0}}}) {
      truth.keypoints.push_back({SemanticClass::kStreetLamp, index, 3, p});
    }
    // Its base, mapped 5 cm off, and the pole's plane x = 10 (normal (1, 0), offset -10).
    SemanticLandmark base;
    base.track_id = 5;
    base.semantic_class = SemanticClass::kStreetLamp;
    base.index = 0;
    base.anchor = 0;
    base.triangulated = true;
    const Eigen::Vector3d p_cam = Inverse(T_world_cam) * Eigen::Vector3d(10.05, 4.0, 0.0);
    base.point << p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z(), 1.0 / p_cam.z();
    result.landmarks.push_back(base);
    result.poles.push_back({5, Eigen::Vector2d(0.0, -10.0)});
  }
};

TEST(PlaneEvalTest, TrueGroundPlaneHasNoErrorAndATiltedOneItsTilt) {
  FlatRoad road;
  PlaneErrors e = EvaluatePlanes(road.dataset, road.result, road.truth);
  ASSERT_EQ(e.ground.keyframes, 1);
  // Flat true points fit their plane exactly: only rounding is left.
  EXPECT_NEAR(e.ground.normal_median_deg, 0.0, 1e-6);
  EXPECT_NEAR(e.ground.offset.median_m, 0.0, 1e-9);

  // The plane tilted by 1 degree about the camera's x axis (pitch), through the camera's foot.
  const Eigen::Matrix3d tilt = ExpSO3(Eigen::Vector3d(M_PI / 180.0, 0.0, 0.0));
  const Eigen::Vector3d n_c = tilt * road.result.ground_planes[0].head<3>();
  const Eigen::Vector3d foot_cam = road.result.ground_planes[0].head<3>() * -1.5;
  road.result.ground_planes[0] << n_c, -n_c.dot(foot_cam);
  e = EvaluatePlanes(road.dataset, road.result, road.truth);
  EXPECT_NEAR(e.ground.normal_median_deg, 1.0, 1e-6);
  // The true points in view (3 to 20 m ahead) have their centroid 11.5 m ahead: the tilted plane
  // passes it about tan(1 deg) x 11.5 m = 0.2 m off.
  EXPECT_GT(e.ground.offset.median_m, 0.15);
  EXPECT_LT(e.ground.offset.median_m, 0.25);
}

TEST(PlaneEvalTest, InitialPlanesAreJudgedPerSource) {
  FlatRoad road;
  // The adjusted plane is the true one; the initial one, from road corners, was tilted by 1 deg.
  const Eigen::Vector4d level = road.result.ground_planes[0];
  const Eigen::Vector3d n_c = ExpSO3(Eigen::Vector3d(M_PI / 180.0, 0.0, 0.0)) * level.head<3>();
  road.result.initial_ground_planes.planes = {
      (Eigen::Vector4d() << n_c, -n_c.dot(level.head<3>() * -1.5)).finished()};
  road.result.initial_ground_planes.sources = {GroundPlaneSource::kRoadCorners};
  const PlaneErrors e = EvaluatePlanes(road.dataset, road.result, road.truth);
  EXPECT_NEAR(e.ground.normal_median_deg, 0.0, 1e-6);
  ASSERT_EQ(e.initial_ground.size(), 3u);
  for (const auto& [source, g] : e.initial_ground) {
    EXPECT_EQ(g.keyframes, source == GroundPlaneSource::kRoadCorners ? 1 : 0)
        << GroundPlaneSourceName(source);
    if (source == GroundPlaneSource::kRoadCorners) {
      EXPECT_NEAR(g.normal_median_deg, 1.0, 1e-6);
    }
  }
}

TEST(PlaneEvalTest, PolePlaneIsJudgedByItsPolesKeypointsAndByTheirOwnPlane) {
  FlatRoad road;
  PlaneErrors e = EvaluatePlanes(road.dataset, road.result, road.truth);
  ASSERT_EQ(e.poles.to_keypoints.count, 1);
  // The arm's end lies 0.3 m off the plane x = 10; the base and top lie on it.
  EXPECT_NEAR(e.poles.to_keypoints.max_m, 0.3, 1e-12);
  // The lamp's keypoints fix their own plane y = 4, on which all three lie; an estimate y = 4.1
  // is 0.1 m from it over the whole lamp, and 0.1 m from each keypoint.
  EXPECT_NEAR(e.poles.true_off_plane.max_m, 0.0, 1e-12);
  road.result.poles[0].phi_e = Eigen::Vector2d(M_PI / 2.0, -4.1);
  e = EvaluatePlanes(road.dataset, road.result, road.truth);
  EXPECT_NEAR(e.poles.to_keypoints.max_m, 0.1, 1e-12);
  EXPECT_NEAR(e.poles.to_true_plane.max_m, 0.1, 1e-12);
  // Turned the other way round (normal (0, -1)), it is the same plane.
  road.result.poles[0].phi_e = Eigen::Vector2d(-M_PI / 2.0, 4.1);
  e = EvaluatePlanes(road.dataset, road.result, road.truth);
  EXPECT_NEAR(e.poles.to_true_plane.max_m, 0.1, 1e-12);
  ASSERT_EQ(e.poles_by_class.size(), 1u);
  EXPECT_EQ(e.poles_by_class[0].first, SemanticClass::kStreetLamp);
}

}  // namespace
}  // namespace semroad
