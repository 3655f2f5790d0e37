#pragma once

#include <string>

#include "core/perception/detection.h"
#include "core/perception/learned/head_targets.h"

namespace semroad::learned {

/// How the heads' maps become detections.
// The thresholds: the shipped model's on models/training/validation.yaml, each the lowest whose
// precision there was 0.6 (objects), 0.75 (corners) and 0.85 (lane samples) or more.
struct DecodeOptions {
  double object_threshold = 0.3;       // centre heatmap peak
  double keypoint_threshold = 0.2;     // a keypoint slot's peak near where the centre puts it
  double keypoint_search_cells = 2.5;  // that far from it (and a tenth of the box beyond)
  double lane_threshold = 0.35;        // a lane channel's peak along a row
  double lane_link_cells = 2.5;        // a contour's next row lies within this of its last one
  double lane_first_link_cells = 8.0;  // ... of its first (its slope still unknown)
  int lane_max_gap_rows = 1;           // rows a contour may skip
  int min_lane_samples = 1;            // rows: a far dash crosses one
  double corner_threshold = 0.4;
  double corner_pair_max_px = 40.0;  // the two corners of a dash end lie this close at most
  int max_objects = 64;
  double max_box_overlap = 0.3;  // IoU of boxes grown by box_margin_px, within a class
  double box_margin_px = 3.0;
  // Reported sigmas (Eq. 5, 6): the paper's median pixel errors (Table I).
  double object_sigma_px = 1.5;
  double lane_sigma_px = 0.524;
  double corner_sigma_px = 0.717;
  std::string Check() const;
};

/// The detections of one frame from its maps (heat after the sigmoid). Pixels beyond
/// `image_width` x `image_height` (the padding) are dropped. Lane ids are the contours' order;
/// a corner pair's lane is the dashed contour passing nearest its corners, -1 if none within
/// two cells.
FrameDetections DecodeHeads(const HeadMaps& maps,
                            int image_width,
                            int image_height,
                            const DecodeOptions& options = {});

}  // namespace semroad::learned
