#include "sim/world/topview.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/plot/top_view_canvas.h"

namespace semroad::sim {
namespace {

// BGR colours, chosen to read on a light background.
const cv::Scalar kRoad(92, 92, 96);
const cv::Scalar kWhitePaint(250, 250, 250);
const cv::Scalar kYellowPaint(40, 200, 250);
const cv::Scalar kBuilding(150, 160, 176);
const cv::Scalar kTree(70, 140, 60);
const cv::Scalar kFence(60, 90, 130);
const cv::Scalar kCar(170, 110, 60);
const std::vector<cv::Scalar> kPathColors = {
    {230, 120, 20}, {40, 170, 40}, {200, 200, 0}, {130, 30, 90}, {120, 120, 20}};

void DrawTriangles(TopViewCanvas& canvas, const Mesh& mesh, const cv::Scalar& color) {
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    canvas.Polygon(
        {mesh.positions[mesh.indices[t]].head<2>(), mesh.positions[mesh.indices[t + 1]].head<2>(),
         mesh.positions[mesh.indices[t + 2]].head<2>()},
        color);
  }
}

std::vector<Eigen::Vector2d> Corners2d(const Footprint& f) {
  const auto c = f.Corners();
  return {c.begin(), c.end()};
}

std::vector<LegendItem> LegendItems(const std::vector<TopViewPath>& paths) {
  std::vector<LegendItem> items = {{"road", kRoad},
                                   {"lane paint", kWhitePaint},
                                   {"centre line", kYellowPaint},
                                   {"street lamp", TopViewColors::kLamp},
                                   {"sign pole", TopViewColors::kSign},
                                   {"traffic light", TopViewColors::kTrafficLight},
                                   {"building", kBuilding},
                                   {"tree", kTree},
                                   {"fence", kFence},
                                   {"parked car", kCar}};
  for (size_t i = 0; i < paths.size(); ++i) {
    items.push_back({"route " + paths[i].name, kPathColors[i % kPathColors.size()]});
  }
  return items;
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
  TopViewCanvas canvas =
      TopViewCanvas::Around(box, options.margin_m, options.pixels_per_m, options.max_side_px);
  const double px_per_m = canvas.scale();

  for (const Entity& e : world.entities) {
    if (e.semantic_class == SemanticClass::kRoad) DrawTriangles(canvas, e.mesh, kRoad);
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
    if (IsGroundClass(c)) DrawTriangles(canvas, e.mesh, kWhitePaint);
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
    const cv::Scalar color = c == SemanticClass::kStreetLamp ? TopViewColors::kLamp
                             : c == SemanticClass::kSignPole ? TopViewColors::kSign
                                                             : TopViewColors::kTrafficLight;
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
                      TopViewCanvas::kShift, 0.8);
    }
  }
  DrawLegend(canvas.image(), LegendItems(paths), px_per_m);
  return canvas.image();
}

}  // namespace semroad::sim
