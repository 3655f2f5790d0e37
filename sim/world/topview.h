#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// A named path drawn over the world (a route or an estimated trajectory), world x-y metres.
struct TopViewPath {
  std::string name;
  std::vector<Eigen::Vector2d> points_m;
};

struct TopViewOptions {
  double pixels_per_m = 4.0;
  int max_side_px = 4000;  // lowers pixels_per_m for large worlds
  double margin_m = 30.0;
};

/// The world from above: roads, painted lines, ground signs, poles by class, background, and the
/// paths, with a legend, a scale bar and north up.
cv::Mat RenderTopView(const World& world,
                      const std::vector<TopViewPath>& paths,
                      const TopViewOptions& options = {});

}  // namespace semroad::sim
