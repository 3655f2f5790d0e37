#pragma once

// The semantic map for people to look at: a top view with the observers' path, the lane splines
// and the landmarks coloured by class.

#include <opencv2/core.hpp>

#include "core/map/semantic_map.h"

namespace semroad {

struct MapViewOptions {
  double pixels_per_m = 4.0;
  int max_side_px = 4000;  // lowers pixels_per_m for large maps
  double margin_m = 20.0;
};

/// North up, ENU metres; a legend names the colours and counts what the map holds.
cv::Mat DrawMapTopView(const SemanticMap& map, const MapViewOptions& options = {});

}  // namespace semroad
