#pragma once

// A map's errors against the world for people to look at: a top view with every judged lane
// spline point and landmark coloured by its error, where the numbers of `summary.md` come from.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/eval/map_eval.h"
#include "core/map/map_view.h"

namespace semroad {

/// North up, ENU metres: the drive (camera positions), then lane points and landmarks in four
/// bands of error (up to 5 cm, 10 cm, 20 cm, beyond), the worst drawn last; a legend counts each
/// band.
cv::Mat DrawMapErrors(const MapErrors& errors,
                      const std::vector<Eigen::Vector2d>& drive,
                      const MapViewOptions& options = {});

}  // namespace semroad
