#include "sim/world/topview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace semroad::sim {
namespace {

// BGR colours, chosen to read on a light background.
const cv::Scalar kBackground(214, 226, 218);
const cv::Scalar kRoad(92, 92, 96);
const cv::Scalar kWhitePaint(250, 250, 250);
const cv::Scalar kYellowPaint(40, 200, 250);
const cv::Scalar kBuilding(150, 160, 176);
const cv::Scalar kTree(70, 140, 60);
const cv::Scalar kFence(60, 90, 130);
const cv::Scalar kCar(170, 110, 60);
const cv::Scalar kLamp(0, 150, 255);
const cv::Scalar kSign(40, 40, 220);
const cv::Scalar kTrafficLight(200, 40, 200);
const std::vector<cv::Scalar> kPathColors = {
    {230, 120, 20}, {40, 170, 40}, {200, 200, 0}, {130, 30, 90}, {120, 120, 20}};

class Canvas {
 public:
  Canvas(const Eigen::AlignedBox2d& box, double px_per_m) : box_(box), scale_(px_per_m) {
    const Eigen::Vector2d size = box.sizes() * px_per_m;
    image_ = cv::Mat(static_cast<int>(std::ceil(size.y())), static_cast<int>(std::ceil(size.x())),
                     CV_8UC3, kBackground);
  }
  // Fixed-point pixels (4 fractional bits) for anti-aliased drawing; north (+y) is up.
  static constexpr int kShift = 4;
  cv::Point Px(const Eigen::Vector2d& p) const {
    const double x = (p.x() - box_.min().x()) * scale_;
    const double y = (box_.max().y() - p.y()) * scale_;
    return cv::Point(static_cast<int>(std::lround(x * (1 << kShift))),
                     static_cast<int>(std::lround(y * (1 << kShift))));
  }
  void Polygon(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& color) {
    std::vector<cv::Point> p;
    for (const auto& q : pts) p.push_back(Px(q));
    cv::fillConvexPoly(image_, p, color, cv::LINE_AA, kShift);
  }
  void Polyline(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& color, int thickness) {
    std::vector<cv::Point> p;
    for (const auto& q : pts) p.push_back(Px(q));
    cv::polylines(image_, p, false, color, thickness, cv::LINE_AA, kShift);
  }
  void Dot(const Eigen::Vector2d& c, double radius_px, const cv::Scalar& color) {
    cv::circle(image_, Px(c), static_cast<int>(radius_px * (1 << kShift)), color, cv::FILLED,
               cv::LINE_AA, kShift);
  }
  void Triangles(const Mesh& mesh, const cv::Scalar& color) {
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      Polygon(
          {mesh.positions[mesh.indices[t]].head<2>(), mesh.positions[mesh.indices[t + 1]].head<2>(),
           mesh.positions[mesh.indices[t + 2]].head<2>()},
          color);
    }
  }
  cv::Mat& image() { return image_; }
  double scale() const { return scale_; }

 private:
  Eigen::AlignedBox2d box_;
  double scale_;
  cv::Mat image_;
};

std::vector<Eigen::Vector2d> Corners2d(const Footprint& f) {
  const auto c = f.Corners();
  return {c.begin(), c.end()};
}

void DrawLegend(cv::Mat& image, const std::vector<TopViewPath>& paths, double px_per_m) {
  struct Item {
    std::string label;
    cv::Scalar color;
  };
  std::vector<Item> items = {{"road", kRoad},
                             {"lane paint", kWhitePaint},
                             {"centre line", kYellowPaint},
                             {"street lamp", kLamp},
                             {"sign pole", kSign},
                             {"traffic light", kTrafficLight},
                             {"building", kBuilding},
                             {"tree", kTree},
                             {"fence", kFence},
                             {"parked car", kCar}};
  for (size_t i = 0; i < paths.size(); ++i) {
    items.push_back({"route " + paths[i].name, kPathColors[i % kPathColors.size()]});
  }
  const int row = 26;
  int width = 200;
  for (const Item& item : items) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(item.label, cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &baseline);
    width = std::max(width, 60 + size.width);
  }
  const cv::Rect box(12, 12, width, row * static_cast<int>(items.size()) + 70);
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
  const int y = box.y + box.height - 28;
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

}  // namespace

cv::Mat RenderTopView(const World& world,
                      const std::vector<TopViewPath>& paths,
                      const TopViewOptions& options) {
  Eigen::AlignedBox2d box;
  for (const Entity& e : world.entities) {
    if (e.semantic_class == SemanticClass::kTerrain) continue;
    const Eigen::AlignedBox3d b = e.mesh.Bounds();
    if (!b.isEmpty()) box.extend(Eigen::AlignedBox2d(b.min().head<2>(), b.max().head<2>()));
  }
  for (const auto& path : paths) {
    for (const auto& p : path.points_m) box.extend(p);
  }
  box.min() -= Eigen::Vector2d::Constant(options.margin_m);
  box.max() += Eigen::Vector2d::Constant(options.margin_m);
  const double px_per_m =
      std::min(options.pixels_per_m, options.max_side_px / box.sizes().maxCoeff());
  Canvas canvas(box, px_per_m);

  for (const Entity& e : world.entities) {
    if (e.semantic_class == SemanticClass::kRoad) canvas.Triangles(e.mesh, kRoad);
  }
  for (const LaneMarking& m : world.lanes) {
    const cv::Scalar color = m.yellow ? kYellowPaint : kWhitePaint;
    const int thickness = std::max(1, static_cast<int>(std::lround(m.width_m * px_per_m)));
    if (m.dash_corners.empty()) {
      std::vector<Eigen::Vector2d> centre;
      for (size_t i = 0; i < m.left_contour.size(); ++i) {
        centre.push_back(0.5 * (m.left_contour[i] + m.right_contour[i]).head<2>());
      }
      canvas.Polyline(centre, color, thickness);
    } else {
      for (const auto& c : m.dash_corners) {
        canvas.Polyline({0.5 * (c[0] + c[1]).head<2>(), 0.5 * (c[2] + c[3]).head<2>()}, color,
                        thickness);
      }
    }
  }
  for (const Entity& e : world.entities) {
    const SemanticClass c = e.semantic_class;
    if (IsGroundClass(c)) canvas.Triangles(e.mesh, kWhitePaint);
    if (c == SemanticClass::kBuilding) {
      canvas.Polygon(Corners2d(e.footprints.at(0)), kBuilding);
      canvas.Polyline(Corners2d(e.footprints.at(0)), cv::Scalar(90, 90, 100), 1);
    }
    if (c == SemanticClass::kTree) {
      canvas.Dot(e.footprints.at(0).center_m, e.footprints.at(0).half_extent_m.x() * px_per_m,
                 kTree);
    }
    if (c == SemanticClass::kFence) canvas.Polygon(Corners2d(e.footprints.at(0)), kFence);
    if (c == SemanticClass::kParkedCar) canvas.Polygon(Corners2d(e.footprints.at(0)), kCar);
  }
  // Poles on top, as dots large enough to find, with their lamp arm or panel direction.
  for (const Entity& e : world.entities) {
    const SemanticClass c = e.semantic_class;
    if (!IsPoleClass(c)) continue;
    const cv::Scalar color = c == SemanticClass::kStreetLamp ? kLamp
                             : c == SemanticClass::kSignPole ? kSign
                                                             : kTrafficLight;
    const Eigen::Vector2d base = e.keypoints.at(0).p_world.head<2>();
    const Eigen::Vector2d tip = e.keypoints.at(2).p_world.head<2>();
    canvas.Polyline({base, tip}, color, 2);
    canvas.Dot(base, std::max(3.0, 0.6 * px_per_m), color);
  }
  for (size_t i = 0; i < paths.size(); ++i) {
    const cv::Scalar color = kPathColors[i % kPathColors.size()];
    canvas.Polyline(paths[i].points_m, color, 3);
    // Arrowheads every ~150 m show the direction of travel.
    double travelled = 0.0, next = 50.0;
    for (size_t k = 1; k < paths[i].points_m.size(); ++k) {
      travelled += (paths[i].points_m[k] - paths[i].points_m[k - 1]).norm();
      if (travelled < next) continue;
      next += 150.0;
      const Eigen::Vector2d a = paths[i].points_m[k - 1], b = paths[i].points_m[k];
      const Eigen::Vector2d dir = (b - a).normalized();
      const Eigen::Vector2d from = b - dir * (12.0 / px_per_m);
      cv::arrowedLine(canvas.image(), canvas.Px(from), canvas.Px(b), color, 3, cv::LINE_AA,
                      Canvas::kShift, 0.8);
    }
  }
  DrawLegend(canvas.image(), paths, px_per_m);
  return canvas.image();
}

}  // namespace semroad::sim
