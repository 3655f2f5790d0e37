#include "core/mapping/lane_landmarks.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "core/common/check.h"
#include "core/common/parallel_for.h"
#include "core/estimation/batch_solve.h"
#include "core/estimation/factors/spline_observation_factor.h"
#include "core/geometry/ground_plane.h"

namespace semroad {

std::vector<LaneTrack> CollectLaneTracks(const std::vector<FrameDetections>& keyframes) {
  std::map<std::pair<int, bool>, LaneTrack> tracks;  // by (track id, edge)
  for (size_t k = 0; k < keyframes.size(); ++k) {
    for (const LaneDetection& d : keyframes[k].lanes) {
      if (d.track_id < 0) continue;
      LaneTrack& t = tracks[{d.track_id, d.left_edge}];
      if (t.samples.empty()) {
        t.track_id = d.track_id;
        t.semantic_class = d.semantic_class;
        t.left_edge = d.left_edge;
      }
      for (const Eigen::Vector2d& p : d.samples)
        t.samples.push_back({static_cast<int>(k), p, d.sigma_px});
    }
  }
  std::vector<LaneTrack> out;
  for (auto& [key, t] : tracks) out.push_back(std::move(t));
  return out;
}

std::string LaneOptions::Check() const {
  std::ostringstream s;
  if (const std::string f = fit.Check(); !f.empty())
    s << "fit: " << f;
  else if (!(max_range_m > 0.0 && max_lateral_m > 0.0))
    s << "max_range_m and max_lateral_m must be > 0";
  else if (max_samples_per_view < 1)
    s << "max_samples_per_view must be >= 1";
  else if (near_plane_passes < 0)
    s << "near_plane_passes must be >= 0";
  else if (!(merge_distance_m > 0.0 && merge_reach_m > 0.0))
    s << "merge_distance_m and merge_reach_m must be > 0";
  else if (!(max_contour_offset_m > 0.0))
    s << "max_contour_offset_m must be > 0";
  else if (!(max_association_m > 0.0 && ambiguity_ratio >= 1.0))
    s << "max_association_m must be > 0 and ambiguity_ratio >= 1";
  else if (min_samples_per_segment < 1)
    s << "min_samples_per_segment must be >= 1";
  else if (!(max_held_residual_px > 0.0 && max_held_range_m > 0.0))
    s << "max_held_residual_px and max_held_range_m must be > 0";
  return s.str();
}

namespace {

// A track's samples lifted onto the ground, with the horizontal direction from its contour
// towards its paint (world frame), which tells the two edges of one line apart from any side.
struct LiftedTrack {
  const LaneTrack* track = nullptr;
  std::vector<LaneSampleObservation> samples;
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector2d to_paint = Eigen::Vector2d::Zero();
  Eigen::Vector2d lo, hi;  // bounding box of the points in XOY
};

// The last keyframe from `from` on (the drive's order) that still has `p_world` at least
// `ahead_m` ahead of its camera: the one that passes nearest while it sees the road there.
int NearestKeyframeAhead(const std::vector<KeyframeState>& keyframes,
                         int from,
                         const Eigen::Vector3d& p_world,
                         double ahead_m) {
  constexpr int kMaxKeyframes = 50;  // 60 m at the keyframe spacing, beyond any lifted sample
  int nearest = from;
  for (int k = from + 1; k < static_cast<int>(keyframes.size()) && k <= from + kMaxKeyframes; ++k) {
    if ((Inverse(keyframes[k].T_world_cam()) * p_world).z() < ahead_m) break;
    nearest = k;
  }
  return nearest;
}

LiftedTrack Lift(const LaneTrack& track,
                 const std::vector<KeyframeState>& keyframes,
                 const std::vector<Eigen::Vector4d>& planes,
                 const PinholeRadtanCamera& camera,
                 const LaneOptions& o) {
  LiftedTrack out;
  out.track = &track;
  for (size_t begin = 0; begin < track.samples.size();) {
    // The samples of one keyframe are consecutive.
    const int k = track.samples[begin].keyframe;
    size_t end = begin;
    while (end < track.samples.size() && track.samples[end].keyframe == k) ++end;
    const SE3 T_world_cam = keyframes[k].T_world_cam();
    const GroundPlane G = GroundPlane::FromNormalOffset(planes[k].head<3>(), planes[k][3]);
    std::vector<std::pair<LaneSampleObservation, Eigen::Vector3d>> in_range;
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d ray = camera.Unproject(track.samples[i].pixel);
      const std::optional<double> lambda = G.IntersectRay(Eigen::Vector3d::Zero(), ray);
      if (!lambda || *lambda * ray.norm() > o.max_range_m) continue;
      if (std::abs(*lambda * ray.x()) > o.max_lateral_m) continue;
      Eigen::Vector3d p_world = T_world_cam * Eigen::Vector3d(*lambda * ray);
      // The road bends away from the plane of a camera 20 m behind (a vertical curve), so the
      // ray ends on the plane of the keyframe beside the point, which holds there: the car
      // stood on it.
      for (int pass = 0; pass < o.near_plane_passes; ++pass) {
        const int n = NearestKeyframeAhead(keyframes, k, p_world, 0.0);
        if (n == k) break;
        const SE3 T_near_cam = Inverse(keyframes[n].T_world_cam()) * T_world_cam;
        const GroundPlane near = GroundPlane::FromNormalOffset(planes[n].head<3>(), planes[n][3]);
        const std::optional<double> mu =
            near.IntersectRay(T_near_cam.translation(), T_near_cam.rotation() * ray);
        if (!mu || *mu * ray.norm() > o.max_range_m) break;
        p_world = T_world_cam * Eigen::Vector3d(*mu * ray);
      }
      in_range.emplace_back(track.samples[i], p_world);
    }
    // At most max_samples_per_view, evenly spread along the contour.
    const size_t n = in_range.size(), keep = std::min<size_t>(n, o.max_samples_per_view);
    for (size_t j = 0; j < keep; ++j) {
      const size_t i = keep == 1 ? 0 : j * (n - 1) / (keep - 1);
      out.samples.push_back(in_range[i].first);
      out.points.push_back(in_range[i].second);
    }
    if (n > 0) {
      const Eigen::Vector3d right = T_world_cam.rotation() * Eigen::Vector3d::UnitX();
      out.to_paint += (track.left_edge ? 1.0 : -1.0) * right.head<2>();
    }
    begin = end;
  }
  if (!out.points.empty()) {
    out.lo = out.hi = out.points.front().head<2>();
    for (const Eigen::Vector3d& p : out.points) {
      out.lo = out.lo.cwiseMin(p.head<2>());
      out.hi = out.hi.cwiseMax(p.head<2>());
    }
  }
  return out;
}

// How points spread in the plane: their mean, the unit direction of their largest spread, and
// their extent along it.
struct Spread {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), along = Eigen::Vector2d::UnitX();
  double span_m = 0.0;
};

Spread SpreadOf(const std::vector<Eigen::Vector2d>& points) {
  Spread out;
  for (const Eigen::Vector2d& p : points) out.mean += p;
  out.mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) scatter += (p - out.mean) * (p - out.mean).transpose();
  out.along = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
  double s_min = 1e300, s_max = -1e300;
  for (const Eigen::Vector2d& p : points) {
    s_min = std::min(s_min, (p - out.mean).dot(out.along));
    s_max = std::max(s_max, (p - out.mean).dot(out.along));
  }
  out.span_m = s_max - s_min;
  return out;
}

// Whether the points near `query` (one of a's points) of two tracks lie on one curve: a line (a
// parabola where they span more than 6 m, for curved roads) fitted to both along the tracks'
// direction leaves an RMS under half the merge distance (two parallel contours d apart leave
// about d / 2), the two tracks' points do not keep apart across it by max_contour_offset_m, and
// each track's own direction runs along it (a few points of each of two parallel lines also fit
// one curve, one that crosses from the first line to the second).
std::optional<bool> OneCurveNear(const Eigen::Vector3d& query,
                                 const LiftedTrack& a,
                                 const LiftedTrack& b,
                                 const LaneOptions& o) {
  constexpr double kLocalRadiusM = 6.0;
  // A track's direction is judged where its points span this much (a dash is 2.5 m or more) ...
  constexpr double kMinDirectionSpanM = 1.0;
  // ... and may turn from the curve by this much: lifting noise at 20 m is a few degrees, a curve
  // from one line to its neighbour 3.5 m away within the 12 m reach turns by 15 or more.
  const double kMaxTurnRad = 8.0 * M_PI / 180.0;
  const auto nearest = [&](const LiftedTrack& t, const Eigen::Vector3d& p) {
    size_t best = 0;
    for (size_t i = 1; i < t.points.size(); ++i) {
      if ((t.points[i] - p).head<2>().squaredNorm() < (t.points[best] - p).head<2>().squaredNorm())
        best = i;
    }
    return t.points[best];
  };
  const Eigen::Vector3d near_b = nearest(b, query);
  if ((near_b - query).head<2>().norm() > o.merge_reach_m) return std::nullopt;
  std::vector<Eigen::Vector2d> local_a, local_b;
  for (const auto& [t, centre, local] :
       {std::tuple<const LiftedTrack&, Eigen::Vector3d, std::vector<Eigen::Vector2d>*>{a, query,
                                                                                       &local_a},
        {b, near_b, &local_b}}) {
    for (const Eigen::Vector3d& p : t.points) {
      if ((p - centre).head<2>().norm() <= kLocalRadiusM) local->push_back(p.head<2>());
    }
  }
  if (local_a.size() < 2 || local_b.size() < 2) return std::nullopt;
  std::vector<Eigen::Vector2d> local = local_a;
  local.insert(local.end(), local_b.begin(), local_b.end());
  const Spread joint = SpreadOf(local), spread_a = SpreadOf(local_a), spread_b = SpreadOf(local_b);
  // The curve runs along the longer track where it shows a direction: two dashes of neighbouring
  // lines side by side spread most across the road, and along that their points would fit.
  const Spread& longer = spread_a.span_m >= spread_b.span_m ? spread_a : spread_b;
  const Eigen::Vector2d along = longer.span_m >= kMinDirectionSpanM ? longer.along : joint.along;
  const Eigen::Vector2d across(-along.y(), along.x());
  double s_min = 1e300, s_max = -1e300;
  for (const Eigen::Vector2d& p : local) {
    s_min = std::min(s_min, (p - joint.mean).dot(along));
    s_max = std::max(s_max, (p - joint.mean).dot(along));
  }
  const int terms = s_max - s_min > kLocalRadiusM ? 3 : 2;
  Eigen::MatrixXd A(local.size(), terms);
  Eigen::VectorXd y(local.size());
  for (size_t i = 0; i < local.size(); ++i) {
    const double s = (local[i] - joint.mean).dot(along);
    A(i, 0) = 1.0;
    A(i, 1) = s;
    if (terms == 3) A(i, 2) = s * s;
    y[i] = (local[i] - joint.mean).dot(across);
  }
  const Eigen::VectorXd coefficients = A.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd residuals = A * coefficients - y;
  const double rms = std::sqrt(residuals.squaredNorm() / local.size());
  if (rms >= 0.5 * o.merge_distance_m) return false;
  // Side by side, the two contours' residuals keep apart (where they follow one another, the
  // curve passes through both).
  const double offset =
      residuals.head(local_a.size()).mean() - residuals.tail(local_b.size()).mean();
  if (std::abs(offset) > o.max_contour_offset_m) return false;
  for (const Spread* track : {&spread_a, &spread_b}) {
    if (track->span_m < kMinDirectionSpanM) continue;  // too short to tell
    const double s = (track->mean - joint.mean).dot(along);
    const double slope = coefficients[1] + (terms == 3 ? 2.0 * coefficients[2] * s : 0.0);
    const Eigen::Vector2d tangent = (along + slope * across).normalized();
    if (std::abs(track->along.dot(tangent)) < std::cos(kMaxTurnRad)) return false;
  }
  return true;
}

// Sec. II-G for lanes: two tracks of the same class and the same edge (their paint on the same
// side) are one contour when most of the places where they meet lie on one curve, and two
// contours when they meet and most places do not.
enum class ContourVerdict { kUnrelated, kSame, kApart };

ContourVerdict CompareContours(const LiftedTrack& a, const LiftedTrack& b, const LaneOptions& o) {
  if (a.track->semantic_class != b.track->semantic_class) return ContourVerdict::kUnrelated;
  if (a.to_paint.dot(b.to_paint) <= 0.0) return ContourVerdict::kUnrelated;
  const Eigen::Vector2d reach = Eigen::Vector2d::Constant(o.merge_reach_m);
  if (((a.lo - reach).array() > b.hi.array()).any() ||
      ((b.lo - reach).array() > a.hi.array()).any())
    return ContourVerdict::kUnrelated;
  const LiftedTrack& small = a.points.size() <= b.points.size() ? a : b;
  const LiftedTrack& large = &small == &a ? b : a;
  constexpr int kQueries = 8;
  int tested = 0, agree = 0;
  for (int q = 0; q < kQueries; ++q) {
    const size_t i = q * (small.points.size() - 1) / (kQueries - 1);
    const std::optional<bool> one = OneCurveNear(small.points[i], small, large, o);
    if (!one) continue;
    ++tested;
    agree += *one ? 1 : 0;
  }
  if (tested == 0) return ContourVerdict::kUnrelated;
  return 2 * agree > tested ? ContourVerdict::kSame : ContourVerdict::kApart;
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Eq. 6's association t of every sample of a lane refined alone, with the poses and the curve
// held.
void RefineAssociations(const std::vector<KeyframeState>& keyframes,
                        const PinholeRadtanCamera& camera,
                        LaneLandmark* lane) {
  std::vector<KeyframeState> poses = keyframes;  // blocks Ceres may point at, held constant
  ceres::Problem problem;
  std::vector<Eigen::Vector3d>& c = lane->spline.mutable_control();
  for (size_t j = 0; j < lane->samples.size(); ++j) {
    const LaneSampleObservation& s = lane->samples[j];
    const int k = lane->spline.Segment(lane->t[j]);
    KeyframeState& pose = poses[s.keyframe];
    problem.AddResidualBlock(
        SplineObservationFactor::Create(s.pixel, s.sigma_px, k, lane->spline.tension(), camera),
        new ceres::CauchyLoss(1.0), pose.q_world_cam.coeffs().data(), pose.p_world_cam.data(),
        c[k - 2].data(), c[k - 1].data(), c[k].data(), c[k + 1].data(), &lane->t[j]);
    problem.SetParameterLowerBound(&lane->t[j], 0, k);
    problem.SetParameterUpperBound(&lane->t[j], 0, k + 1.0);
    problem.SetParameterBlockConstant(pose.q_world_cam.coeffs().data());
    problem.SetParameterBlockConstant(pose.p_world_cam.data());
  }
  for (Eigen::Vector3d& p : c) {
    if (problem.HasParameterBlock(p.data())) problem.SetParameterBlockConstant(p.data());
  }
  if (problem.NumResidualBlocks() > 0) SolveBatch(&problem, 20, 1, "lane associations");
}

// One contour's spline from the lifted points of its tracks, and each sample associated with
// it (std::nullopt when the fit fails or no sample is associated). `counts` gets the samples
// left unassociated or ambiguous.
std::optional<LaneLandmark> FitContour(const std::vector<const LiftedTrack*>& members,
                                       const LaneOptions& o,
                                       LaneSummary* counts) {
  std::vector<Eigen::Vector3d> points;
  for (const LiftedTrack* m : members)
    points.insert(points.end(), m->points.begin(), m->points.end());
  const std::optional<CatmullRomSpline> spline = FitSpline(points, o.fit);
  if (!spline) return std::nullopt;  // shorter than half a control spacing
  LaneLandmark lane;
  lane.semantic_class = members.front()->track->semantic_class;
  lane.spline = *spline;
  double paint_left = 0.0;
  for (const LiftedTrack* m : members) {
    lane.track_ids.push_back(m->track->track_id);
    for (size_t i = 0; i < m->points.size(); ++i) {
      const CurveClosestPoint c = lane.spline.ClosestPoint(m->points[i]);
      if (c.distance_m > o.max_association_m) {
        ++counts->unassociated;
        continue;
      }
      if (c.second_t && c.second_distance_m < o.ambiguity_ratio * c.distance_m) {
        ++counts->ambiguous;
        continue;
      }
      lane.samples.push_back(m->samples[i]);
      lane.t.push_back(c.t);
      const Eigen::Vector3d tangent = lane.spline.Derivative(c.t);
      paint_left += m->to_paint.dot(Eigen::Vector2d(-tangent.y(), tangent.x()));
    }
  }
  if (lane.samples.empty()) return std::nullopt;
  std::sort(lane.track_ids.begin(), lane.track_ids.end());
  lane.track_ids.erase(std::unique(lane.track_ids.begin(), lane.track_ids.end()),
                       lane.track_ids.end());
  lane.paint_left = paint_left > 0.0;
  return lane;
}

}  // namespace

std::vector<LaneLandmark> BuildLanes(const std::vector<LaneTrack>& tracks,
                                     const std::vector<KeyframeState>& keyframes,
                                     const std::vector<Eigen::Vector4d>& ground_planes,
                                     const PinholeRadtanCamera& camera,
                                     const LaneOptions& o,
                                     LaneSummary* summary,
                                     int threads) {
  SEMROAD_CHECK(o.Check().empty()) << o.Check();
  SEMROAD_CHECK(ground_planes.size() == keyframes.size()) << "one ground plane per keyframe";
  LaneSummary local;
  LaneSummary& out = summary ? *summary : local;
  out = LaneSummary{};
  out.tracks = static_cast<int>(tracks.size());
  std::vector<LiftedTrack> lifted;
  for (const LaneTrack& t : tracks) {
    LiftedTrack l = Lift(t, keyframes, ground_planes, camera, o);
    if (l.points.size() >= 3) lifted.push_back(std::move(l));
  }
  // Every pair is judged (on `threads` threads, a row of pairs each); tracks are then joined pair
  // by pair, but never into a group that holds two tracks judged apart: a short track that
  // wanders between the same edges of a double line's two lines would join both into one.
  std::vector<std::vector<std::pair<int, ContourVerdict>>> judged(lifted.size());
  ParallelFor(static_cast<int>(lifted.size()), threads, [&](int i) {
    for (size_t j = i + 1; j < lifted.size(); ++j) {
      const ContourVerdict v = CompareContours(lifted[i], lifted[j], o);
      if (v != ContourVerdict::kUnrelated) judged[i].emplace_back(static_cast<int>(j), v);
    }
  });
  std::vector<std::pair<int, int>> same;
  std::vector<std::vector<int>> apart(lifted.size());
  for (size_t i = 0; i < lifted.size(); ++i) {
    for (const auto& [j, v] : judged[i]) {
      if (v == ContourVerdict::kSame) same.emplace_back(static_cast<int>(i), j);
      if (v == ContourVerdict::kApart) {
        apart[i].push_back(j);
        apart[j].push_back(static_cast<int>(i));
      }
    }
  }
  std::vector<int> parent(lifted.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::vector<int>> members(lifted.size());
  for (size_t i = 0; i < lifted.size(); ++i) members[i] = {static_cast<int>(i)};
  for (const auto& [i, j] : same) {
    const int ri = Find(parent, i), rj = Find(parent, j);
    if (ri == rj) continue;
    const bool conflict = std::any_of(members[rj].begin(), members[rj].end(), [&](int m) {
      return std::any_of(apart[m].begin(), apart[m].end(),
                         [&](int other) { return Find(parent, other) == ri; });
    });
    if (conflict) continue;
    parent[rj] = ri;
    members[ri].insert(members[ri].end(), members[rj].begin(), members[rj].end());
    members[rj].clear();
  }
  std::map<int, std::vector<const LiftedTrack*>> groups;  // ordered by their first track
  for (size_t i = 0; i < lifted.size(); ++i) groups[Find(parent, i)].push_back(&lifted[i]);

  // Each contour is fitted and associated on its own; the lanes keep the groups' order.
  std::vector<std::vector<const LiftedTrack*>> contours;
  for (auto& [root, members] : groups) contours.push_back(std::move(members));
  std::vector<std::optional<LaneLandmark>> fitted(contours.size());
  std::vector<LaneSummary> counts(contours.size());
  ParallelFor(static_cast<int>(contours.size()), threads, [&](int i) {
    fitted[i] = FitContour(contours[i], o, &counts[i]);
    if (fitted[i]) RefineAssociations(keyframes, camera, &*fitted[i]);
  });
  std::vector<LaneLandmark> lanes;
  for (size_t i = 0; i < contours.size(); ++i) {
    out.unassociated += counts[i].unassociated;
    out.ambiguous += counts[i].ambiguous;
    if (!fitted[i]) continue;
    out.samples += static_cast<int>(fitted[i]->samples.size());
    lanes.push_back(std::move(*fitted[i]));
  }
  out.lanes = static_cast<int>(lanes.size());
  return lanes;
}

// Pieces shorter than this are not kept (a spline of the map is at least a dash long).
constexpr double kMinPieceM = 2.0;

namespace {

// A sample's associated curve point seen from its keyframe: how far it lies from the sample's
// pixel (infinite when behind the camera) and how far ahead.
struct SampleView {
  double residual_px = 0.0, depth_m = 0.0;
};
SampleView ViewOfSample(const LaneLandmark& lane,
                        size_t j,
                        const std::vector<KeyframeState>& keyframes,
                        const PinholeRadtanCamera& camera) {
  const LaneSampleObservation& s = lane.samples[j];
  const KeyframeState& pose = keyframes[s.keyframe];
  const Eigen::Vector3d p_cam =
      pose.q_world_cam.conjugate() * (lane.spline.Position(lane.t[j]) - pose.p_world_cam);
  const std::optional<Eigen::Vector2d> pixel = camera.Project(p_cam);
  return {pixel ? (*pixel - s.pixel).norm() : std::numeric_limits<double>::infinity(), p_cam.z()};
}

}  // namespace

std::vector<LaneLandmark> CutToObserved(std::vector<LaneLandmark> lanes,
                                        const std::vector<KeyframeState>& keyframes,
                                        const PinholeRadtanCamera& camera,
                                        const LaneOptions& o,
                                        int* segments_cut) {
  std::vector<LaneLandmark> out;
  int cut = 0;
  for (const LaneLandmark& lane : lanes) {
    const CatmullRomSpline& spline = lane.spline;
    const int first = spline.first_segment(), last = spline.last_segment();
    // Only samples the adjusted curve explains hold their segment: where the adjustment gave up
    // on them (the Cauchy loss), the curve went where no paint was seen.
    std::vector<int> segment_of(lane.t.size()), held(last + 1, 0);
    std::vector<bool> explained(lane.t.size());
    for (size_t j = 0; j < lane.t.size(); ++j) {
      segment_of[j] = spline.Segment(lane.t[j]);
      const SampleView view = ViewOfSample(lane, j, keyframes, camera);
      explained[j] =
          view.residual_px <= o.max_held_residual_px && view.depth_m <= o.max_held_range_m;
      if (explained[j]) ++held[segment_of[j]];
    }
    const double spacing = spline.Length() / spline.num_segments();
    for (int k = first; k <= last;) {
      if (held[k] < o.min_samples_per_segment) {
        ++cut;
        ++k;
        continue;
      }
      int end = k;  // segments k .. end hold samples
      while (end + 1 <= last && held[end + 1] >= o.min_samples_per_segment) ++end;
      double t0 = end + 1.0, t1 = k;
      for (size_t j = 0; j < lane.t.size(); ++j) {
        if (!explained[j] || segment_of[j] < k || segment_of[j] > end) continue;
        t0 = std::min(t0, lane.t[j]);
        t1 = std::max(t1, lane.t[j]);
      }
      const double length = spline.ArcLength(t0, t1);
      if (length < kMinPieceM) {
        cut += end - k + 1;
        k = end + 1;
        continue;
      }
      LaneLandmark piece;
      piece.semantic_class = lane.semantic_class;
      piece.track_ids = lane.track_ids;
      piece.paint_left = lane.paint_left;
      piece.spline = SubSpline(spline, t0, t1, spacing);
      // Arc length from t0 to each knot of the original: it tells the piece's segment a sample
      // falls in (the knots are equally spaced), so its closest point is sought there alone.
      std::vector<double> to_knot(end + 2, 0.0);
      for (int i = k + 1; i <= end + 1; ++i)
        to_knot[i] = to_knot[i - 1] + spline.ArcLength(i == k + 1 ? t0 : i - 1, i);
      const CatmullRomSpline& cut_spline = piece.spline;
      for (size_t j = 0; j < lane.t.size(); ++j) {
        const double t = lane.t[j];
        if (t < t0 || t > t1) continue;
        const int segment = segment_of[j];
        const double along = segment == k ? spline.ArcLength(t0, t)
                                          : to_knot[segment] + spline.ArcLength(segment, t);
        const int guess = cut_spline.first_segment() +
                          std::min(cut_spline.num_segments() - 1,
                                   static_cast<int>(along / length * cut_spline.num_segments()));
        piece.samples.push_back(lane.samples[j]);
        piece.t.push_back(cut_spline
                              .ClosestPoint(spline.Position(t),
                                            std::max(cut_spline.first_segment(), guess - 1),
                                            std::min(cut_spline.last_segment(), guess + 1))
                              .t);
      }
      out.push_back(std::move(piece));
      k = end + 1;
    }
  }
  if (segments_cut) *segments_cut = cut;
  return out;
}

std::string LaneFactorOptions::Check() const {
  if (!(coplanar_sigma_m > 0.0)) return "coplanar_sigma_m must be > 0";
  if (!(near_plane_sigma_m >= 0.0)) return "near_plane_sigma_m must be >= 0";
  if (!(near_plane_ahead_m >= 0.0)) return "near_plane_ahead_m must be >= 0";
  return "";
}

int AddLaneFactors(const PinholeRadtanCamera& camera,
                   const LaneFactorOptions& options,
                   ceres::LossFunction* loss,
                   const std::function<double*(int)>& use_plane,
                   std::vector<KeyframeState>* keyframes,
                   std::vector<LaneLandmark>* lanes,
                   ceres::Problem* problem) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  int added = 0;
  for (LaneLandmark& lane : *lanes) {
    std::vector<Eigen::Vector3d>& c = lane.spline.mutable_control();
    const double tension = lane.spline.tension();
    for (size_t j = 0; j < lane.samples.size(); ++j) {
      const LaneSampleObservation& s = lane.samples[j];
      const int k = lane.spline.Segment(lane.t[j]);
      KeyframeState& pose = (*keyframes)[s.keyframe];
      double* q = pose.q_world_cam.coeffs().data();
      double* p = pose.p_world_cam.data();
      double* t = &lane.t[j];
      problem->AddResidualBlock(
          SplineObservationFactor::Create(s.pixel, s.sigma_px, k, tension, camera), loss, q, p,
          c[k - 2].data(), c[k - 1].data(), c[k].data(), c[k + 1].data(), t);
      problem->AddResidualBlock(SplineCoplanarFactor::Create(k, tension, options.coplanar_sigma_m),
                                loss, use_plane(s.keyframe), q, p, c[k - 2].data(), c[k - 1].data(),
                                c[k].data(), c[k + 1].data(), t);
      if (options.near_plane_sigma_m > 0.0) {
        const int n = NearestKeyframeAhead(*keyframes, s.keyframe, lane.spline.Position(*t),
                                           options.near_plane_ahead_m);
        KeyframeState& near = (*keyframes)[n];
        problem->AddResidualBlock(
            SplineCoplanarFactor::Create(k, tension, options.near_plane_sigma_m), loss,
            use_plane(n), near.q_world_cam.coeffs().data(), near.p_world_cam.data(),
            c[k - 2].data(), c[k - 1].data(), c[k].data(), c[k + 1].data(), t);
      }
      problem->SetParameterLowerBound(t, 0, k);
      problem->SetParameterUpperBound(t, 0, k + 1.0);
      ++added;
    }
    // The shape terms at the spacing the fit chose.
    double spacing = 0.0;
    for (size_t k = 2; k + 1 < c.size(); ++k) spacing += (c[k] - c[k - 1]).norm();
    spacing /= std::max<size_t>(1, c.size() - 3);
    if (spacing > 0.0) AddSplineShapePriors(spacing, spacing, &c, problem);
  }
  return added;
}

}  // namespace semroad
