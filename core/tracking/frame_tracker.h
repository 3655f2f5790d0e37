#pragma once

// Frame-to-frame association of Sec. II-D. Ground signs, lanes and dash corners are moved into
// the new frame through the ground plane (Eq. 1) and matched with the Hungarian method,
// instance-wise (IoU of the ground signs' polygons, of the lanes drawn as 5 px polylines) or
// pixel-wise (corner distance). Pole keypoints and GFTT corners follow Lucas-Kanade optical flow.
// Every entity carries a track id that stays the same for as long as it is followed.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry/ground_plane.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/perception/detection.h"

namespace semroad {

struct TrackerOptions {
  double min_iou = 0.5;          // instance-wise matches below this are rejected (Sec. II-D)
  double max_keypoint_px = 5.0;  // pixel-wise matches farther than this are rejected (Sec. II-D)
  double lane_width_px = 5.0;    // lanes are compared as polylines this wide (Sec. II-D)
  int max_missed_frames = 2;     // a track waits this many frames for its next detection
  // A pixel-wise match is dropped when another candidate's distance is within this factor.
  double ambiguity_ratio = 0.5;
  // Dash corner pairs with another detected within max_keypoint_px start no track.
  bool skip_crowded_corners = true;
  // Lucas-Kanade (OpenCV's pyramidal implementation).
  int klt_window_px = 15;
  int klt_pyramid_levels = 3;
  double klt_max_error = 12.0;  // mean absolute pixel difference of a tracked window
  // A GFTT corner is lost when the flow back from its new pixel misses its old one by more
  // (0: no check); the pole keypoints have their detections to fall back on.
  double klt_max_round_trip_px = 0.0;
  // GFTT corners followed between keyframes: topped up to max_points when fewer remain.
  int max_points = 500;
  int min_points = 400;
  double point_quality = 0.001;
  double point_min_distance_px = 8.0;
  // When > 0, new corners are found only inside the boxes of the frame's pole objects, up to
  // this many per box (counting the corners followed into it): the classical points inside
  // objects that the map keeps (Sec. II-C, II-H). max_points still caps the whole frame.
  int points_per_object = 0;
  std::string Check() const;
};

/// A GFTT corner and its track.
struct TrackedPoint {
  int track_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

/// One frame after tracking: the detections with their track ids, and the GFTT corners.
struct TrackedFrame {
  FrameDetections detections;
  std::vector<TrackedPoint> points;
};

class FrameTracker {
 public:
  /// `G_cam` is the ground plane in the camera frame that moves ground pixels (Eq. 1): the
  /// calibration's road plane until the estimator fits one per keyframe (SetGroundPlane).
  FrameTracker(const PinholeRadtanCamera& camera,
               const GroundPlane& G_cam,
               const TrackerOptions& options = {});

  /// Tracks the next frame. `T_cam_prevcam` maps points of the previous frame's camera into
  /// this one's (FrameMotion::CameraMotion); it is ignored for the first frame.
  TrackedFrame Track(const cv::Mat& image, FrameDetections detections, const SE3& T_cam_prevcam);

  void SetGroundPlane(const GroundPlane& G_cam) { G_cam_ = G_cam; }

 private:
  struct ObjectTrack {
    int id = 0;
    ObjectDetection last;  // keypoints moved into the latest frame
    int missed = 0;
  };
  struct LaneTrack {
    int id = 0;
    LaneDetection last;
    int missed = 0;
  };
  struct CornerTrack {
    int id = 0;
    LaneCornerPair last;
    int missed = 0;
  };

  // Moves every track into the new frame; tracks that cannot be moved are dropped.
  void PredictGround(const SE3& T_cam_prevcam);
  void PredictWithFlow(const cv::Mat& gray);
  void AssociateObjects(std::vector<ObjectDetection>* detections);
  void AssociateLanes(std::vector<LaneDetection>* detections);
  void AssociateCorners(std::vector<LaneCornerPair>* detections);
  void TrackPoints(const cv::Mat& gray,
                   const std::vector<ObjectDetection>& objects,
                   std::vector<TrackedPoint>* out);
  // New corners in `region` (clipped to the image) where `region_mask` (of the region's size;
  // empty: all of it) is set, away from the followed ones.
  void AddCorners(const cv::Mat& gray,
                  const cv::Rect& region,
                  int wanted,
                  const cv::Mat& region_mask);
  std::vector<Eigen::Vector2d> MoveOnGround(const std::vector<Eigen::Vector2d>& pixels,
                                            const SE3& T_cam_prevcam) const;

  PinholeRadtanCamera camera_;
  GroundPlane G_cam_;
  TrackerOptions options_;
  int next_id_ = 0;
  bool first_ = true;
  cv::Mat prev_gray_;
  std::vector<cv::Mat> prev_pyramid_;
  std::vector<ObjectTrack> objects_;
  std::vector<LaneTrack> lanes_;
  std::vector<CornerTrack> corners_;
  std::vector<TrackedPoint> points_;
};

/// Where a pole object is in its box (of the mask's size, at the box's corner): its keypoints'
/// skeleton drawn as wide as the pole looks and the hull of what it carries (head, panel).
cv::Mat ObjectMask(const ObjectDetection& object, const cv::Rect& box);

/// The road plane z = 0 of the body frame seen from the camera (the tracker's default ground).
GroundPlane GroundPlaneFromExtrinsics(const SE3& T_body_cam);

/// IoU of two polylines drawn `width_px` wide, from the overlap of their bands sampled along
/// each (exact for parallel segments; far cheaper than rasterizing).
double PolylineIou(const std::vector<Eigen::Vector2d>& a,
                   const std::vector<Eigen::Vector2d>& b,
                   double width_px);

/// IoU of the convex hulls of two point sets (a box's corners when fewer than 3 points).
double ConvexIou(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

}  // namespace semroad
