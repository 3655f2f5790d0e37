#pragma once

// Initial ground planes, one per keyframe, in the order of Sec. II-F: fitted to the ground-sign
// points the keyframe sees, or, where it sees none, to GFTT corners inside the lanes' convex
// hull, matched into the next keyframe and kept by RANSAC; else the road plane of the extrinsics
// (the body frame's z = 0). The bundle adjustment refines them all.
//
// The mapping starts from the extrinsics' plane alone by default (both sources off): measured
// on the whole town_loop and hills drives (oracle), every start from the fitted planes gave
// worse lane splines after the adjustments (RMS 2.9-3.8 against 3.0 cm on town, 3.3-4.7
// against 3.3 cm on hills, variants with the points' Cauchy scale at 1.0; both sources at
// 2.385: 3.4 against 2.9 and 4.1 against 3.4 cm), though their planes were as near the true
// road (ground signs: median 0.06 and 0.11 deg) or nearer on hills (largest offset 4 against
// 26 cm). The extrinsics' plane is the same in every keyframe's camera; the fitted ones differ
// from one keyframe to the next, and a lane line 5 m to the side moves by 5 / 1.5 of a plane's
// height error.
//
// Road corners are matched through the road itself: the next keyframe's image is warped onto
// this one's road (the extrinsics' plane, the IMU's motion), where the asphalt looks as it does
// here, and Lucas-Kanade follows each corner the rest of the way. Unwarped, the road's grain
// stretches from one keyframe to the next: neither Lucas-Kanade (MappingOptions::tracker's note)
// nor BRISK (the right corner rarely the nearest descriptor) follows it.

#include <Eigen/Core>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/estimation/gnss_inertial.h"
#include "core/geometry/pinhole_camera.h"
#include "core/mapping/semantic_landmarks.h"
#include "core/perception/detection.h"

namespace semroad {

/// Road corners of one keyframe (a) and where the next (b) sees them, in pixels.
struct RoadMatches {
  std::vector<Eigen::Vector2d> pixels_a, pixels_b;
};

struct GroundInitOptions {
  bool from_ground_signs = false;
  bool from_road_corners = false;
  // Road corners: GFTT inside the convex hull of the frame's lane samples.
  int max_road_corners = 150;
  double corner_quality = 0.001;
  double corner_min_distance_px = 8.0;
  int paint_margin_px = 15;  // and not on the lanes' paint: their samples drawn this wide
  // Lucas-Kanade into the warped next keyframe; a corner whose flow back misses it by more than
  // max_round_trip_px is dropped.
  int klt_window_px = 21;
  int klt_pyramid_levels = 2;
  double max_round_trip_px = 0.5;
  // The warp is computed exactly on a grid this coarse and interpolated between.
  int warp_grid_px = 8;
  // RANSAC (OpenCV's homography) over the matches: the road plane maps one keyframe's corners
  // onto the next's by a homography.
  double ransac_px = 1.5;
  int min_inliers = 15;
  // A road plane whose tilt is less certain than this (one sigma, from the matches' residuals)
  // is not believed.
  double max_tilt_sigma_deg = 0.2;
  // Points used, either source: within this depth of the keyframe's camera (as the coplanar
  // prior, SemanticBundleOptions::coplanar_range_m) and nearer than min_depth_m not at all.
  double min_depth_m = 2.0;
  double max_depth_m = 20.0;
  // Ground-sign points (and dash corners): at least this many, spread across the road as well
  // as along it (the smaller in-plane standard deviation), each known to max_point_sigma_m.
  // Spread 0.3 m let the dash corners of one line through: on town_loop, planes off by up to
  // 1.2 deg against 0.5 deg with 1 m.
  int min_sign_points = 4;
  double min_sign_spread_m = 1.0;
  double max_point_sigma_m = 0.1;
  // A fitted plane tilted more than this from the extrinsics' road plane, or passing farther
  // from the camera by more than max_offset_change_m, is not believed.
  double max_tilt_deg = 8.0;
  double max_offset_change_m = 0.3;
  std::string Check() const;
};

/// Where a keyframe's initial ground plane came from.
enum class GroundPlaneSource { kExtrinsics = 0, kGroundSigns = 1, kRoadCorners = 2 };
const char* GroundPlaneSourceName(GroundPlaneSource source);

/// Keyframe a's road corners (GFTT inside the convex hull of its lane samples; none without two
/// lane detections) matched into keyframe b's grey image; `T_b_a` maps a's camera into b's.
RoadMatches MatchRoadCorners(const cv::Mat& gray_a,
                             const FrameDetections& detections_a,
                             const cv::Mat& gray_b,
                             const SE3& T_b_a,
                             const PinholeRadtanCamera& camera,
                             const SE3& T_body_cam,
                             const GroundInitOptions& options);

struct InitialGroundPlanes {
  std::vector<Eigen::Vector4d> planes;  // (n, d) per keyframe, in its camera
  std::vector<GroundPlaneSource> sources;
  /// How many keyframes each source started, by GroundPlaneSourceName.
  std::map<std::string, int> CountBySource() const;
};

/// The initial ground plane of every keyframe (see the top of this file): `landmarks` give the
/// triangulated ground-sign points, `road_matches[k]` keyframe k's road corners in k + 1.
InitialGroundPlanes InitializeGroundPlanes(const std::vector<KeyframeState>& keyframes,
                                           const PinholeRadtanCamera& camera,
                                           const SE3& T_body_cam,
                                           const std::vector<SemanticLandmark>& landmarks,
                                           const std::vector<RoadMatches>& road_matches,
                                           const GroundInitOptions& options);

}  // namespace semroad
