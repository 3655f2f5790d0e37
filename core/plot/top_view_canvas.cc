#include "core/plot/top_view_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace semroad {

TopViewCanvas::TopViewCanvas(const Eigen::AlignedBox2d& box,
                             double px_per_m,
                             const cv::Scalar& background)
    : box_(box), scale_(px_per_m) {
  const Eigen::Vector2d size = box.sizes() * px_per_m;
  image_ = cv::Mat(static_cast<int>(std::ceil(size.y())), static_cast<int>(std::ceil(size.x())),
                   CV_8UC3, background);
}

double TopViewCanvas::Scale(const Eigen::AlignedBox2d& box, double pixels_per_m, int max_side_px) {
  return std::min(pixels_per_m, max_side_px / std::max(box.sizes().maxCoeff(), 1.0));
}

TopViewCanvas TopViewCanvas::Around(Eigen::AlignedBox2d content,
                                    double margin_m,
                                    double pixels_per_m,
                                    int max_side_px) {
  if (content.isEmpty()) content.extend(Eigen::Vector2d::Zero());
  content.min() -= Eigen::Vector2d::Constant(margin_m);
  content.max() += Eigen::Vector2d::Constant(margin_m);
  return TopViewCanvas(content, Scale(content, pixels_per_m, max_side_px),
                       TopViewColors::kBackground);
}

cv::Point TopViewCanvas::Px(const Eigen::Vector2d& p) const {
  const double x = (p.x() - box_.min().x()) * scale_;
  const double y = (box_.max().y() - p.y()) * scale_;
  return cv::Point(static_cast<int>(std::lround(x * (1 << kShift))),
                   static_cast<int>(std::lround(y * (1 << kShift))));
}

void TopViewCanvas::Polygon(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& color) {
  std::vector<cv::Point> p;
  for (const auto& q : pts) p.push_back(Px(q));
  cv::fillConvexPoly(image_, p, color, cv::LINE_AA, kShift);
}

void TopViewCanvas::Polyline(const std::vector<Eigen::Vector2d>& pts,
                             const cv::Scalar& color,
                             int thickness) {
  std::vector<cv::Point> p;
  for (const auto& q : pts) p.push_back(Px(q));
  cv::polylines(image_, p, false, color, thickness, cv::LINE_AA, kShift);
}

void TopViewCanvas::Dot(const Eigen::Vector2d& c, double radius_px, const cv::Scalar& color) {
  cv::circle(image_, Px(c), static_cast<int>(radius_px * (1 << kShift)), color, cv::FILLED,
             cv::LINE_AA, kShift);
}

void DrawLegend(cv::Mat& image, const std::vector<LegendItem>& items, double px_per_m) {
  const int row = 26;
  int width = 200;
  for (const LegendItem& item : items) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(item.label, cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &baseline);
    width = std::max(width, 60 + size.width);
  }
  const cv::Rect box(12, 12, width, row * static_cast<int>(items.size()) + 90);
  cv::rectangle(image, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, box, cv::Scalar(60, 60, 60), 1);
  for (size_t i = 0; i < items.size(); ++i) {
    const int y = box.y + 22 + row * static_cast<int>(i);
    cv::rectangle(image, cv::Rect(box.x + 10, y - 12, 26, 14), items[i].color, cv::FILLED);
    cv::rectangle(image, cv::Rect(box.x + 10, y - 12, 26, 14), cv::Scalar(60, 60, 60), 1);
    cv::putText(image, items[i].label, cv::Point(box.x + 46, y), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  }
  // Scale bar of a round length near 150 px, and a north arrow.
  const double target_m = 150.0 / px_per_m;
  const double pow10 = std::pow(10.0, std::floor(std::log10(target_m)));
  double bar_m = pow10;
  for (double f : {2.0, 5.0, 10.0}) {
    if (f * pow10 <= target_m) bar_m = f * pow10;
  }
  const int bar_px = static_cast<int>(std::lround(bar_m * px_per_m));
  const int y = box.y + box.height - 20;
  cv::line(image, cv::Point(box.x + 10, y), cv::Point(box.x + 10 + bar_px, y), cv::Scalar(0, 0, 0),
           3);
  char label[32];
  std::snprintf(label, sizeof(label), "%g m", bar_m);
  cv::putText(image, label, cv::Point(box.x + 16 + bar_px, y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const cv::Point north(box.x + width - 30, y + 8);
  cv::arrowedLine(image, north, north - cv::Point(0, 40), cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0,
                  0.3);
  cv::putText(image, "N", north - cv::Point(6, 46), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
}

}  // namespace semroad
