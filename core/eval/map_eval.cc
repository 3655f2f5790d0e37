#include "core/eval/map_eval.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "core/common/file_io.h"
#include "core/geometry/catmull_rom.h"
#include "core/geometry/point_grid.h"

namespace semroad {
namespace {

using nlohmann::json;

Result<json> ReadJson(const std::string& path, const std::string& format) {
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  json j;
  try {
    j = json::parse(text.value());
  } catch (const json::exception& e) {
    return Error{path + ": not valid JSON: " + e.what()};
  }
  if (!j.contains("format") || j["format"] != format)
    return Error{path + ": format: expected \"" + format + "\""};
  return j;
}

Eigen::Vector3d PointOf(const json& p) {
  const auto v = p.get<std::array<double, 3>>();
  return {v[0], v[1], v[2]};
}

SemanticClass ClassOf(const json& o) {
  const std::string name = o.at("class").get<std::string>();
  const std::optional<SemanticClass> c = SemanticClassFromName(name);
  if (!c) throw std::invalid_argument("unknown class '" + name + "'");
  return *c;
}

// The true contour segments in square cells, for nearest-contour queries within a cell's size.
class ContourGrid {
 public:
  static constexpr double kCellM = 2.0;  // also the largest distance a query reports
  explicit ContourGrid(const std::vector<WorldTruth::Contour>& contours) : contours_(contours) {
    for (size_t c = 0; c < contours.size(); ++c) {
      for (size_t i = 0; i + 1 < contours[c].points.size(); ++i) {
        const Eigen::Vector3d mid = 0.5 * (contours[c].points[i] + contours[c].points[i + 1]);
        cells_[Key(mid)].push_back({static_cast<int>(c), static_cast<int>(i)});
      }
    }
  }
  // Distance to the nearest segment whose paint lies towards `to_paint`, at most kCellM.
  double Distance(const Eigen::Vector3d& p, const Eigen::Vector2d& to_paint) const {
    double best = kCellM;
    const int64_t cx = Cell(p.x()), cy = Cell(p.y());
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(Pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const auto& [c, i] : it->second) {
          const WorldTruth::Contour& contour = contours_[c];
          if (contour.to_paint[i].dot(to_paint) <= 0.0) continue;
          const Eigen::Vector3d a = contour.points[i], ab = contour.points[i + 1] - a;
          const double u =
              std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
          best = std::min(best, (a + u * ab - p).norm());
        }
      }
    }
    return best;
  }

 private:
  static int64_t Cell(double v) { return static_cast<int64_t>(std::floor(v / kCellM)); }
  static int64_t Pack(int64_t x, int64_t y) { return x * 2000003 + y; }
  static int64_t Key(const Eigen::Vector3d& p) { return Pack(Cell(p.x()), Cell(p.y())); }
  const std::vector<WorldTruth::Contour>& contours_;
  std::unordered_map<int64_t, std::vector<std::pair<int, int>>> cells_;
};

}  // namespace

MapErrors::Stats StatsOf(std::vector<double> errors) {
  MapErrors::Stats s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum2 = 0.0;
  for (double e : errors) sum2 += e * e;
  s.rms_m = std::sqrt(sum2 / errors.size());
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  s.median_m = errors[errors.size() / 2];
  s.max_m = *std::max_element(errors.begin(), errors.end());
  return s;
}

Result<WorldTruth> ReadWorldTruth(const std::string& dir) {
  WorldTruth truth;
  const std::string entities_path = dir + "/entities.json", lanes_path = dir + "/lanes.json";
  Result<json> entities = ReadJson(entities_path, "semroad entities");
  if (!entities.ok()) return entities.error();
  Result<json> lanes = ReadJson(lanes_path, "semroad lanes");
  if (!lanes.ok()) return lanes.error();
  std::string at;  // the entry being read, for the error message
  try {
    at = entities_path + ": entities";
    for (const json& e : entities->at("entities")) {
      at = entities_path + ": entity " + std::to_string(e.at("instance_id").get<int>());
      const SemanticClass c = ClassOf(e);
      for (const json& k : e.at("keypoints"))
        truth.keypoints.push_back(
            {c, k.at("index").get<int>(), e.at("instance_id").get<int>(), PointOf(k.at("p"))});
    }
    at = lanes_path + ": lanes";
    for (const json& l : lanes->at("lanes")) {
      at = lanes_path + ": lane " + std::to_string(l.at("instance_id").get<int>());
      const SemanticClass c = ClassOf(l);
      WorldTruth::Contour left{c, {}, {}}, right{c, {}, {}};
      for (const json& p : l.at("left_contour")) left.points.push_back(PointOf(p));
      for (const json& p : l.at("right_contour")) right.points.push_back(PointOf(p));
      if (left.points.size() != right.points.size())
        throw std::invalid_argument("left and right contours differ in length");
      for (size_t i = 0; i < left.points.size(); ++i) {
        const Eigen::Vector2d across = (right.points[i] - left.points[i]).head<2>().normalized();
        left.to_paint.push_back(across);
        right.to_paint.push_back(-across);
      }
      truth.contours.push_back(std::move(left));
      truth.contours.push_back(std::move(right));
      for (const json& d : l.at("dashes")) {
        int around = 0;
        for (const json& p : d.at("corners"))
          truth.keypoints.push_back(
              {SemanticClass::kLaneDashed, DashCornerIndex(around++), -1, PointOf(p)});
      }
    }
  } catch (const std::exception& e) {
    return Error{at + ": " + e.what()};
  }
  const std::string glb = dir + "/../world.glb";
  if (std::filesystem::exists(glb)) {
    Result<std::vector<EntitySurface>> surfaces = ReadPoleSurfaces(glb);
    if (!surfaces.ok()) return surfaces.error();
    truth.pole_surfaces = std::move(surfaces.value());
  }
  return truth;
}

const WorldTruth::Keypoint* NearestKeypoint(const WorldTruth& truth,
                                            SemanticClass semantic_class,
                                            int index,
                                            const Eigen::Vector3d& p_world) {
  const WorldTruth::Keypoint* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const WorldTruth::Keypoint& k : truth.keypoints) {
    if (k.semantic_class != semantic_class || k.index != index) continue;
    if (const double d = (k.p_world - p_world).norm(); d < best) {
      best = d;
      nearest = &k;
    }
  }
  return nearest;
}

MapErrors EvaluateMap(const SemanticMap& map, const WorldTruth& truth) {
  MapErrors out;
  std::vector<double> all;
  std::map<std::string, std::vector<double>> by_class;
  std::map<const WorldTruth::Keypoint*, int> mapped;  // landmarks within kMatchedM of each
  std::vector<double> classical;
  for (const MapLandmark& l : map.landmarks) {
    if (l.index == kClassicalPointIndex) {
      if (!truth.pole_surfaces.empty())
        classical.push_back(DistanceToSurfaces(truth.pole_surfaces, l.p_world));
      continue;
    }
    const WorldTruth::Keypoint* nearest =
        NearestKeypoint(truth, l.semantic_class, l.index, l.p_world);
    if (nearest == nullptr) continue;  // a class the world does not have
    const double best = (nearest->p_world - l.p_world).norm();
    if (best <= MapErrors::kMatchedM) mapped[nearest]++;
    all.push_back(best);
    by_class[SemanticClassName(l.semantic_class)].push_back(best);
    out.landmark_points.push_back({l.p_world.head<2>(), best});
  }
  out.landmarks = StatsOf(all);
  out.classical = StatsOf(classical);
  for (const auto& [keypoint, count] : mapped) out.duplicated_keypoints += count > 1;
  for (auto& [name, errors] : by_class) out.landmarks_by_class[name] = StatsOf(errors);

  const ContourGrid grid(truth.contours);
  std::vector<Eigen::Vector2d> drive;
  for (const MapObserver& o : map.observers) drive.push_back(o.p_world_cam.head<2>());
  const PointGrid2d observers(drive, MapErrors::kNearDriveM);
  constexpr double kStepM = 0.5, kCloseM = 0.2;
  std::vector<double> lane_errors, near_drive, off_drive;
  int close = 0;
  for (const MapSpline& s : map.splines) {
    const CatmullRomSpline spline(s.control_points, s.tension);
    const double length = spline.Length();
    out.lane_length_m += length;
    const int n = std::max(2, static_cast<int>(length / kStepM) + 1);
    for (int i = 0; i < n; ++i) {
      const double t = spline.t_min() + (spline.t_max() - spline.t_min()) * i / (n - 1);
      const Eigen::Vector3d tangent = spline.Derivative(t);
      Eigen::Vector2d left(-tangent.y(), tangent.x());
      if (left.norm() < 1e-9) continue;
      left.normalize();
      const Eigen::Vector3d p = spline.Position(t);
      const double e = grid.Distance(p, s.paint_left ? left : -left);
      lane_errors.push_back(e);
      out.lane_points.push_back({p.head<2>(), e});
      (observers.Within(p.head<2>(), MapErrors::kNearDriveM).empty() ? off_drive : near_drive)
          .push_back(e);
      close += e <= kCloseM ? 1 : 0;
    }
  }
  out.lanes = StatsOf(lane_errors);
  out.lanes_near_drive = StatsOf(near_drive);
  out.lanes_off_drive = StatsOf(off_drive);
  out.lanes_within_20cm =
      lane_errors.empty() ? 0.0 : static_cast<double>(close) / lane_errors.size();
  return out;
}

}  // namespace semroad
