#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/perception/detection.h"
#include "core/perception/ground_view.h"

namespace semroad {

/// How painted ground signs are found (distances on the ground, body frame: x forward, y left).
struct GroundSignDetectorOptions {
  double near_m = 2.0, far_m = 32.0;  // ground ahead of the body origin that is searched
  double half_width_m = 12.0;
  double cell_m = 0.04;
  // Asphalt is estimated by a grey opening with a square this wide: all ground signs are
  // narrower than it in some direction.
  double background_m = 1.5;
  double min_contrast_dn = 14.0;         // paint over asphalt, 8-bit grey
  double max_white_saturation = 70.0;    // HSV (0-255): ground signs are white, centre lines yellow
  double max_asphalt_saturation = 60.0;  // what is neither paint nor grey hides the road
  // Lane lines are narrower than this across; stop lines and crosswalk stripes are wider.
  double min_bar_width_m = 0.3;
  double min_template_iou = 0.7;  // arrows and diamonds: mask against the fitted shape
  double shape_far_m = 22.0;      // arrows and diamonds further ahead are too flat to recognize
  // A piece is as wide as a shape only beyond what this many image rows' ground smears it by
  // across its axis: far off, a dash at an angle to the drive (the next road's, on a curve)
  // blurs over a row or so either way, as wide as a diamond. Every fourth frame of summer_noon
  // and autumn_dusk: ground-sign precision 68.8 % with none, 72.9 % with 1, 75.1 % with 2, the
  // same 393 found.
  double shape_smear_rows = 2.0;
  // Stop lines and crosswalk stripes seen across likewise: deeper than the standard's by what
  // this many rows' ground smears them by (beyond 10 m a row covers 0.2 m of road or more),
  // up to bar_smear_far_m ahead; further off, bars so smeared are as often a crossing road's
  // dashes and partial rows. Every fourth frame of summer_noon, stop lines and crosswalks:
  // 129 of 382 found (23 false) before these allowances, 162 (24 false) with them; with the
  // smear allowed everywhere, and no side limit below, 177 (56 false).
  double bar_smear_rows = 1.5;
  double bar_smear_far_m = 22.0;
  // A stop line so smeared lies across our road, whose far lanes reach this far to the side
  // (two lanes each way); the crossing road's crosswalk, 10 m to our right at a junction, has
  // stripes as long, seen alone (map_hills, every fourth frame: 33 false stop lines without
  // this limit, 6 with it).
  double smeared_stop_line_max_side_m = 9.0;
  // Arrows and diamonds: the mean contrast of the ground 25 cm around them over the paint's.
  double max_ring_contrast = 0.25;
  double min_bar_fill = 0.7;  // stop lines and stripes: mask over their fitted rectangle
  double sigma_px = 1.077;    // reported per keypoint (the paper's median, Table I)
  std::string Check() const;
};

/// Ground signs from pixels alone (Sec. II-C): the frame is warped onto the ground plane, paint
/// is segmented there by its contrast over the asphalt, and each piece is recognized by the
/// marking standard's shapes (core/geometry/marking_shapes.h): arrows and diamonds by fitting
/// the shape's pose to the paint, stop lines as lone bars across the road, crosswalks as rows of
/// parallel stripes. Keypoints are the fitted shape's, in the sign's own order, projected back
/// into the image.
class GroundSignDetector {
 public:
  GroundSignDetector(const PinholeRadtanCamera& camera,
                     const SE3& T_body_cam,
                     const GroundSignDetectorOptions& options = {});

  /// Appends the ground signs of one 8-bit BGR frame.
  void Detect(const cv::Mat& image_bgr, FrameDetections* out) const;

 private:
  GroundSignDetectorOptions options_;
  GroundView ground_;
};

}  // namespace semroad
