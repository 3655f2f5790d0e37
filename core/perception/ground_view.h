#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/perception/image_resampler.h"

namespace semroad {

/// The ground ahead of the vehicle as a bird's-eye grid (a flat road under the body, z = 0 in
/// the body frame: x forward, y left), with the image pixel of every cell. Rows run from far to
/// near, columns from left to right. Paint detectors segment in it, where sizes are metres.
class GroundView {
 public:
  GroundView(const PinholeRadtanCamera& camera,
             const SE3& T_body_cam,
             double near_m,
             double far_m,
             double half_width_m,
             double cell_m);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double cell_m() const { return cell_m_; }
  const PinholeRadtanCamera& camera() const { return camera_; }

  /// The ground point (body x, y) of a (fractional) cell position; cell centres are at +0.5.
  Eigen::Vector2d GroundOfCell(double row, double col) const;
  /// The (fractional) cell position of a ground point.
  Eigen::Vector2d CellOfGround(const Eigen::Vector2d& xy) const;
  /// The image pixel of a ground point, if it lies in front of the camera.
  std::optional<Eigen::Vector2d> PixelOfGround(const Eigen::Vector2d& xy) const;
  /// The ground point below the camera: a vertical edge in the world (a facade's, a pole's)
  /// lies on the grid along a ray from here.
  Eigen::Vector2d CameraFoot() const {
    const Eigen::Vector3d p = Inverse(T_cam_body_).translation();
    return {p.x(), p.y()};
  }
  /// The ground one image row covers along x at a distance x ahead (on the body's axis): far
  /// away, detail along x is smeared over this.
  double RowFootprintM(double x) const;
  /// The image pixel of a cell's centre (only for cells it Sees).
  Eigen::Vector2d PixelOfCell(int row, int col) const {
    return {map_x_.at<float>(row, col), map_y_.at<float>(row, col)};
  }
  /// Whether a cell's ground lies inside the image.
  bool Sees(int row, int col) const;

  /// 255 where a cell's ground lies inside the image, else 0 (8-bit).
  const cv::Mat& seen() const { return seen_; }

  /// An image resampled onto the grid (cells outside the image are 0).
  cv::Mat Warp(const cv::Mat& image) const { return resampler_.Apply(image); }
  /// The cells `cells` of Warp(image) (clipped to the grid), from ImageResampler::Frame(image).
  cv::Mat WarpCells(const cv::Mat& framed, const cv::Rect& cells) const {
    return resampler_.Apply(framed, cells & cv::Rect(0, 0, cols_, rows_));
  }

 private:
  PinholeRadtanCamera camera_;
  SE3 T_cam_body_;
  double far_m_, half_width_m_, cell_m_;
  int rows_ = 0, cols_ = 0;
  cv::Mat map_x_, map_y_;  // image pixel of each cell, -1 outside the image
  cv::Mat seen_;
  ImageResampler resampler_;
};

}  // namespace semroad
