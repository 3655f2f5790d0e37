#pragma once

// What the learned detector's network should output for a labelled frame (head_layout.h): the
// training targets, and, decoded, the test that the layout holds what the labels say.

#include <vector>

#include "core/io/frame_labels.h"

namespace semroad::learned {

/// Maps of one frame, channel-major (channel, row, column), at the output's resolution.
struct HeadMaps {
  int width = 0, height = 0;      // cells
  std::vector<float> heat;        // kHeatChannels maps, in [0, 1]
  std::vector<float> regression;  // kRegressionChannels maps
  // Training only: which regression cells carry a target (1) or none (0).
  std::vector<float> regression_weight;

  HeadMaps() = default;
  HeadMaps(int width, int height);
  float& Heat(int c, int y, int x) {
    return heat[(static_cast<size_t>(c) * height + y) * width + x];
  }
  float Heat(int c, int y, int x) const {
    return heat[(static_cast<size_t>(c) * height + y) * width + x];
  }
  float& Regression(int c, int y, int x) {
    return regression[(static_cast<size_t>(c) * height + y) * width + x];
  }
  float Regression(int c, int y, int x) const {
    return regression[(static_cast<size_t>(c) * height + y) * width + x];
  }
  /// Sets a regression target and its weight.
  void SetRegression(int c, int y, int x, float value, float weight = 1.0f);
};

/// What the detector is asked to find, as the evaluation asks it (PerceptionEvalOptions): objects
/// with enough visible pixels and keypoints, lane contours' runs of visible samples, both corners
/// of a dash end.
struct TargetOptions {
  int min_visible_px = 30;
  int min_visible_keypoints = 1;
  int min_lane_samples = 4;
  // Lanes and corners a little beyond the evaluation's 40 m, where detections count neither way,
  // so that the network does not learn an edge at exactly 40 m.
  double max_lane_depth_m = 50.0;
  // Gaussian spread of heatmap peaks, in cells.
  double keypoint_sigma_cells = 1.0;
  double lane_sigma_cells = 1.0;
  double min_object_sigma_cells = 0.7;
  double object_sigma_per_extent = 0.09;  // of the box's width and height, in cells (TTFNet's)
  double object_regression_min = 0.3;     // of the centre Gaussian, where regressions are set
};

/// The targets of a frame `image_width` x `image_height` pixels (a multiple of kInputMultiple;
/// labels outside the frame are left out).
HeadMaps EncodeTargets(const FrameLabels& labels,
                       int image_width,
                       int image_height,
                       const TargetOptions& options = {});

}  // namespace semroad::learned
