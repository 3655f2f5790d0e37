#include "core/map/map_gltf.h"

#include <cmath>
#include <map>

#include "core/common/file_io.h"
#include "core/geometry/catmull_rom.h"
#include "core/geometry/se3.h"
#include "core/io/glb_builder.h"

namespace semroad {
namespace {

using tinygltf::Value;

// Markers big enough to find from a street's height, small enough not to hide each other.
constexpr double kMarkerM = 0.25;
constexpr double kGroundMarkerThicknessM = 0.02;
constexpr double kRibbonWidthM = 0.1, kRibbonStepM = 0.25, kRibbonLiftM = 0.01;

Mesh LandmarkMarker(const MapLandmark& l) {
  if (IsGroundClass(l.semantic_class))
    return MakeBox(l.p_world, {kMarkerM / 2, kMarkerM / 2, kGroundMarkerThicknessM / 2}, 0.0);
  return MakeBox(l.p_world, Eigen::Vector3d::Constant(kMarkerM / 2), 0.0);
}

// A ribbon of the paint's width from the curve towards its paint side, just above the road.
Mesh SplineRibbon(const MapSpline& s) {
  Mesh mesh;
  const CatmullRomSpline spline(s.control_points, s.tension);
  const int n = std::max(2, static_cast<int>(spline.Length() / kRibbonStepM) + 1);
  const auto edge = [&](int i) {
    const double t = spline.t_min() + (spline.t_max() - spline.t_min()) * i / (n - 1);
    const Eigen::Vector3d p = spline.Position(t) + Eigen::Vector3d(0, 0, kRibbonLiftM);
    const Eigen::Vector3d tangent = spline.Derivative(t);
    Eigen::Vector3d left(-tangent.y(), tangent.x(), 0.0);
    if (left.norm() > 1e-9) left.normalize();
    return std::pair<Eigen::Vector3d, Eigen::Vector3d>(
        p, p + (s.paint_left ? 1.0 : -1.0) * kRibbonWidthM * left);
  };
  auto a = edge(0);
  for (int i = 1; i < n; ++i) {
    const auto b = edge(i);
    // Counter-clockwise seen from above whichever side the paint is on.
    if (s.paint_left)
      mesh.AddQuad(a.first, b.first, b.second, a.second);
    else
      mesh.AddQuad(a.second, b.second, b.first, a.first);
    a = b;
  }
  return mesh;
}

}  // namespace

std::string MapToGlb(const SemanticMap& map) {
  GlbBuilder builder("semroad map");
  std::vector<int> children;
  // One node per class, the classical points apart from the deep keypoints.
  std::map<std::pair<bool, SemanticClass>, Mesh> markers;
  std::map<std::pair<bool, SemanticClass>, int> counts;
  for (const MapLandmark& l : map.landmarks) {
    const std::pair<bool, SemanticClass> key(l.index == kClassicalPointIndex, l.semantic_class);
    markers[key].Append(LandmarkMarker(l));
    counts[key]++;
  }
  for (const auto& [key, mesh] : markers) {
    const auto& [classical, c] = key;
    Value::Object extras = EntityExtras(c, -1);
    extras["landmarks"] = Value(counts[key]);
    children.push_back(builder.Node(
        std::string(classical ? "classical_points_" : "landmarks_") + SemanticClassName(c),
        {{&mesh, builder.Material(c, false)}}, std::move(extras)));
  }
  for (size_t i = 0; i < map.splines.size(); ++i) {
    const MapSpline& s = map.splines[i];
    const Mesh ribbon = SplineRibbon(s);
    Value::Object extras = EntityExtras(s.semantic_class, static_cast<int>(i));
    extras["paint_left"] = Value(s.paint_left);
    extras["control_points"] = Value(static_cast<int>(s.control_points.size()));
    children.push_back(builder.Node(
        std::string(SemanticClassName(s.semantic_class)) + "_spline_" + std::to_string(i),
        {{&ribbon, builder.Material(s.semantic_class, false)}}, std::move(extras)));
  }
  Mesh observers;
  for (const MapObserver& o : map.observers) {
    const Eigen::Vector3d forward = ExpSO3(o.rotvec_world_cam) * Eigen::Vector3d::UnitZ();
    observers.Append(
        MakeBox(o.p_world_cam, {0.3, 0.15, 0.1}, std::atan2(forward.y(), forward.x())));
  }
  Value::Object observer_extras;
  observer_extras["observers"] = Value(static_cast<int>(map.observers.size()));
  children.push_back(builder.Node(
      "observers", {{&observers, builder.ColorMaterial("observer", 0.9, 0.1, 0.6, 0.5)}},
      std::move(observer_extras)));
  Value::Object scene_extras = GeoreferenceExtras(map.origin);
  return builder.Finish(children, "map", std::move(scene_extras));
}

Status WriteMapGlb(const SemanticMap& map, const std::string& path) {
  return WriteFileAtomic(path, MapToGlb(map));
}

}  // namespace semroad
