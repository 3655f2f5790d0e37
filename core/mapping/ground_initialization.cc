#include "core/mapping/ground_initialization.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/common/check.h"
#include "core/estimation/manifolds.h"
#include "core/tracking/frame_tracker.h"
#include "core/tracking/ground_reprojection.h"

namespace semroad {
namespace {

/// The least-squares plane of points in a camera frame, its normal on the side of `up`, and the
/// smaller standard deviation of the points within it (how far from collinear they are).
struct FittedPlane {
  GroundPlane plane;
  double in_plane_spread_m = 0.0;
};

FittedPlane FitPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up) {
  const PointsPlane fit = FitPlaneToPoints(points);
  const Eigen::Vector3d normal = fit.normal.dot(up) < 0.0 ? -fit.normal : fit.normal;
  return {GroundPlane::FromNormalPoint(normal, fit.centroid),
          std::sqrt(std::max(fit.variances_m2[1], 0.0))};
}

/// Whether a fitted plane is near enough to the extrinsics' road plane to be believed.
bool Plausible(const GroundPlane& fitted,
               const GroundPlane& extrinsic,
               const GroundInitOptions& o) {
  const double tilt_deg =
      std::acos(std::clamp(fitted.Normal().dot(extrinsic.Normal()), -1.0, 1.0)) * 180.0 / M_PI;
  return tilt_deg <= o.max_tilt_deg &&
         std::abs(fitted.d_m - extrinsic.d_m) <= o.max_offset_change_m;
}

bool InDepthRange(const Eigen::Vector3d& p_cam, const GroundInitOptions& o) {
  return p_cam.z() >= o.min_depth_m && p_cam.z() <= o.max_depth_m;
}

/// Keyframe k's triangulated ground-sign points (and dash corners) in its camera.
std::vector<std::vector<Eigen::Vector3d>> GroundPointsByKeyframe(
    const std::vector<KeyframeState>& keyframes,
    const std::vector<SemanticLandmark>& landmarks,
    const GroundInitOptions& options) {
  std::vector<std::vector<Eigen::Vector3d>> out(keyframes.size());
  const double max_variance = options.max_point_sigma_m * options.max_point_sigma_m;
  for (const SemanticLandmark& l : landmarks) {
    if (!l.triangulated || !l.OnGround()) continue;
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.covariance).eigenvalues()[2] >
        max_variance)
      continue;
    const Eigen::Vector3d p_world = l.PointInWorld(keyframes);
    for (const KeypointObservation& o : l.observations) {
      const Eigen::Vector3d p_cam = Inverse(keyframes[o.keyframe].T_world_cam()) * p_world;
      if (InDepthRange(p_cam, options)) out[o.keyframe].push_back(p_cam);
    }
  }
  return out;
}

/// The road plane of keyframe `a` from its road corners matched into `b`: the matches RANSAC
/// keeps as one plane's homography, then the plane whose homography H = R - t m^T (m = n / d,
/// the poses' R and t) carries them best, in least squares on x_b x (H r_a) = 0, linear in m.
/// Triangulating each match and fitting points would let the far ones, whose depth is least
/// certain, weigh most.
std::optional<GroundPlane> RoadPlane(const KeyframeState& a,
                                     const KeyframeState& b,
                                     const RoadMatches& matches,
                                     const PinholeRadtanCamera& camera,
                                     const GroundPlane& prior,
                                     const GroundInitOptions& options) {
  if (static_cast<int>(matches.pixels_a.size()) < options.min_inliers) return std::nullopt;
  std::vector<Eigen::Vector3d> rays_a, rays_b;
  std::vector<cv::Point2f> normalized_a, normalized_b;
  for (size_t i = 0; i < matches.pixels_a.size(); ++i) {
    rays_a.push_back(camera.Unproject(matches.pixels_a[i]));
    rays_b.push_back(camera.Unproject(matches.pixels_b[i]));
    normalized_a.emplace_back(static_cast<float>(rays_a[i].x()), static_cast<float>(rays_a[i].y()));
    normalized_b.emplace_back(static_cast<float>(rays_b[i].x()), static_cast<float>(rays_b[i].y()));
  }
  cv::Mat inliers;
  // On normalized image coordinates: the threshold in pixels over the focal length. OpenCV's
  // RANSAC seeds its generator the same on every call.
  cv::findHomography(normalized_a, normalized_b, cv::RANSAC, options.ransac_px / camera.fx, inliers,
                     2000, 0.995);
  if (inliers.empty()) return std::nullopt;
  const SE3 T_b_a = Inverse(b.T_world_cam()) * a.T_world_cam();
  const Eigen::Matrix3d R = T_b_a.linear();
  const Eigen::Vector3d t = T_b_a.translation();
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  double btb = 0.0;
  int used = 0;
  for (size_t i = 0; i < rays_a.size(); ++i) {
    if (!inliers.at<uint8_t>(static_cast<int>(i))) continue;
    const std::optional<double> depth = prior.IntersectRay(Eigen::Vector3d::Zero(), rays_a[i]);
    if (!depth || !InDepthRange(*depth * rays_a[i], options)) continue;
    // x_b x (R r_a) = (x_b x t) r_a^T m.
    const Eigen::Matrix3d A = rays_b[i].cross(t) * rays_a[i].transpose();
    const Eigen::Vector3d rhs = rays_b[i].cross(R * rays_a[i]);
    AtA += A.transpose() * A;
    Atb += A.transpose() * rhs;
    btb += rhs.squaredNorm();
    ++used;
  }
  if (used < options.min_inliers) return std::nullopt;
  const Eigen::Vector3d m = AtA.ldlt().solve(Atb);
  if (!m.allFinite() || m.norm() < 1e-6) return std::nullopt;
  // How certain the tilt is: m's covariance from the residuals (two equations a match), across
  // its direction, over its length.
  const double residual2 = std::max(m.dot(AtA * m) - 2.0 * m.dot(Atb) + btb, 0.0);
  const Eigen::Matrix3d covariance = residual2 / (2.0 * used - 3.0) * AtA.inverse();
  const Eigen::Vector3d n = m.normalized();
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
  const double tilt_sigma_deg =
      std::sqrt(
          std::max(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(across * covariance * across)
                       .eigenvalues()[2],
                   0.0)) /
      m.norm() * 180.0 / M_PI;
  if (tilt_sigma_deg > options.max_tilt_sigma_deg) return std::nullopt;
  return GroundPlane::FromNormalOffset(m, 1.0);  // m^T x + 1 = 0
}

/// Where the road of image a lies in image b, per pixel of `rect` (of a), through the plane:
/// exact on a coarse grid, bilinear between. Pixels whose ray misses the road, or meets it
/// outside the options' depth range, are (-1, -1).
void RoadWarp(const PinholeRadtanCamera& camera,
              const GroundPlane& road,
              const SE3& T_b_a,
              const cv::Rect& rect,
              const GroundInitOptions& options,
              cv::Mat* map_x,
              cv::Mat* map_y) {
  const int grid_px = options.warp_grid_px;
  const int nx = (rect.width + grid_px - 1) / grid_px + 1;
  const int ny = (rect.height + grid_px - 1) / grid_px + 1;
  cv::Mat grid(ny, nx, CV_32FC2);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d pixel(rect.x + i * grid_px, rect.y + j * grid_px);
      const Eigen::Vector3d ray = camera.Unproject(pixel);
      const std::optional<double> depth = road.IntersectRay(Eigen::Vector3d::Zero(), ray);
      std::optional<Eigen::Vector2d> p;
      if (depth && InDepthRange(*depth * ray, options))
        p = ReprojectGroundPixel(camera, road, T_b_a, pixel);
      grid.at<cv::Vec2f>(j, i) =
          p ? cv::Vec2f(static_cast<float>(p->x()), static_cast<float>(p->y()))
            : cv::Vec2f(-1e6f, -1e6f);
    }
  }
  *map_x = cv::Mat(rect.size(), CV_32F);
  *map_y = cv::Mat(rect.size(), CV_32F);
  const auto on_road = [&](int j, int i) { return grid.at<cv::Vec2f>(j, i)[0] > -1e5f; };
  for (int y = 0; y < rect.height; ++y) {
    const int j = y / grid_px;
    const float fy = static_cast<float>(y - j * grid_px) / static_cast<float>(grid_px);
    for (int x = 0; x < rect.width; ++x) {
      const int i = x / grid_px;
      const float fx = static_cast<float>(x - i * grid_px) / static_cast<float>(grid_px);
      // A cell with a corner off the road (beyond the depth range, above the horizon) is none.
      if (!(on_road(j, i) && on_road(j, i + 1) && on_road(j + 1, i) && on_road(j + 1, i + 1))) {
        map_x->at<float>(y, x) = map_y->at<float>(y, x) = -1.0f;
        continue;
      }
      const cv::Vec2f v =
          (1 - fy) * ((1 - fx) * grid.at<cv::Vec2f>(j, i) + fx * grid.at<cv::Vec2f>(j, i + 1)) +
          fy * ((1 - fx) * grid.at<cv::Vec2f>(j + 1, i) + fx * grid.at<cv::Vec2f>(j + 1, i + 1));
      map_x->at<float>(y, x) = v[0];
      map_y->at<float>(y, x) = v[1];
    }
  }
}

cv::Point Pixel(const Eigen::Vector2d& p) { return cv::Point(cvRound(p.x()), cvRound(p.y())); }

/// The warp's value at a sub-pixel position of its rectangle, bilinear; empty off the road.
std::optional<Eigen::Vector2d> WarpAt(const cv::Mat& map_x,
                                      const cv::Mat& map_y,
                                      const cv::Point2f& at) {
  const int x = static_cast<int>(std::floor(at.x)), y = static_cast<int>(std::floor(at.y));
  if (x < 0 || y < 0 || x + 1 >= map_x.cols || y + 1 >= map_x.rows) return std::nullopt;
  const double fx = at.x - x, fy = at.y - y;
  Eigen::Vector2d out = Eigen::Vector2d::Zero();
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const float u = map_x.at<float>(y + dy, x + dx), v = map_y.at<float>(y + dy, x + dx);
      if (u < 0.0f) return std::nullopt;
      out += (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy) * Eigen::Vector2d(u, v);
    }
  }
  return out;
}

}  // namespace

std::string GroundInitOptions::Check() const {
  if (max_road_corners < 0) return "max_road_corners must be >= 0";
  if (!(corner_quality > 0.0 && corner_quality < 1.0)) return "corner_quality must be in (0, 1)";
  if (klt_window_px < 3) return "klt_window_px must be >= 3";
  if (klt_pyramid_levels < 0) return "klt_pyramid_levels must be >= 0";
  if (!(max_round_trip_px > 0.0)) return "max_round_trip_px must be > 0";
  if (warp_grid_px < 1) return "warp_grid_px must be >= 1";
  if (!(ransac_px > 0.0)) return "ransac_px must be > 0";
  if (min_inliers < 3) return "min_inliers must be >= 3";
  if (!(min_depth_m >= 0.0 && max_depth_m > min_depth_m))
    return "need 0 <= min_depth_m < max_depth_m";
  if (min_sign_points < 3) return "min_sign_points must be >= 3";
  if (!(max_point_sigma_m > 0.0)) return "max_point_sigma_m must be > 0";
  if (!(max_tilt_deg > 0.0)) return "max_tilt_deg must be > 0";
  if (!(max_offset_change_m > 0.0)) return "max_offset_change_m must be > 0";
  return "";
}

const char* GroundPlaneSourceName(GroundPlaneSource source) {
  switch (source) {
    case GroundPlaneSource::kExtrinsics:
      return "extrinsics";
    case GroundPlaneSource::kGroundSigns:
      return "ground_signs";
    case GroundPlaneSource::kRoadCorners:
      return "road_corners";
  }
  return "unknown";
}

std::map<std::string, int> InitialGroundPlanes::CountBySource() const {
  std::map<std::string, int> out;
  for (const GroundPlaneSource source : sources) ++out[GroundPlaneSourceName(source)];
  return out;
}

RoadMatches MatchRoadCorners(const cv::Mat& gray_a,
                             const FrameDetections& detections_a,
                             const cv::Mat& gray_b,
                             const SE3& T_b_a,
                             const PinholeRadtanCamera& camera,
                             const SE3& T_body_cam,
                             const GroundInitOptions& options) {
  RoadMatches out;
  if (detections_a.lanes.size() < 2 || options.max_road_corners == 0) return out;
  std::vector<cv::Point> samples;
  for (const LaneDetection& lane : detections_a.lanes) {
    for (const Eigen::Vector2d& s : lane.samples) samples.push_back(Pixel(s));
  }
  std::vector<cv::Point> hull;
  cv::convexHull(samples, hull);
  const cv::Rect rect = cv::boundingRect(hull) & cv::Rect(0, 0, gray_a.cols, gray_a.rows);
  if (rect.width < options.klt_window_px || rect.height < options.klt_window_px) return out;
  cv::Mat mask = cv::Mat::zeros(rect.size(), CV_8U);
  for (cv::Point& p : hull) p -= rect.tl();
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  // Not on the paint's edges: a corner there slides along the edge, the way the road flows
  // (on 40 s of town_loop, the planes' median tilt error 0.66 deg with them, 0.28 without).
  for (const LaneDetection& lane : detections_a.lanes) {
    for (size_t i = 1; i < lane.samples.size(); ++i) {
      cv::line(mask, Pixel(lane.samples[i - 1]) - rect.tl(), Pixel(lane.samples[i]) - rect.tl(),
               cv::Scalar(0), options.paint_margin_px);
    }
  }
  // Image b as it would look from a, were the road the extrinsics' plane; corners only where
  // that plane is within the depth range.
  cv::Mat map_x, map_y, warped_b;
  RoadWarp(camera, GroundPlaneFromExtrinsics(T_body_cam), T_b_a, rect, options, &map_x, &map_y);
  mask.setTo(cv::Scalar(0), map_x < 0.0f);
  cv::remap(gray_b, warped_b, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  const cv::Mat road_a = gray_a(rect);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(road_a, corners, options.max_road_corners, options.corner_quality,
                          options.corner_min_distance_px, mask);
  if (corners.empty()) return out;
  const cv::Size window(options.klt_window_px, options.klt_window_px);
  std::vector<cv::Point2f> ahead, back;
  std::vector<uchar> status, back_status;
  std::vector<float> error, back_error;
  cv::calcOpticalFlowPyrLK(road_a, warped_b, corners, ahead, status, error, window,
                           options.klt_pyramid_levels);
  cv::calcOpticalFlowPyrLK(warped_b, road_a, ahead, back, back_status, back_error, window,
                           options.klt_pyramid_levels);
  for (size_t i = 0; i < corners.size(); ++i) {
    if (!status[i] || !back_status[i] || cv::norm(back[i] - corners[i]) > options.max_round_trip_px)
      continue;
    // Back from the warped image into b's pixels.
    const std::optional<Eigen::Vector2d> pixel_b = WarpAt(map_x, map_y, ahead[i]);
    if (!pixel_b || !camera.InImage(*pixel_b)) continue;
    out.pixels_a.emplace_back(corners[i].x + rect.x, corners[i].y + rect.y);
    out.pixels_b.push_back(*pixel_b);
  }
  return out;
}

InitialGroundPlanes InitializeGroundPlanes(const std::vector<KeyframeState>& keyframes,
                                           const PinholeRadtanCamera& camera,
                                           const SE3& T_body_cam,
                                           const std::vector<SemanticLandmark>& landmarks,
                                           const std::vector<RoadMatches>& road_matches,
                                           const GroundInitOptions& options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  SEMROAD_CHECK(road_matches.size() == keyframes.size()) << "road matches per keyframe";
  const GroundPlane extrinsic = GroundPlaneFromExtrinsics(T_body_cam);
  const Eigen::Vector3d up = extrinsic.Normal();
  const std::vector<std::vector<Eigen::Vector3d>> sign_points =
      GroundPointsByKeyframe(keyframes, landmarks, options);
  InitialGroundPlanes out;
  out.planes.assign(keyframes.size(), PlaneBlock(extrinsic));
  out.sources.assign(keyframes.size(), GroundPlaneSource::kExtrinsics);
  for (size_t k = 0; k < keyframes.size(); ++k) {
    if (options.from_ground_signs &&
        static_cast<int>(sign_points[k].size()) >= options.min_sign_points) {
      const FittedPlane fit = FitPlane(sign_points[k], up);
      if (fit.in_plane_spread_m >= options.min_sign_spread_m &&
          Plausible(fit.plane, extrinsic, options)) {
        out.planes[k] = PlaneBlock(fit.plane);
        out.sources[k] = GroundPlaneSource::kGroundSigns;
        continue;
      }
    }
    if (!options.from_road_corners || k + 1 >= keyframes.size()) continue;
    const std::optional<GroundPlane> road =
        RoadPlane(keyframes[k], keyframes[k + 1], road_matches[k], camera, extrinsic, options);
    if (!road || !Plausible(*road, extrinsic, options)) continue;
    out.planes[k] = PlaneBlock(*road);
    out.sources[k] = GroundPlaneSource::kRoadCorners;
  }
  return out;
}

}  // namespace semroad
