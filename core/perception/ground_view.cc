#include "core/perception/ground_view.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad {

GroundView::GroundView(const PinholeRadtanCamera& camera,
                       const SE3& T_body_cam,
                       double near_m,
                       double far_m,
                       double half_width_m,
                       double cell_m)
    : camera_(camera),
      T_cam_body_(Inverse(T_body_cam)),
      far_m_(far_m),
      half_width_m_(half_width_m),
      cell_m_(cell_m) {
  SEMROAD_CHECK(near_m > 0.0 && far_m > near_m && half_width_m > 0.0 && cell_m > 0.0)
      << "ground view: expected 0 < near < far, a positive half width and cell";
  rows_ = static_cast<int>(std::ceil((far_m - near_m) / cell_m));
  cols_ = static_cast<int>(std::ceil(2.0 * half_width_m / cell_m));
  map_x_.create(rows_, cols_, CV_32F);
  map_y_.create(rows_, cols_, CV_32F);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const std::optional<Eigen::Vector2d> px = PixelOfGround(GroundOfCell(r + 0.5, c + 0.5));
      const bool inside = px && camera_.InImage(*px);
      map_x_.at<float>(r, c) = inside ? static_cast<float>(px->x()) : -1.0f;
      map_y_.at<float>(r, c) = inside ? static_cast<float>(px->y()) : -1.0f;
    }
  }
  seen_ = map_x_ >= 0.0f;
  resampler_ = ImageResampler(map_x_, map_y_, cv::Size(camera.width, camera.height));
}

Eigen::Vector2d GroundView::GroundOfCell(double row, double col) const {
  return {far_m_ - row * cell_m_, half_width_m_ - col * cell_m_};
}

Eigen::Vector2d GroundView::CellOfGround(const Eigen::Vector2d& xy) const {
  return {(far_m_ - xy.x()) / cell_m_, (half_width_m_ - xy.y()) / cell_m_};
}

std::optional<Eigen::Vector2d> GroundView::PixelOfGround(const Eigen::Vector2d& xy) const {
  return camera_.Project(T_cam_body_ * Eigen::Vector3d(xy.x(), xy.y(), 0.0), nullptr, 0.5);
}

double GroundView::RowFootprintM(double x) const {
  constexpr double kStep = 0.05;
  const auto a = PixelOfGround({x, 0.0}), b = PixelOfGround({x + kStep, 0.0});
  if (!a || !b) return 0.0;
  return kStep / std::max(1e-6, std::abs(a->y() - b->y()));
}

bool GroundView::Sees(int row, int col) const {
  return row >= 0 && row < rows_ && col >= 0 && col < cols_ && map_x_.at<float>(row, col) >= 0.0f;
}

}  // namespace semroad
