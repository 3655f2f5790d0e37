#include "core/tracking/frame_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/common/check.h"
#include "core/geometry/hungarian.h"
#include "core/geometry/polyline.h"
#include "core/tracking/ground_reprojection.h"

namespace semroad {
namespace {

constexpr double kNoMatch = std::numeric_limits<double>::infinity();

double Length(const std::vector<Eigen::Vector2d>& line) {
  double length = 0.0;
  for (size_t i = 0; i + 1 < line.size(); ++i) length += (line[i + 1] - line[i]).norm();
  return length;
}

struct Box {
  Eigen::Vector2d lo, hi;
};
Box BoundsOf(const std::vector<Eigen::Vector2d>& points) {
  Box b{points.front(), points.front()};
  for (const Eigen::Vector2d& p : points) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

// A polyline's segments binned in square cells as wide as the band: a point's distance to the
// line, when under the width, is found among the segments of its cell and the eight around it
// (the nearest point lies within one cell). Farther points get a distance of at least the width.
class NearSegments {
 public:
  NearSegments(const std::vector<Eigen::Vector2d>& line, double cell) : line_(line), cell_(cell) {
    const Box b = BoundsOf(line);
    lo_ = b.lo;
    cols_ = static_cast<int>((b.hi.x() - lo_.x()) / cell_) + 1;
    rows_ = static_cast<int>((b.hi.y() - lo_.y()) / cell_) + 1;
    cells_.resize(static_cast<size_t>(cols_) * rows_);
    for (size_t i = 0; i < std::max<size_t>(1, line.size() - 1); ++i) {
      const Box s = BoundsOf({line[i], line[std::min(i + 1, line.size() - 1)]});
      const Eigen::Vector2i from = Cell(s.lo), to = Cell(s.hi);
      for (int y = from.y(); y <= to.y(); ++y) {
        for (int x = from.x(); x <= to.x(); ++x) cells_[y * cols_ + x].push_back(i);
      }
    }
  }

  double Distance(const Eigen::Vector2d& p) const {
    double best = kNoMatch;
    const Eigen::Vector2i c = Cell(p);
    for (int y = std::max(0, c.y() - 1); y <= std::min(rows_ - 1, c.y() + 1); ++y) {
      for (int x = std::max(0, c.x() - 1); x <= std::min(cols_ - 1, c.x() + 1); ++x) {
        for (size_t i : cells_[y * cols_ + x]) {
          best = std::min(best,
                          SegmentDistance(p, line_[i], line_[std::min(i + 1, line_.size() - 1)]));
        }
      }
    }
    return best;
  }

 private:
  Eigen::Vector2i Cell(const Eigen::Vector2d& p) const {
    // Clamped a cell beyond the grid: far points then find nothing within the width anyway.
    const auto index = [&](double v, int n) {
      return static_cast<int>(std::clamp(std::floor(v / cell_), -2.0, n + 1.0));
    };
    return {index(p.x() - lo_.x(), cols_), index(p.y() - lo_.y(), rows_)};
  }

  const std::vector<Eigen::Vector2d>& line_;
  double cell_;
  Eigen::Vector2d lo_;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<size_t>> cells_;
};

// The overlap of `line`'s band with the other's, integrated along `line`: at each sample the two
// bands (both `width` wide) share max(0, width - d) across, d the distance between centre lines.
double BandOverlap(const std::vector<Eigen::Vector2d>& line,
                   const std::vector<Eigen::Vector2d>& other,
                   double width) {
  constexpr double kStepPx = 2.0;
  const NearSegments near(other, width);
  double overlap = 0.0;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d d = line[i + 1] - line[i];
    const double len = d.norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / kStepPx)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = line[i] + (k + 0.5) / n * d;
      overlap += std::max(0.0, width - near.Distance(p)) * len / n;
    }
  }
  return overlap;
}

std::vector<Eigen::Vector2d> KeypointPixels(const ObjectDetection& o) {
  std::vector<Eigen::Vector2d> pixels;
  for (const KeypointDetection& k : o.keypoints) pixels.push_back(k.pixel);
  return pixels;
}

std::vector<Eigen::Vector2d> BoxCorners(const std::array<double, 4>& b) {
  return {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
}

// The polygon of a ground sign: its keypoints, or its box when they span no area.
std::vector<Eigen::Vector2d> GroundPolygon(const ObjectDetection& o) {
  return o.keypoints.size() >= 3 ? KeypointPixels(o) : BoxCorners(o.box);
}

void FitBoxToKeypoints(ObjectDetection* o, const std::array<double, 4>& old_box) {
  // The box keeps its margins around the keypoints it had.
  const Box kp = BoundsOf(KeypointPixels(*o));
  const double margin_u =
      std::max(0.0, 0.5 * ((old_box[2] - old_box[0]) - (kp.hi.x() - kp.lo.x())));
  const double margin_v =
      std::max(0.0, 0.5 * ((old_box[3] - old_box[1]) - (kp.hi.y() - kp.lo.y())));
  o->box = {kp.lo.x() - margin_u, kp.lo.y() - margin_v, kp.hi.x() + margin_u, kp.hi.y() + margin_v};
}

// Mean distance of the keypoints two objects share by index; kNoMatch when they share none.
double KeypointDistance(const std::vector<KeypointDetection>& a,
                        const std::vector<KeypointDetection>& b) {
  double sum = 0.0;
  int n = 0;
  for (const KeypointDetection& ka : a) {
    for (const KeypointDetection& kb : b) {
      if (ka.index != kb.index) continue;
      sum += (ka.pixel - kb.pixel).norm();
      ++n;
    }
  }
  return n > 0 ? sum / n : kNoMatch;
}

// The near and the far end of a dash share their corners' indices: an end never matches the
// other kind.
double CornerPairDistance(const LaneCornerPair& a, const LaneCornerPair& b) {
  if (a.NearEnd() != b.NearEnd()) return kNoMatch;
  return KeypointDistance({a.corners[0], a.corners[1]}, {b.corners[0], b.corners[1]});
}

// Matches tracks (rows) with detections (columns) under `cost` (kNoMatch: impossible), gating
// at `reject_cost`; returns each track's detection or -1.
std::vector<int> Assign(Eigen::MatrixXd cost, double reject_cost) {
  if (cost.rows() == 0 || cost.cols() == 0) return std::vector<int>(cost.rows(), -1);
  // The solver needs finite costs; anything at or beyond the gate is rejected anyway.
  cost = cost.unaryExpr([&](double c) { return std::isfinite(c) ? c : 2.0 * reject_cost + 1.0; });
  return SolveAssignment(cost, reject_cost);
}

// Leaves unmatched the pairs another candidate nearly ties with: in a row of dashes far away,
// a corner that was missed must not hand its track to the next dash's corner a few pixels on.
void RejectAmbiguous(const Eigen::MatrixXd& cost, double ratio, std::vector<int>* assignment) {
  for (Eigen::Index t = 0; t < cost.rows(); ++t) {
    const int d = (*assignment)[t];
    if (d < 0) continue;
    for (Eigen::Index other = 0; other < cost.cols(); ++other) {
      if (other != d && cost(t, d) >= ratio * cost(t, other)) (*assignment)[t] = -1;
    }
    for (Eigen::Index other = 0; other < cost.rows(); ++other) {
      if (other != t && cost(t, d) >= ratio * cost(other, d)) (*assignment)[t] = -1;
    }
  }
}

// Updates matched tracks, counts misses, drops tracks that waited too long and starts tracks for
// unmatched detections. Track types hold `id`, `last` and `missed`.
template <typename Track, typename Detection>
void UpdateTracks(const std::vector<int>& assignment,
                  int max_missed,
                  int* next_id,
                  std::vector<Detection>* detections,
                  std::vector<Track>* tracks,
                  const std::vector<bool>& start_no_track = {}) {
  std::vector<bool> taken(detections->size(), false);
  std::vector<Track> kept;
  for (size_t t = 0; t < tracks->size(); ++t) {
    Track track = (*tracks)[t];
    if (assignment[t] >= 0) {
      Detection& d = (*detections)[assignment[t]];
      d.track_id = track.id;
      track.last = d;
      track.missed = 0;
      taken[assignment[t]] = true;
    } else if (++track.missed > max_missed) {
      continue;
    }
    kept.push_back(track);
  }
  for (size_t d = 0; d < detections->size(); ++d) {
    if (taken[d] || (d < start_no_track.size() && start_no_track[d])) continue;
    Detection& detection = (*detections)[d];
    detection.track_id = (*next_id)++;
    kept.push_back(Track{detection.track_id, detection, 0});
  }
  *tracks = std::move(kept);
}

}  // namespace

std::string TrackerOptions::Check() const {
  if (!(min_iou > 0.0 && min_iou < 1.0)) return "min_iou must be in (0, 1)";
  if (!(max_keypoint_px > 0.0)) return "max_keypoint_px must be > 0";
  if (!(lane_width_px > 0.0)) return "lane_width_px must be > 0";
  if (max_missed_frames < 0) return "max_missed_frames must be >= 0";
  if (!(ambiguity_ratio > 0.0 && ambiguity_ratio <= 1.0))
    return "ambiguity_ratio must be in (0, 1]";
  if (klt_window_px < 5 || klt_window_px % 2 == 0) return "klt_window_px must be odd and >= 5";
  if (klt_pyramid_levels < 0) return "klt_pyramid_levels must be >= 0";
  if (!(klt_max_error > 0.0)) return "klt_max_error must be > 0";
  if (!(klt_max_round_trip_px >= 0.0)) return "klt_max_round_trip_px must be >= 0";
  if (max_points < 0 || min_points < 0 || min_points > max_points)
    return "need 0 <= min_points <= max_points";
  if (!(point_quality > 0.0 && point_quality < 1.0)) return "point_quality must be in (0, 1)";
  if (!(point_min_distance_px > 0.0)) return "point_min_distance_px must be > 0";
  if (points_per_object < 0) return "points_per_object must be >= 0";
  return "";
}

GroundPlane GroundPlaneFromExtrinsics(const SE3& T_body_cam) {
  const SE3 T_cam_body = Inverse(T_body_cam);
  return GroundPlane::FromNormalPoint(T_cam_body.linear() * Eigen::Vector3d::UnitZ(),
                                      T_cam_body.translation());
}

double PolylineIou(const std::vector<Eigen::Vector2d>& a,
                   const std::vector<Eigen::Vector2d>& b,
                   double width_px) {
  if (a.empty() || b.empty()) return 0.0;
  const Box ba = BoundsOf(a), bb = BoundsOf(b);
  if ((ba.lo.array() > bb.hi.array() + width_px).any() ||
      (bb.lo.array() > ba.hi.array() + width_px).any())
    return 0.0;
  // A band of length L and width w has area w L; the overlap is measured along both centre
  // lines and averaged, which makes the IoU symmetric.
  const double inter = 0.5 * (BandOverlap(a, b, width_px) + BandOverlap(b, a, width_px));
  const double uni = width_px * (Length(a) + Length(b)) - inter;
  return uni > 0.0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

double ConvexIou(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  const auto hull = [](const std::vector<Eigen::Vector2d>& points) {
    std::vector<cv::Point2f> cv_points, h;
    for (const Eigen::Vector2d& p : points)
      cv_points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    if (cv_points.size() >= 3) cv::convexHull(cv_points, h);
    return h;
  };
  const std::vector<cv::Point2f> ha = hull(a), hb = hull(b);
  if (ha.size() < 3 || hb.size() < 3) return 0.0;
  std::vector<cv::Point2f> inter;
  const double area_inter = cv::intersectConvexConvex(ha, hb, inter, true);
  const double uni = cv::contourArea(ha) + cv::contourArea(hb) - area_inter;
  return uni > 0.0 ? std::max(0.0, area_inter) / uni : 0.0;
}

FrameTracker::FrameTracker(const PinholeRadtanCamera& camera,
                           const GroundPlane& G_cam,
                           const TrackerOptions& options)
    : camera_(camera), G_cam_(G_cam), options_(options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
}

std::vector<Eigen::Vector2d> FrameTracker::MoveOnGround(const std::vector<Eigen::Vector2d>& pixels,
                                                        const SE3& T_cam_prevcam) const {
  std::vector<Eigen::Vector2d> moved;
  for (const Eigen::Vector2d& p : pixels) {
    const auto q = ReprojectGroundPixel(camera_, G_cam_, T_cam_prevcam, p);
    if (q) moved.push_back(*q);
  }
  return moved;
}

void FrameTracker::PredictGround(const SE3& T_cam_prevcam) {
  // Eq. 1: ground signs, lane samples and dash corners move through the ground plane.
  std::vector<ObjectTrack> objects;
  for (ObjectTrack& t : objects_) {
    if (!IsGroundClass(t.last.semantic_class)) {
      objects.push_back(t);
      continue;
    }
    std::vector<KeypointDetection> moved;
    for (const KeypointDetection& k : t.last.keypoints) {
      const auto q = ReprojectGroundPixel(camera_, G_cam_, T_cam_prevcam, k.pixel);
      if (!q) continue;
      moved.push_back(k);
      moved.back().pixel = *q;
    }
    if (moved.empty()) continue;  // behind the camera now
    const auto old_box = t.last.box;
    t.last.keypoints = std::move(moved);
    FitBoxToKeypoints(&t.last, old_box);
    objects.push_back(t);
  }
  objects_ = std::move(objects);

  std::vector<LaneTrack> lanes;
  for (LaneTrack& t : lanes_) {
    std::vector<Eigen::Vector2d> moved;
    for (const Eigen::Vector2d& p : MoveOnGround(t.last.samples, T_cam_prevcam)) {
      if (camera_.InImage(p, -options_.lane_width_px)) moved.push_back(p);
    }
    if (moved.size() < 2) continue;
    t.last.samples = std::move(moved);
    lanes.push_back(t);
  }
  lanes_ = std::move(lanes);

  std::vector<CornerTrack> corners;
  for (CornerTrack& t : corners_) {
    bool ok = true;
    for (KeypointDetection& k : t.last.corners) {
      const auto q = ReprojectGroundPixel(camera_, G_cam_, T_cam_prevcam, k.pixel);
      ok = ok && q.has_value();
      if (q) k.pixel = *q;
    }
    if (ok) corners.push_back(t);
  }
  corners_ = std::move(corners);
}

void FrameTracker::PredictWithFlow(const cv::Mat& gray) {
  // One Lucas-Kanade pass for the pole keypoints and the GFTT corners, on one pyramid each.
  std::vector<cv::Mat> pyramid;
  const cv::Size window(options_.klt_window_px, options_.klt_window_px);
  cv::buildOpticalFlowPyramid(gray, pyramid, window, options_.klt_pyramid_levels);
  std::vector<cv::Point2f> from;
  for (const ObjectTrack& t : objects_) {
    if (IsGroundClass(t.last.semantic_class)) continue;
    for (const KeypointDetection& k : t.last.keypoints)
      from.emplace_back(static_cast<float>(k.pixel.x()), static_cast<float>(k.pixel.y()));
  }
  const size_t first_point = from.size();
  for (const TrackedPoint& p : points_)
    from.emplace_back(static_cast<float>(p.pixel.x()), static_cast<float>(p.pixel.y()));
  std::vector<cv::Point2f> to;
  std::vector<uchar> status;
  std::vector<float> error;
  if (!from.empty() && !prev_pyramid_.empty()) {
    cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid, from, to, status, error, window,
                             options_.klt_pyramid_levels);
  } else {
    status.assign(from.size(), 0);
    to = from;
    error.assign(from.size(), 0.0f);
  }
  const auto followed = [&](size_t i) {
    return status[i] && error[i] < options_.klt_max_error &&
           camera_.InImage(Eigen::Vector2d(to[i].x, to[i].y));
  };

  size_t i = 0;
  std::vector<ObjectTrack> objects;
  for (ObjectTrack& t : objects_) {
    if (IsGroundClass(t.last.semantic_class)) {
      objects.push_back(t);
      continue;
    }
    // Keypoints the flow lost move with the mean flow of those it followed.
    Eigen::Vector2d mean_flow = Eigen::Vector2d::Zero();
    int n = 0;
    for (size_t k = 0; k < t.last.keypoints.size(); ++k) {
      if (!followed(i + k)) continue;
      mean_flow += Eigen::Vector2d(to[i + k].x - from[i + k].x, to[i + k].y - from[i + k].y);
      ++n;
    }
    if (n > 0) {
      mean_flow /= n;
      for (size_t k = 0; k < t.last.keypoints.size(); ++k) {
        Eigen::Vector2d& p = t.last.keypoints[k].pixel;
        p = followed(i + k) ? Eigen::Vector2d(to[i + k].x, to[i + k].y) : p + mean_flow;
      }
      for (int c = 0; c < 4; ++c) t.last.box[c] += mean_flow[c % 2];
      objects.push_back(t);
    }
    i += t.last.keypoints.size();
  }
  objects_ = std::move(objects);

  // A corner is kept when the flow back from where it went returns to where it was: on an edge
  // or a silhouette, the window slides and the way back differs.
  std::vector<cv::Point2f> ahead(to.begin() + first_point, to.end()), back;
  std::vector<uchar> back_status;
  if (options_.klt_max_round_trip_px > 0.0 && !ahead.empty() && !prev_pyramid_.empty()) {
    std::vector<float> back_error;
    cv::calcOpticalFlowPyrLK(pyramid, prev_pyramid_, ahead, back, back_status, back_error, window,
                             options_.klt_pyramid_levels);
  }
  const auto returned = [&](size_t p) {
    if (back.empty()) return true;
    const cv::Point2f d = back[p] - from[first_point + p];
    return back_status[p] && std::hypot(d.x, d.y) <= options_.klt_max_round_trip_px;
  };
  std::vector<TrackedPoint> points;
  for (size_t p = 0; p < points_.size(); ++p) {
    if (followed(first_point + p) && returned(p))
      points.push_back({points_[p].track_id, {to[first_point + p].x, to[first_point + p].y}});
  }
  points_ = std::move(points);
  prev_pyramid_ = std::move(pyramid);
}

void FrameTracker::AssociateObjects(std::vector<ObjectDetection>* detections) {
  // Instance-wise by polygon IoU (ground signs: the keypoints' hull; poles: the box moved by the
  // flow) and pixel-wise by keypoint distance, within a class.
  const size_t nt = objects_.size(), nd = detections->size();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(nt, nd, kNoMatch);
  // Both gates map to the same reject cost 1: 1 - IoU over 1 - min_iou, the distance over
  // max_keypoint_px.
  for (size_t t = 0; t < nt; ++t) {
    const ObjectDetection& track = objects_[t].last;
    for (size_t d = 0; d < nd; ++d) {
      const ObjectDetection& det = (*detections)[d];
      if (det.semantic_class != track.semantic_class) continue;
      // Either gate admits a pair: the IoU decides for large objects, the keypoint distance
      // for small and far ones whose polygons a pixel of noise moves off each other.
      const double by_pixels =
          KeypointDistance(track.keypoints, det.keypoints) / options_.max_keypoint_px;
      const double by_iou = IsGroundClass(det.semantic_class)
                                ? (1.0 - ConvexIou(GroundPolygon(track), GroundPolygon(det))) /
                                      (1.0 - options_.min_iou)
                                : (1.0 - ConvexIou(BoxCorners(track.box), BoxCorners(det.box))) /
                                      (1.0 - options_.min_iou);
      cost(t, d) = std::min(by_pixels, by_iou);
    }
  }
  UpdateTracks(Assign(cost, 1.0), options_.max_missed_frames, &next_id_, detections, &objects_);
}

void FrameTracker::AssociateLanes(std::vector<LaneDetection>* detections) {
  const size_t nt = lanes_.size(), nd = detections->size();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(nt, nd, kNoMatch);
  for (size_t t = 0; t < nt; ++t) {
    for (size_t d = 0; d < nd; ++d) {
      if ((*detections)[d].semantic_class != lanes_[t].last.semantic_class) continue;
      cost(t, d) = 1.0 - PolylineIou(lanes_[t].last.samples, (*detections)[d].samples,
                                     options_.lane_width_px);
    }
  }
  UpdateTracks(Assign(cost, 1.0 - options_.min_iou), options_.max_missed_frames, &next_id_,
               detections, &lanes_);
}

void FrameTracker::AssociateCorners(std::vector<LaneCornerPair>* detections) {
  const size_t nt = corners_.size(), nd = detections->size();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(nt, nd, kNoMatch);
  for (size_t t = 0; t < nt; ++t) {
    const LaneCornerPair& track = corners_[t].last;
    for (size_t d = 0; d < nd; ++d) {
      cost(t, d) = CornerPairDistance(track, (*detections)[d]);
    }
  }
  std::vector<int> assignment = Assign(cost, options_.max_keypoint_px);
  RejectAmbiguous(cost, options_.ambiguity_ratio, &assignment);
  // A detection with another within the gate starts no track: far off, where a line's dashes
  // crowd into a few pixels, such a track would be matched to the next dash's corners once it
  // missed its own (its detections stay, untracked).
  std::vector<bool> crowded(nd, false);
  for (size_t a = 0; a < nd && options_.skip_crowded_corners; ++a) {
    for (size_t b = a + 1; b < nd; ++b) {
      if (CornerPairDistance((*detections)[a], (*detections)[b]) < options_.max_keypoint_px)
        crowded[a] = crowded[b] = true;
    }
  }
  UpdateTracks(assignment, options_.max_missed_frames, &next_id_, detections, &corners_, crowded);
}

void FrameTracker::AddCorners(const cv::Mat& gray,
                              const cv::Rect& region,
                              int wanted,
                              const cv::Mat& region_mask) {
  const cv::Rect roi = region & cv::Rect(0, 0, gray.cols, gray.rows);
  if (wanted <= 0 || roi.width < 3 || roi.height < 3) return;
  cv::Mat mask =
      region_mask.empty()
          ? cv::Mat(roi.size(), CV_8U, cv::Scalar(255))
          : region_mask(cv::Rect(roi.x - region.x, roi.y - region.y, roi.width, roi.height))
                .clone();
  for (const TrackedPoint& p : points_) {
    cv::circle(mask,
               cv::Point(static_cast<int>(std::lround(p.pixel.x())) - roi.x,
                         static_cast<int>(std::lround(p.pixel.y())) - roi.y),
               static_cast<int>(options_.point_min_distance_px), cv::Scalar(0), cv::FILLED);
  }
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray(roi), corners, wanted, options_.point_quality,
                          options_.point_min_distance_px, mask);
  for (const cv::Point2f& c : corners) points_.push_back({next_id_++, {c.x + roi.x, c.y + roi.y}});
}

cv::Mat ObjectMask(const ObjectDetection& o, const cv::Rect& box) {
  // The object itself rather than its box, which is mostly the background beside a pole: its
  // skeleton (base, top, then the lamp head, panel or signal head: sim/world/keypoints.h) drawn
  // as wide as the pole looks, and the hull of what it carries.
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  const int width = std::max(5, static_cast<int>(0.05 * box.height));
  std::vector<cv::Point> skeleton, carried;
  for (const KeypointDetection& k : o.keypoints) {
    const cv::Point p(static_cast<int>(std::lround(k.pixel.x())) - box.x,
                      static_cast<int>(std::lround(k.pixel.y())) - box.y);
    if (k.index <= 2) skeleton.push_back(p);
    if (k.index >= 2) carried.push_back(p);
    cv::circle(mask, p, width, cv::Scalar(255), cv::FILLED);
  }
  for (size_t i = 0; i + 1 < skeleton.size(); ++i)
    cv::line(mask, skeleton[i], skeleton[i + 1], cv::Scalar(255), width);
  if (carried.size() >= 3) {
    std::vector<cv::Point> hull;
    cv::convexHull(carried, hull);
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
    cv::polylines(mask, hull, true, cv::Scalar(255), width);
  }
  return mask;
}

void FrameTracker::TrackPoints(const cv::Mat& gray,
                               const std::vector<ObjectDetection>& objects,
                               std::vector<TrackedPoint>* out) {
  if (options_.points_per_object > 0) {
    for (const ObjectDetection& o : objects) {
      if (!IsPoleClass(o.semantic_class)) continue;
      const cv::Rect box(
          cv::Point(static_cast<int>(std::floor(o.box[0])), static_cast<int>(std::floor(o.box[1]))),
          cv::Point(static_cast<int>(std::ceil(o.box[2])) + 1,
                    static_cast<int>(std::ceil(o.box[3])) + 1));
      if (box.width < 3 || box.height < 3) continue;
      const cv::Mat mask = ObjectMask(o, box);
      const int inside = static_cast<int>(
          std::count_if(points_.begin(), points_.end(), [&](const TrackedPoint& p) {
            const cv::Point q(static_cast<int>(p.pixel.x()), static_cast<int>(p.pixel.y()));
            return box.contains(q) && mask.at<uint8_t>(q - box.tl()) > 0;
          }));
      AddCorners(gray, box,
                 std::min(options_.points_per_object - inside,
                          options_.max_points - static_cast<int>(points_.size())),
                 mask);
    }
  } else if (static_cast<int>(points_.size()) < options_.min_points) {
    AddCorners(gray, cv::Rect(0, 0, gray.cols, gray.rows),
               options_.max_points - static_cast<int>(points_.size()), cv::Mat());
  }
  *out = points_;
}

TrackedFrame FrameTracker::Track(const cv::Mat& image,
                                 FrameDetections detections,
                                 const SE3& T_cam_prevcam) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  SEMROAD_CHECK(gray.type() == CV_8U) << "the tracker needs an 8-bit image";
  if (!first_) PredictGround(T_cam_prevcam);
  PredictWithFlow(gray);
  first_ = false;
  AssociateObjects(&detections.objects);
  AssociateLanes(&detections.lanes);
  AssociateCorners(&detections.corner_pairs);
  TrackedFrame out;
  TrackPoints(gray, detections.objects, &out.points);
  out.detections = std::move(detections);
  return out;
}

}  // namespace semroad
