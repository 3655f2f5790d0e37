#include "core/map/map_view.h"

#include <algorithm>
#include <map>

#include "core/geometry/catmull_rom.h"
#include "core/plot/top_view_canvas.h"

namespace semroad {
namespace {

// BGR; poles in the colours of the world top view (TopViewColors).
const cv::Scalar kObserver(230, 120, 20);
const cv::Scalar kSolidLane(60, 60, 60);
const cv::Scalar kDashedLane(0, 140, 230);
const cv::Scalar kDashCorner(150, 110, 0);
const cv::Scalar kGroundSign(40, 130, 40);

cv::Scalar ColorOf(SemanticClass c) {
  if (c == SemanticClass::kStreetLamp) return TopViewColors::kLamp;
  if (c == SemanticClass::kSignPole) return TopViewColors::kSign;
  if (c == SemanticClass::kTrafficLight) return TopViewColors::kTrafficLight;
  if (c == SemanticClass::kLaneDashed) return kDashCorner;
  return kGroundSign;
}

std::vector<Eigen::Vector2d> SplinePoints(const MapSpline& s) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector3d& p : CatmullRomSpline(s.control_points, s.tension).Sample(0.5))
    out.push_back(p.head<2>());
  return out;
}

}  // namespace

cv::Mat DrawMapTopView(const SemanticMap& map, const MapViewOptions& options) {
  Eigen::AlignedBox2d box;
  for (const MapObserver& o : map.observers) box.extend(o.p_world_cam.head<2>());
  for (const MapLandmark& l : map.landmarks) box.extend(l.p_world.head<2>());
  for (const MapSpline& s : map.splines) {
    for (const Eigen::Vector3d& c : s.control_points) box.extend(c.head<2>());
  }
  TopViewCanvas canvas =
      TopViewCanvas::Around(box, options.margin_m, options.pixels_per_m, options.max_side_px);
  const double px_per_m = canvas.scale();

  for (const MapSpline& s : map.splines) {
    const bool dashed = s.semantic_class == SemanticClass::kLaneDashed;
    canvas.Polyline(SplinePoints(s), dashed ? kDashedLane : kSolidLane, 2);
  }
  std::vector<Eigen::Vector2d> path;
  for (const MapObserver& o : map.observers) path.push_back(o.p_world_cam.head<2>());
  canvas.Polyline(path, kObserver, 1);
  for (const Eigen::Vector2d& p : path) canvas.Dot(p, 2.5, kObserver);
  // Small paint first, poles on top, large enough to find.
  std::map<SemanticClass, int> count;
  for (const bool poles : {false, true}) {
    for (const MapLandmark& l : map.landmarks) {
      if (IsPoleClass(l.semantic_class) != poles) continue;
      if (l.index == kClassicalPointIndex) {  // a corner of its object, not one to count
        canvas.Dot(l.p_world.head<2>(), 1.5, ColorOf(l.semantic_class));
        continue;
      }
      canvas.Dot(l.p_world.head<2>(), poles ? std::max(3.0, 0.5 * px_per_m) : 1.5,
                 ColorOf(l.semantic_class));
      count[l.semantic_class] += 1;
    }
  }
  const auto counted = [&](const std::string& what, std::initializer_list<SemanticClass> classes) {
    int n = 0;
    for (SemanticClass c : classes) n += count.count(c) ? count.at(c) : 0;
    return what + " (" + std::to_string(n) + ")";
  };
  int solid = 0, dashed = 0;
  for (const MapSpline& s : map.splines)
    (s.semantic_class == SemanticClass::kLaneDashed ? dashed : solid)++;
  const std::vector<LegendItem> items = {
      {"observers (" + std::to_string(map.observers.size()) + ")", kObserver},
      {"solid lane splines (" + std::to_string(solid) + ")", kSolidLane},
      {"dashed lane splines (" + std::to_string(dashed) + ")", kDashedLane},
      {counted("dash corners", {SemanticClass::kLaneDashed}), kDashCorner},
      {counted("ground sign points", {SemanticClass::kArrowStraight, SemanticClass::kArrowLeft,
                                      SemanticClass::kArrowRight, SemanticClass::kDiamond,
                                      SemanticClass::kStopLine, SemanticClass::kCrosswalk}),
       kGroundSign},
      {counted("street lamp points", {SemanticClass::kStreetLamp}), TopViewColors::kLamp},
      {counted("sign pole points", {SemanticClass::kSignPole}), TopViewColors::kSign},
      {counted("traffic light points", {SemanticClass::kTrafficLight}),
       TopViewColors::kTrafficLight}};
  DrawLegend(canvas.image(), items, px_per_m);
  return canvas.image();
}

}  // namespace semroad
