#pragma once

// Offline semantic mapping (Sec. II-F to II-H), the `semroad map` job: detect every frame,
// track, select keyframes, estimate the GNSS-inertial keyframe trajectory, triangulate the
// semantic landmarks and lane splines and adjust everything in one batch, re-identify and merge,
// adjust again.

#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/estimation/gnss_inertial.h"
#include "core/eval/map_eval.h"
#include "core/io/dataset.h"
#include "core/map/semantic_map.h"
#include "core/mapping/ground_initialization.h"
#include "core/mapping/reidentification.h"
#include "core/mapping/semantic_landmarks.h"
#include "core/perception/detector.h"
#include "core/tracking/frame_tracker.h"

namespace semroad {

struct MappingOptions {
  double keyframe_distance_m = 1.0;
  double observer_spacing_m = 5.0;  // keyframes kept as the map's observers
  // GFTT corners are followed only inside pole objects' boxes, the paper's classical points
  // (Sec. II-C). On the road, where they would tilt the ground planes, Lucas-Kanade loses them:
  // on town_loop's road pixels, a tracked corner is 2 px off its true path after one frame and
  // 9 px after five (median; a corner 5 m ahead moves 30 px a frame at 40 km/h, and the grain of
  // the asphalt is smeared along the road).
  TrackerOptions tracker = [] {
    TrackerOptions t;
    t.points_per_object = 12;
    t.klt_max_round_trip_px = 0.5;
    t.min_points = 0;
    t.max_points = 200;
    return t;
  }();
  // A classical point is the object's when it lies within this of the object its deep points
  // draw (and within bundle.vertical_reject_m of the pole's plane): else it is the background
  // seen through the box. A lamp's head reaches 0.4 m from its centre.
  double classical_outside_m = 0.5;
  GnssInertialOptions gnss_inertial;
  GroundInitOptions ground_init;
  TriangulationOptions triangulation;
  // Before re-identification a point only needs a centroid good to the merge radius (5 m): a
  // track lost and found again is often too short to be certain alone. After merging, the map
  // keeps what is certain to triangulation.max_sigma_m.
  double candidate_max_sigma_m = 2.0;
  LaneOptions lanes;
  SemanticBundleOptions bundle;
  // The first adjustment only readies poses, planes and points for re-identification (RTK has
  // the poses to centimetres already), and the second starts where it ends. After its first few
  // steps Ceres's trust region ratio falls to 0.03-0.2 (the bounded t's), and the map moves by
  // millimetres: on the whole town_loop drive, 3 and 4 iterations instead of 5 and 12 (about 30
  // converge) gave the same landmark, lane, plane and re-identification errors, and the job
  // 135 -> 92 s; on hills too (107 s; lanes RMS 12.5 -> 11.9 cm, landmarks 2.9 -> 3.0 cm).
  int first_adjustment_iterations = 3;
  int second_adjustment_iterations = 4;
  ReidentificationOptions reidentification;
  // Threads for the work whose items are independent (reading images ahead of tracking,
  // triangulating landmarks, fitting lanes): the map does not depend on it. The adjustments stay
  // on one thread, as Ceres sums over threads in the order they finish.
  int threads = 2;
  std::string Check() const;
};

struct MappingResult {
  std::vector<KeyframeState> keyframes;
  std::vector<FrameDetections> keyframe_detections;  // per keyframe, with their track ids
  std::vector<SemanticLandmark> landmarks;           // the triangulated ones
  std::vector<LaneLandmark> lanes;
  std::vector<Eigen::Vector4d> ground_planes;  // per keyframe, (n, d) in its camera
  InitialGroundPlanes initial_ground_planes;   // where the adjustments started them
  std::vector<VerticalPlane> poles;
  int frames = 0, landmark_candidates = 0;
  // Classical points of the first pass: tracked, triangulated, and of those dropped as off
  // their object (DropClassicalOffObjects).
  int classical_candidates = 0, classical_triangulated = 0, classical_off_object = 0;
  LaneSummary lane_summary;  // of the lanes built after re-identification
  GnssInertialSummary gnss_inertial;
  SemanticBundleSummary bundle;  // the first adjustment
  ReidentificationSummary reidentification;
  SemanticBundleSummary merged_bundle;  // the second, after merging (Sec. II-G)
  double seconds = 0.0;                 // wall time of the whole job
  // Wall time of each stage, in the order they ran: where a mapping's time goes.
  std::vector<std::pair<std::string, double>> stage_seconds;
  double distance_m = 0.0;  // driven, along the keyframes
};

/// Runs the mapping job on a dataset with a detector (image or oracle). Images are read for
/// every frame: the tracker's optical flow needs them even when the detector does not.
Result<MappingResult> RunMapping(const Dataset& dataset,
                                 Detector* detector,
                                 const MappingOptions& options,
                                 std::ostream& progress);

/// The keyframes kept as a map's observers, `spacing_m` apart along the drive, each with the
/// GNSS fix nearest its time; `observer_of[k]` is the observer keyframe k is represented by (the
/// last kept at or before it).
std::vector<MapObserver> SelectObservers(const std::vector<KeyframeState>& keyframes,
                                         const std::vector<EnuFix>& fixes,
                                         double spacing_m,
                                         std::vector<int>* observer_of);

/// The map of a mapping result: keyframes `observer_spacing_m` apart as observers, each with
/// the GNSS fix nearest its time; every landmark with the observers nearest the keyframes that
/// saw it.
SemanticMap BuildSemanticMap(const Dataset& dataset,
                             const MappingResult& result,
                             double observer_spacing_m);

/// The keyframes' IMU positions against the dataset's ground truth at their times: rmse_m,
/// max_m, keyframes, the same within and outside RTK float fixes, and the worst mean error over
/// `window_s`; null without ground truth.
nlohmann::json TrajectoryErrors(const Dataset& dataset,
                                const std::vector<KeyframeState>& keyframes,
                                double window_s = 10.0);

/// Writes the report folder: trajectory.tum (keyframe camera poses, world ENU), landmarks.csv,
/// report.json and summary.md; with ground truth in the dataset, the trajectory's errors
/// against it (of the IMU frame, at the keyframe times).
/// `map_sizes`, if given, adds the map file's size per section and per km of road; `map_errors`,
/// the map's landmark and lane errors against the world's ground truth; `plane_errors`, the
/// ground and pole planes' (plane_eval.h); `reidentification_errors`, the merges' precision and
/// recall (reidentification_eval.h).
struct PlaneErrors;
struct ReidentificationErrors;
Status WriteMappingReport(const Dataset& dataset,
                          const MappingResult& result,
                          const std::string& dir,
                          const MapSizes* map_sizes = nullptr,
                          const MapErrors* map_errors = nullptr,
                          const PlaneErrors* plane_errors = nullptr,
                          const ReidentificationErrors* reidentification_errors = nullptr);

}  // namespace semroad
