#include "core/geometry/curve_projection.h"

#include <algorithm>
#include <limits>

namespace semroad {

std::vector<std::vector<Eigen::Vector2d>> ProjectCurve(const CatmullRomSpline& spline,
                                                       const SE3& T_cam_world,
                                                       const PinholeRadtanCamera& camera,
                                                       double step_m,
                                                       double min_depth_m) {
  std::vector<std::vector<Eigen::Vector2d>> out(1);
  for (const Eigen::Vector3d& p_world : spline.Sample(step_m)) {
    const std::optional<Eigen::Vector2d> pixel =
        camera.Project(T_cam_world * p_world, nullptr, min_depth_m);
    if (pixel && camera.InImage(*pixel)) {
      out.back().push_back(*pixel);
    } else if (!out.back().empty()) {
      out.emplace_back();
    }
  }
  if (out.back().empty()) out.pop_back();
  return out;
}

double PixelDistanceToCurve(const Eigen::Vector2d& pixel,
                            const std::vector<std::vector<Eigen::Vector2d>>& polylines) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& line : polylines) {
    if (line.size() == 1) best = std::min(best, (line[0] - pixel).norm());
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d d = line[i + 1] - line[i];
      const double t =
          std::clamp((pixel - line[i]).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
      best = std::min(best, (line[i] + t * d - pixel).norm());
    }
  }
  return best;
}

}  // namespace semroad
