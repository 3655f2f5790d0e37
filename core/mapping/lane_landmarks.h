#pragma once

// The lanes of the map (Sec. II-E to II-G): every tracked lane contour's samples, lifted to the
// ground through its keyframe's ground plane, gathered into one contour per painted line edge
// (tracks of one edge are re-identified where they run within 0.5 m of each other), fitted with
// a Catmull-Rom spline by the sample-consensus initialization, and each sample associated with a
// parameter t on it (Eq. 6), refined alone and then jointly in the bundle adjustment.

#include <ceres/problem.h>

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/common/semantic_class.h"
#include "core/estimation/gnss_inertial.h"
#include "core/geometry/catmull_rom.h"
#include "core/geometry/pinhole_camera.h"
#include "core/mapping/spline_initialization.h"
#include "core/perception/detection.h"

namespace semroad {

struct LaneSampleObservation {
  int keyframe = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 0.5;
};

/// The samples one track followed on one edge of its painted line (a tracker that swaps the two
/// edges of a thin line gives two tracks).
struct LaneTrack {
  int track_id = 0;
  SemanticClass semantic_class = SemanticClass::kLaneSolid;
  bool left_edge = true;  // as the camera saw it (LaneDetection::left_edge)
  std::vector<LaneSampleObservation> samples;
};

/// Gathers the lane tracks of tracked keyframes (`keyframes[k]` is keyframe k's detections).
std::vector<LaneTrack> CollectLaneTracks(const std::vector<FrameDetections>& keyframes);

/// One edge of a painted line in the map: its spline and the samples associated with it.
struct LaneLandmark {
  SemanticClass semantic_class = SemanticClass::kLaneSolid;
  std::vector<int> track_ids;  // the tracks re-identified as this contour
  CatmullRomSpline spline;
  bool paint_left = false;  // the paint lies left of the curve's direction (up x C'(t))
  std::vector<LaneSampleObservation> samples;
  std::vector<double> t;  // each sample's association on the spline (Eq. 6)
};

struct LaneOptions {
  SplineFitOptions fit;
  double max_range_m = 20.0;  // farther samples are not lifted: a pixel moves them too much
  // Nor samples farther to the side (the camera's x): a height error dh of the keyframe's ground
  // plane, which holds only near it (crossfall changes along corners), moves a sample seen x to
  // the side by x dh / camera height across its line. 6 m keeps the lines of the lane and of its
  // neighbours (1.75 and 5.25 m off a lane's centre) and drops those beyond (8.75 m). On the
  // whole of town_loop the lane RMS was 7.9 cm with it, 14.5 cm without (for 32 % more spline
  // length), 9.1 cm with a 12 m range in its place (and the hills' ground normals worse).
  double max_lateral_m = 6.0;
  // A sample is lifted through its keyframe's plane, then (this many times) through the plane of
  // the keyframe beside where it landed: on a vertical curve the road 15 m ahead lies decimetres
  // off the plane at the camera. 0: its keyframe's plane alone.
  int near_plane_passes = 2;
  // Per track and keyframe, evenly along the contour. On the whole of town_loop 3 against 4 gave
  // lanes RMS 6.3 against 6.2 cm in 84 against 97 s (the double line's four contours mapped).
  int max_samples_per_view = 3;
  double merge_distance_m = 0.5;  // Sec. II-G: contours of one edge closer than this are one
  // ... unless they run side by side this far apart or more: the same edges of a double centre
  // line's two lines lie 0.25 m apart, well within merge_distance_m.
  double max_contour_offset_m = 0.1;
  // Tracks are compared where they come within this of each other; it bridges the gaps between
  // dashes (4 m in town, 9 m on highways) that separate the tracks of a dashed line.
  double merge_reach_m = 12.0;
  double max_association_m = 0.5;  // a sample lifted farther from its curve is not associated
  double ambiguity_ratio = 1.5;  // Sec. II-F: drop when the second best is closer than this x best
  // A map spline keeps a segment that holds at least this many samples (one view's worth): a
  // lone sample, an outlier as often as not, would carry the spline's end along with it.
  int min_samples_per_segment = 4;
  // ... counting only samples the adjusted curve passes within this of (pixels, in their
  // keyframe): 4 cm at 4 m, the nearest lifted samples, is 3.8 px; a curve that swung off its
  // paint by a metre leaves 19 px even at the 20 m range.
  double max_held_residual_px = 4.0;
  // ... and seen from at most this far (the curve point's depth in the keyframe): a lifting
  // error grows with the square of the range, and a contour seen only from afar was mostly
  // mapped again from nearer (on the hills' image map 4.1 of 21.4 km of splines, all but 0.3 km
  // of it within 0.3 m of a spline seen nearer) or was paint mistaken for a line (town: a side
  // road's crosswalk stripe seen past a fence's end, as a 13 m line). Lanes RMS on town and the
  // hills: 13.1 and 11.6 cm with no range, 12.6 / 10.1 at 18 m, 9.2 / 6.9 at 15, 3.9 / 4.2 at 12.
  double max_held_range_m = 12.0;
  std::string Check() const;
};

struct LaneSummary {
  int tracks = 0, lanes = 0, samples = 0, ambiguous = 0, unassociated = 0;
  int segments_cut = 0;  // by CutToObserved
};

/// Lifts the tracks' samples through the keyframes' ground planes ((n, d) in each camera), joins
/// the tracks of one edge (never two that run side by side), fits a spline to each, associates
/// every sample and refines its t alone against its pixel (Sec. II-F). Deterministic: tracks are
/// compared and contours fitted on `threads` threads at once, with the same results.
std::vector<LaneLandmark> BuildLanes(const std::vector<LaneTrack>& tracks,
                                     const std::vector<KeyframeState>& keyframes,
                                     const std::vector<Eigen::Vector4d>& ground_planes,
                                     const PinholeRadtanCamera& camera,
                                     const LaneOptions& options,
                                     LaneSummary* summary = nullptr,
                                     int threads = 1);

/// The lanes cut to the stretches their samples support: a spline is split where a segment holds
/// fewer than `min_samples_per_segment` associated samples that it explains (within
/// `max_held_residual_px` of their pixels seen from their keyframes, from no farther than
/// `max_held_range_m`: where it was carried across a junction, only its shape terms placed it),
/// and each piece runs from its first such sample's t to its last, no farther (its ends were free
/// to swing beyond them), resampled at the spline's spacing (SubSpline). Pieces keep their
/// samples, re-associated; `segments_cut`, if given, counts the segments dropped.
std::vector<LaneLandmark> CutToObserved(std::vector<LaneLandmark> lanes,
                                        const std::vector<KeyframeState>& keyframes,
                                        const PinholeRadtanCamera& camera,
                                        const LaneOptions& options,
                                        int* segments_cut = nullptr);

struct LaneFactorOptions {
  double coplanar_sigma_m = 0.4;  // Eq. 7's Omega = (0.4 m)^2, in the sample's keyframe
  // Not in the paper: the sample also lies on the plane of the keyframe nearest it, the last that
  // still has it this far ahead or more (0: the keyframe beside it), to within
  // near_plane_sigma_m (0: not added). A line along the drive is seen from one plane of rays,
  // so its samples slide along them: their coplanar prior is all that places them, and a plane
  // holds best at its camera, where the road contact (RoadContactFactor) fixes its height and
  // the body its tilt across the road (RoadLevelAcrossFactor): a 0.2 deg tilt moves the road
  // 5 m to the side by 1.7 cm, which moves a line there 6 cm across (the camera is 1.5 m up).
  // 3 m ahead, a plane fitted 3-20 m ahead on a vertical curve (hills) is 2-3 cm off. Whole
  // drives, oracle, lanes RMS town / hills: Eq. 7 alone 6.3 / 7.6 cm; the keyframe 3 m ahead
  // 5.0 / 5.2; beside the sample 4.3 / 4.9; beside it with the level-across prior 3.0 / 3.3
  // (the lines beyond 4 m of the drive 3.9 / 4.8). A sigma of 0.1 m (3 m ahead) gave 5.4 and
  // 6.0 cm, 0.025 m 4.6 and 5.8 cm.
  double near_plane_sigma_m = 0.05;
  double near_plane_ahead_m = 0.0;
  std::string Check() const;
};

/// Adds the lanes to a bundle adjustment (Sec. II-F): per sample the spline observation of Eq. 6
/// and the coplanar prior of Eq. 7 in its keyframe's ground plane, both with `loss`, and the
/// prior in the plane of the keyframe nearest it (LaneFactorOptions); per spline the shape terms
/// of Eq. 3 at its fitted spacing, which keep control points that few samples reach in place.
/// `use_plane(k)` returns keyframe k's ground plane block, the keyframes' pose blocks must be in
/// the problem already. Returns the number of samples added.
int AddLaneFactors(const PinholeRadtanCamera& camera,
                   const LaneFactorOptions& options,
                   ceres::LossFunction* loss,
                   const std::function<double*(int)>& use_plane,
                   std::vector<KeyframeState>* keyframes,
                   std::vector<LaneLandmark>* lanes,
                   ceres::Problem* problem);

}  // namespace semroad
