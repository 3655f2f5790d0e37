#pragma once

// The conventional point map of a mapping drive (the paper's baseline, Sec. III): about 500 GFTT
// corners per keyframe over the whole frame, followed by Lucas-Kanade (the frame tracker), each
// described by BRISK in every keyframe, triangulated against the mapping trajectory and refined
// by their reprojections (the semantic landmarks' triangulation and Ceres refinement), their
// descriptors projected to 10 floats by axes fitted on the drive. Sparsified by set cover (Lynen et
// al., "Get Out of My Lab", 2015): every keyframe keeps at least K of the points it sees.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "core/common/result.h"
#include "core/estimation/gnss_inertial.h"
#include "core/io/dataset.h"
#include "core/mapping/semantic_landmarks.h"
#include "core/pointmap/point_map.h"
#include "core/tracking/frame_tracker.h"

namespace semroad {

struct PointMapOptions {
  // The tracker follows every GFTT corner of the frame, topped up to 500 (Sec. II-C), and drops
  // a corner whose flow back misses it by more than half a pixel.
  TrackerOptions tracker = [] {
    TrackerOptions t;
    t.max_points = 500;
    t.min_points = 450;
    t.klt_max_round_trip_px = 0.5;
    return t;
  }();
  double descriptor_size_px = PointFeatureOptions{}.descriptor_size_px;
  // A corner seen in fewer keyframes is not a map point: two agree with any depth.
  int min_observations = 3;
  // Corners far down the road (buildings, trees: most of GFTT's strongest) are seen over tens of
  // metres from nearly one direction; a point map keeps them to a metre, as they still hold the
  // camera's orientation and, many together, its place.
  TriangulationOptions triangulation = [] {
    TriangulationOptions t;
    t.min_observations = 3;
    t.max_sigma_m = 1.0;
    t.max_depth_m = 100.0;
    return t;
  }();
  double observer_spacing_m = 5.0;  // as the semantic map's
  // The conventional mapping: the keyframes' poses from GNSS and IMU alone, then adjusted
  // together with the corners (the semantic mapping's back end with classical points alone);
  // false builds on the given poses.
  bool adjust = true;
  GnssInertialOptions gnss_inertial;
  SemanticBundleOptions bundle = [] {
    SemanticBundleOptions b;
    b.classical_points = true;
    b.max_iterations = 5;  // as the mapping's adjustments: RTK has the poses to centimetres
    return b;
  }();
  int threads = 2;  // triangulation; the map does not depend on it
  std::string Check() const;
};

struct PointMapBuild {
  PointMap map;  // every triangulated point
  // The keyframes' poses the map was built on, and with `adjust` the GNSS-inertial ones the
  // adjustment started from (else empty).
  std::vector<KeyframeState> keyframe_states, gnss_inertial;
  SemanticBundleSummary adjustment;
  // Per point of the map, the keyframes (indices into the trajectory) that saw it: what set
  // cover counts.
  std::vector<std::vector<int>> keyframes_of_point;
  int keyframes = 0, tracks = 0, observations = 0, described = 0, triangulated = 0;
  double distance_m = 0.0;  // along the keyframes
  double seconds = 0.0;
  std::vector<std::pair<std::string, double>> stage_seconds;
};

/// Builds the point map of `dataset` at its keyframes (`keyframes`: the mapping trajectory;
/// each must be a frame of the dataset): on their poses, or with `adjust` on poses of its own
/// (GNSS-inertial, then adjusted with the corners). Fails on a keyframe that is not a frame, or
/// a frame that cannot be read.
Result<PointMapBuild> BuildPointMap(const Dataset& dataset,
                                    const std::vector<KeyframeState>& keyframes,
                                    const PointMapOptions& options,
                                    std::ostream& progress);

/// The points set cover keeps for `keep_per_keyframe` (K), ascending: greedily, points seen by more
/// keyframes first, a point is kept while any keyframe that saw it has fewer than K kept, so
/// every keyframe keeps at least min(K, what it saw). K <= 0 keeps every point.
std::vector<int> SetCover(const std::vector<std::vector<int>>& keyframes_of_point,
                          int keyframes,
                          int keep_per_keyframe);
/// One map of a build: the points set cover keeps for K (0: every point), with descriptors of
/// one kind.
struct PointMapVariant {
  int keep_per_keyframe = 0;
  PointDescriptorKind descriptors = PointDescriptorKind::kProjected;
  std::string Name() const;  // "k25", "all", "all_binary"
};
PointMap SparsifyPointMap(const PointMapBuild& build, const PointMapVariant& variant);

/// One sparsified map as written.
struct WrittenPointMap {
  PointMapVariant variant;
  std::string path;
  size_t points = 0;
  PointMapSizes sizes;
};
/// The file name of a variant: points_k25.pmap, points_all.pmap, points_all_binary.pmap.
std::string PointMapFileName(const PointMapVariant& variant);

/// Writes one map per variant into `dir`, and dir/summary.md and dir/report.json:
/// the build's counts and stage times, each map's points, bytes per section and KB per km, and
/// where `dataset` has ground truth, the keyframe trajectories' errors against it.
Result<std::vector<WrittenPointMap>> WritePointMaps(const Dataset& dataset,
                                                    const PointMapBuild& build,
                                                    const std::vector<PointMapVariant>& variants,
                                                    const std::string& dir);

/// Camera poses of a TUM trajectory (`t x y z qx qy qz qw`, as the mapping report writes), with
/// the time of the dataset's frame nearest each (within 1 ms): the keyframes to build on.
Result<std::vector<KeyframeState>> ReadKeyframeTrajectory(const std::string& path,
                                                          const Dataset& dataset);

}  // namespace semroad
