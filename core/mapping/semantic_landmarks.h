#pragma once

// The semantic point landmarks of the map (Sec. II-F): every indexed keypoint of a tracked pole
// object or ground sign, and every dash corner, seen in several keyframes. They are triangulated
// from the GNSS-inertial keyframe poses, held in inverse depth, and adjusted jointly with the
// poses, the ground plane of each keyframe and the vertical plane of each pole.

#include <ceres/problem.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/common/semantic_class.h"
#include "core/estimation/gnss_inertial.h"
#include "core/geometry/pinhole_camera.h"
#include "core/mapping/lane_landmarks.h"
#include "core/perception/detection.h"
#include "core/perception/point_features.h"
#include "core/tracking/frame_tracker.h"

namespace semroad {

struct KeypointObservation {
  int keyframe = 0;  // index into the keyframe states
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;
};

/// One keypoint of one tracked entity over the keyframes that saw it.
struct SemanticLandmark {
  int track_id = 0;  // the tracker's id of the object or dash end
  // Keypoint index (sim/world/keypoints.h), DashCornerIndex (core/common/semantic_class.h),
  // or kClassicalPointIndex.
  int index = 0;
  // Classical points: the tracker's corner id, and the corner's BRISK descriptor in each
  // keyframe that could describe it (for merging by descriptor votes, Sec. II-G).
  int corner_id = -1;
  std::vector<BriskDescriptor> descriptors;
  SemanticClass semantic_class = SemanticClass::kRoad;  // kLaneDashed for dash corners
  // Dash corners: seen as the end of its dash farther from the camera (LaneCornerPair::NearEnd
  // false). A drive that keeps its direction sees each end as one or the other throughout, which
  // tells the two ends of one dash apart (their corners share the indices).
  bool far_end = false;
  std::vector<KeypointObservation> observations;
  // Inverse-depth state (core/estimation/factors/point_factors.h): (x, y, rho) in the anchor
  // keyframe's camera, the bearing (x, y, 1) at depth 1 / rho.
  int anchor = -1;
  Eigen::Vector3d point = Eigen::Vector3d::UnitZ();
  bool triangulated = false;
  // The world position's covariance when triangulated (poses held, the detections' sigmas).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();

  Eigen::Vector3d PointInWorld(const std::vector<KeyframeState>& keyframes) const;
  bool OnGround() const;  // ground signs and dash corners: the coplanar prior takes G
  bool Classical() const { return index == kClassicalPointIndex; }
};

/// Gathers the landmarks of tracked keyframes (`keyframes[k]` is keyframe k's detections with
/// track ids): object keypoints by (track, index), dash corners by (track, corner index).
std::vector<SemanticLandmark> CollectLandmarks(const std::vector<FrameDetections>& keyframes);

/// A GFTT corner a keyframe saw inside the box of a tracked pole object.
struct ObjectCorner {
  int corner_id = 0;  // the tracker's
  int object_track = 0;
  SemanticClass semantic_class = SemanticClass::kStreetLamp;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  std::optional<BriskDescriptor> descriptor;
};

/// The tracked corners of a frame inside the boxes of its tracked pole objects (the smallest box
/// when several hold one), described by `describer` on the frame's grey image.
std::vector<ObjectCorner> CornersInObjects(const TrackedFrame& frame,
                                           const cv::Mat& gray,
                                           PointDescriber* describer);

/// The classical landmarks (Sec. II-C): one per tracked corner seen in keyframes, owned by the
/// object whose box held it most often, with the observations in that object's box (GFTT
/// sigma 1 px, Sec. II-F).
std::vector<SemanticLandmark> CollectClassicalLandmarks(
    const std::vector<std::vector<ObjectCorner>>& keyframes, double sigma_px = 1.0);

/// Initialization (Sec. II-F): each pole's vertical plane fitted to its deep points as a line in
/// XOY, and the classical points of its box that are not on the object dropped: farther than
/// `max_plane_distance_m` from the plane, or than `max_outside_m` from the object its deep points
/// draw (the skeleton from base to top to head or panel centre, the panel's or signal face's
/// outline): the background seen through the box. Points of objects with fewer than two
/// triangulated deep points are dropped too, and untriangulated ones. Returns how many.
int DropClassicalOffObjects(const std::vector<KeyframeState>& keyframes,
                            double max_plane_distance_m,
                            double max_outside_m,
                            std::vector<SemanticLandmark>* landmarks);

struct TriangulationOptions {
  int min_observations = 2;
  // Paint (ground signs, dash corners) needs more keyframes: a detector's false paint (a
  // crosswalk stripe's corner, a junction's markings taken for an arrow) is often tracked over
  // two, and triangulates as well as true paint. Whole drives, image detector: landmarks of two
  // observations were off by more than 0.3 m in 47 % (hills) and 27 % (town_loop), of six or
  // more in 3 % and 2 %. A pole keeps two: its plane needs every point it has.
  int min_ground_observations = 3;
  double min_parallax_deg = 1.0;  // between the most different rays
  double max_depth_m = 60.0;      // in the anchor keyframe
  double max_reprojection_px = 4.0;
  // Classical points: their tracks slide along edges and silhouettes rather than jump, so an
  // observation is dropped when it is this far off (and never kept beyond 3 sigma).
  double classical_max_reprojection_px = 2.0;
  // Points whose position is less certain than this (largest standard deviation, poses known,
  // the detections' sigmas) stay out of the map: a far pole seen from nearly one direction.
  double max_sigma_m = 0.25;
  std::string Check() const;
};

/// The point nearest, in least squares, to the rays from the camera centres `T_world_cam[i]`
/// along the bearings (camera frame, any length). Empty when the rays are near parallel.
std::optional<Eigen::Vector3d> TriangulateRays(const std::vector<SE3>& T_world_cam,
                                               const std::vector<Eigen::Vector3d>& bearings,
                                               double min_parallax_rad);

/// Triangulates every landmark with enough parallax from the keyframe poses, drops the
/// observations that disagree with the result (beyond max_reprojection_px and 3 sigma) and
/// triangulates again from the rest, refines the point by its reprojections, keeps it when its
/// position is certain to max_sigma_m, and sets its inverse-depth state in the keyframe nearest
/// the point. Landmarks are independent: `threads` work on them at once, with the same results.
/// Returns how many were triangulated.
int TriangulateLandmarks(const std::vector<KeyframeState>& keyframes,
                         const PinholeRadtanCamera& camera,
                         const TriangulationOptions& options,
                         std::vector<SemanticLandmark>* landmarks,
                         int threads = 1);

struct SemanticBundleOptions {
  // Cauchy loss on every semantic factor (Sec. II-F), whitened units: the lanes' (and their
  // planes'), and the points' with their coplanar and upright priors. At 1.0 an average
  // reprojection (s = 2 for two whitened pixels) weighs a third; at 2.385, the Cauchy constant
  // of 95 % efficiency on Gaussian errors, three quarters. Whole drives, oracle (town / hills):
  // landmarks median 2.8 / 2.8 -> 2.5 / 2.6 cm, pole planes 0.138 / 0.115 -> 0.124 / 0.109 m,
  // lanes RMS 3.0 / 3.3 -> 2.9 / 3.4 cm (3.0: 2.5 / 2.5 cm, 0.122 / 0.105 m, 3.2 / 3.4 cm).
  // The lanes keep 1.0: 2.0 on them too gave 3.2 / 3.8 cm.
  double cauchy_scale = 1.0;
  double point_cauchy_scale = 2.385;
  double coplanar_sigma_m = 0.4;  // Eq. 7's Omega = (0.4 m)^2 for ground and pole points
  // A keyframe's ground plane takes the ground points it sees up to this far ahead, as it takes
  // lane samples (LaneOptions::max_range_m): the road bends away from a plane beyond.
  double coplanar_range_m = 20.0;
  double vertical_reject_m = 0.3;  // pole points farther from their plane are not constrained
  // A pole's top above its base (UprightPoleFactor), to within this; 0 leaves poles free. Street
  // furniture stands within about 0.5 deg of vertical: 5 cm over 6 m.
  double upright_sigma_m = 0.05;
  // A sign's plane across the road at the keyframe nearest it (PanelFacingFactor), to within
  // this, where that keyframe lies within panel_facing_max_m; 0 leaves the planes to their
  // points. Signs stand a few metres beside the road they face. Whole drives, sign planes to
  // the true plane, median: image town 0.066 -> 0.029 m, hills 0.108 -> 0.042 m; oracle town
  // 0.055 -> 0.042 m, hills 0.058 -> 0.023 m (all pole planes: 0.096 -> 0.034, 0.116 -> 0.048,
  // 0.073 -> 0.072, 0.087 -> 0.075 m); landmarks and re-identification unchanged.
  double panel_facing_sigma_deg = 3.0;
  double panel_facing_max_m = 12.0;
  // The road under the camera on each keyframe's ground plane (RoadContactFactor), to within
  // this; 0 leaves the planes to their points. A plane fitted 0-20 m ahead passes within about
  // 4 cm of the road at the car on a vertical curve of radius 830 m (hills).
  double road_contact_sigma_m = 0.05;
  // Each used ground plane level across the drive in the body frame (RoadLevelAcrossFactor), to
  // within this; 0 leaves the planes' tilt across the road to their points. Whole drives,
  // oracle: lanes RMS town 4.3 -> 3.0 cm, hills 4.9 -> 3.3 cm, ground normals' median 0.05 ->
  // 0.04 deg and 0.14 -> 0.05 deg (0.05 deg: town 3.1 cm).
  double level_across_sigma_deg = 0.1;
  // Whether the classical points (GFTT corners inside pole objects) take part, by their
  // reprojections (GFTT sigma 1 px) and their poles' planes. Off, they are left as they are, to
  // be triangulated against the adjusted trajectory. Whole drives, oracle, RTK: with them, lanes
  // RMS town 3.0 -> 3.4 cm, hills 3.3 -> 3.8 cm, and hills' re-identification recall 98.2 ->
  // 96.9 % (at 2 px: 3.7 and 3.8 cm); trajectory and landmarks were the same, pole planes
  // 0.138 -> 0.127 m and 0.115 -> 0.119 m.
  bool classical_points = false;
  LaneFactorOptions lane_factors;  // Eq. 7 for lane samples, and the plane nearest each
  int max_iterations = 50;
  int threads = 1;
  GnssInertialOptions gnss_inertial;
  std::string Check() const;
};

struct SemanticBundleSummary {
  int keyframes = 0, landmarks = 0, classical_points = 0, reprojection_factors = 0,
      ground_factors = 0, vertical_factors = 0, panel_facing_factors = 0, upright_factors = 0,
      road_contact_factors = 0, level_across_factors = 0, lanes = 0, lane_samples = 0;
  BatchSolveStats solve;
};

/// The vertical plane V_a(phi, e) of a pole object, [cos phi, sin phi, 0] x + e = 0.
struct VerticalPlane {
  int track_id = 0;
  Eigen::Vector2d phi_e = Eigen::Vector2d::Zero();
  /// The signed distance of a world point from the plane.
  double Distance(const Eigen::Vector3d& p) const { return PlaneDistance(phi_e, p); }
  static double PlaneDistance(const Eigen::Vector2d& phi_e, const Eigen::Vector3d& p) {
    return std::cos(phi_e[0]) * p.x() + std::sin(phi_e[0]) * p.y() + phi_e[1];
  }
};

/// Sec. II-F initialization: V_a (phi, e) as a line in XOY through the points (their principal
/// direction); points seen only along one vertical axis get the plane facing `camera_x_world`.
Eigen::Vector2d FitVerticalPlane(const std::vector<Eigen::Vector3d>& points,
                                 const Eigen::Vector3d& camera_x_world);

/// Full batch adjustment (Sec. II-F): GNSS-inertial factors, point reprojections (Eq. 5), the
/// ground coplanar prior in every keyframe that sees a ground point within
/// `coplanar_range_m`, the vertical plane of every pole with two points or more (fitted first as
/// a line in XOY; a sign's across the road it faces, and held near that), each pole's top above
/// its base, each used ground plane through the road under
/// its camera and level across the drive, and the lanes' spline observations (Eq. 6) with their
/// coplanar priors (AddLaneFactors). `ground_planes` (n, d per keyframe, in its camera) are started
/// by the caller, typically from the extrinsics. `lanes` may be null.
Result<SemanticBundleSummary> AdjustSemanticBundle(const Dataset& dataset,
                                                   const SemanticBundleOptions& options,
                                                   std::vector<KeyframeState>* keyframes,
                                                   std::vector<SemanticLandmark>* landmarks,
                                                   std::vector<LaneLandmark>* lanes,
                                                   std::vector<Eigen::Vector4d>* ground_planes,
                                                   std::vector<VerticalPlane>* vertical_planes);

}  // namespace semroad
