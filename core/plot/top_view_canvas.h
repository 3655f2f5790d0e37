#pragma once

// Top views of the ENU plane, for the world (sim/world/topview.h) and the map
// (core/map/map_view.h): metres to pixels with north up, anti-aliased primitives, and a legend
// with a scale bar and a north arrow.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semroad {

/// The colours both top views share (BGR), chosen to read on the light background.
struct TopViewColors {
  static inline const cv::Scalar kBackground{214, 226, 218};
  static inline const cv::Scalar kLamp{0, 150, 255};
  static inline const cv::Scalar kSign{40, 40, 220};
  static inline const cv::Scalar kTrafficLight{200, 40, 200};
};

class TopViewCanvas {
 public:
  /// The box in metres at `px_per_m`, filled with `background` (BGR).
  TopViewCanvas(const Eigen::AlignedBox2d& box, double px_per_m, const cv::Scalar& background);
  /// The scale that fits `box` in at most `max_side_px` pixels, no finer than `pixels_per_m`.
  static double Scale(const Eigen::AlignedBox2d& box, double pixels_per_m, int max_side_px);
  /// A canvas over `content` and `margin_m` around it, at that scale, on the top views'
  /// background; an empty `content` is the origin.
  static TopViewCanvas Around(Eigen::AlignedBox2d content,
                              double margin_m,
                              double pixels_per_m,
                              int max_side_px);

  // Fixed-point pixels (4 fractional bits) for anti-aliased drawing; north (+y) is up.
  static constexpr int kShift = 4;
  cv::Point Px(const Eigen::Vector2d& p) const;
  void Polygon(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& color);
  void Polyline(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& color, int thickness);
  void Dot(const Eigen::Vector2d& c, double radius_px, const cv::Scalar& color);
  cv::Mat& image() { return image_; }
  double scale() const { return scale_; }

 private:
  Eigen::AlignedBox2d box_;
  double scale_;
  cv::Mat image_;
};

struct LegendItem {
  std::string label;
  cv::Scalar color;  // BGR
};

/// A legend box in the top left corner: a swatch per item, a scale bar of a round length and a
/// north arrow.
void DrawLegend(cv::Mat& image, const std::vector<LegendItem>& items, double px_per_m);

}  // namespace semroad
