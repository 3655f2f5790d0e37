#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/perception/detection.h"
#include "core/perception/ground_view.h"

namespace semroad {

/// How painted lines are found (distances on the ground, in the body frame: x forward, y left).
struct LaneDetectorOptions {
  double near_m = 4.0, far_m = 40.0;  // ground ahead of the body origin that is searched
  double half_width_m = 12.0;         // to each side
  double cell_m = 0.04;               // of the bird's-eye view
  double max_paint_width_m =
      0.30;  // wider bright things (crosswalk bars, stop lines) are not lanes
  double min_paint_width_m = 0.05;
  double max_double_line_width_m = 0.55;  // a yellow double centre line seen as one piece
  double max_dash_width_m = 0.2;          // paint is 0.15 m wide; an arrow's stem (0.22 m) is wider
  double min_two_line_rows = 0.3;         // share of a piece's rows with two runs: a double line
  double min_length_m = 1.2;              // shorter pieces are not lanes (arrow heads, stains)
  double min_cut_length_m = 0.3;          // the same for pieces the view cuts near the car
  double dashed_max_length_m = 6.6;       // a whole piece shorter than this is a dash
  // Dashes are standardized (2 m and 6 m here): only pieces of those lengths, with paint-free
  // gaps beyond both ends, give corners; other short pieces are fragments.
  std::vector<double> dash_lengths_m = {2.0, 6.0};
  double dash_length_tolerance_m = 0.35;
  double min_dash_gap_m = 1.5;  // paint-free beyond a dash's end
  // Further ahead than this the gap must also be paint-free to either side of the end: there
  // an image row covers a metre of road or more, and a line across the view (a curve's edge
  // line, a crossing road's) falls apart into pieces a row long side by side, each with an end
  // bare of paint straight beyond it.
  double side_gap_from_m = 20.0;
  double side_gap_m = 1.0;
  double min_contrast_dn = 14.0;          // paint over the asphalt beside it, 8-bit grey
  double min_contrast_floor_dn = 8.0;     // what dim frames (rain, dusk) lower it to at most
  double paint_contrast_fraction = 0.25;  // of the frame's brightest paint
  double max_asphalt_saturation = 60.0;   // HSV saturation (0-255) of what paint lies on
  // Pieces along a ray from the camera's foot (within this angle) that lie further aside than
  // this are vertical edges, not paint.
  double ray_angle_rad = 0.05;
  double max_ray_offset_m = 2.5;
  double sample_step_m = 0.5;    // contour samples along x
  double corner_far_m = 40.0;    // dash corners further ahead are not asked for
  double corner_inset_m = 0.25;  // inside a dash's end, where its sides are found
  double sigma_px = 0.524;       // reported per sample (the paper's median, Table I)
  double corner_sigma_px = 0.717;
  // Nothing is a lane beyond the road's right edge line (traffic keeps right): a solid single
  // white line this long, its near end this far right of the body. Beyond it lie kerbs, walls'
  // feet and shadows on the verge, which pass as paint.
  double edge_line_min_length_m = 3.0;
  double edge_line_min_offset_m = 1.0;
  double edge_line_reach_m = 5.0;   // beyond the line's ends, on the slope of its last
  double edge_line_slope_m = 2.0;   // metres
  double beyond_edge_line_m = 0.3;  // a piece whose left side lies this far right of it
  double own_lane_middle_m = 1.0;   // to each side of the body: no line lies there
  std::string Check() const;
};

/// Lane paint from pixels alone: the frame is warped onto the ground plane through the camera's
/// calibration and mount (a flat road under the vehicle), paint is segmented there as thin
/// bright stripes (a lateral top-hat), each stripe's left and right edges are sampled every
/// half metre and placed to sub-pixel precision on the image's edge (in linear light, through
/// the camera's inverse response), and the ends of dashes give corner pairs, placed on the
/// dash's end and sides within 64x64 patches (Sec. II-C's cascaded stage). Pieces beyond the
/// road's right edge line or under the car's middle are not lanes.
class LaneDetector {
 public:
  /// `inverse_response`: the camera's (CameraCalibration's); empty: sRGB's gamma is assumed.
  LaneDetector(const PinholeRadtanCamera& camera,
               const SE3& T_body_cam,
               const LaneDetectorOptions& options = {},
               const std::vector<double>& inverse_response = {});

  /// Appends the lanes and corner pairs of one 8-bit BGR frame.
  void Detect(const cv::Mat& image_bgr, FrameDetections* out) const;

  /// The bird's-eye view of a frame (for people and tests): rows from far to near, columns from
  /// left to right.
  cv::Mat BirdsEye(const cv::Mat& image_bgr) const { return ground_.Warp(image_bgr); }
  const PinholeRadtanCamera& camera() const { return ground_.camera(); }

 private:
  // One stripe of paint: its contours and corner pairs, its left and right side on the
  // ground row by row.
  struct Piece {
    LaneDetection contours[2];
    std::vector<LaneCornerPair> corner_pairs;
    std::vector<Eigen::Vector2d> left, right;
    bool edge_line = false;
  };
  // Which pieces lie beyond an edge line of another piece over most of the rows they share.
  std::vector<bool> BeyondEdgeLine(const std::vector<Piece>& pieces) const;

  LaneDetectorOptions options_;
  GroundView ground_;
  cv::Mat linear_light_;  // CV_32F lookup table: 8-bit grey to exposure
};

}  // namespace semroad
