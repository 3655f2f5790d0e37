#include "sim/raycast/frame_labels.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/check.h"

namespace semroad::sim {
namespace {

using nlohmann::json;

double Round3(double x) { return std::round(x * 1000.0) / 1000.0; }

// Projects a world point and tests whether the camera sees it. A hit on the point's own
// instance within `own_tolerance_m` of it does not hide it (keypoints on a pole's axis lie
// inside the pole).
class Visibility {
 public:
  Visibility(const RayScene& scene,
             const PinholeRadtanCamera& camera,
             const SE3& T_world_cam,
             const LabelOptions& options)
      : scene_(scene),
        camera_(camera),
        T_world_cam_(T_world_cam),
        T_cam_world_(Inverse(T_world_cam)),
        options_(options) {}

  std::optional<KeypointLabel> Label(const Eigen::Vector3d& p_world,
                                     int index,
                                     int own_instance,
                                     double own_tolerance_m) const {
    const Eigen::Vector3d p_cam = T_cam_world_ * p_world;
    if (p_cam.norm() > options_.max_range_m) return std::nullopt;
    const std::optional<Eigen::Vector2d> pixel = camera_.Project(p_cam, nullptr, 0.1);
    if (!pixel || !camera_.InImage(*pixel)) return std::nullopt;
    KeypointLabel k;
    k.index = index;
    k.pixel = *pixel;
    k.depth_m = p_cam.z();
    const Eigen::Vector3d origin = T_world_cam_.translation();
    const double distance = p_cam.norm();
    const std::optional<RayScene::Hit> hit =
        scene_.Intersect(origin, (p_world - origin) / distance, distance - options_.epsilon_m);
    k.visible =
        !hit || (hit->instance_id == own_instance && distance - hit->distance_m < own_tolerance_m);
    return k;
  }

 private:
  const RayScene& scene_;
  const PinholeRadtanCamera& camera_;
  SE3 T_world_cam_, T_cam_world_;
  const LabelOptions& options_;
};

json KeypointJson(const KeypointLabel& k) {
  return {{"index", k.index},
          {"u", Round3(k.pixel.x())},
          {"v", Round3(k.pixel.y())},
          {"depth_m", Round3(k.depth_m)},
          {"visible", k.visible}};
}

json BoxJson(const std::array<int, 4>& b) { return json::array({b[0], b[1], b[2], b[3]}); }

}  // namespace

std::string LabelOptions::Check() const {
  if (!(max_range_m > 1.0)) return "max_range_m: expected more than 1 m";
  if (!(epsilon_m > 0.0 && epsilon_m < 1.0)) return "epsilon_m: expected in (0, 1) m";
  if (!(own_tolerance_m >= 0.0)) return "own_tolerance_m: expected >= 0";
  if (threads < 1 || threads > 16) return "threads: expected 1 to 16";
  return "";
}

bool HasKeypoints(SemanticClass c) {
  switch (c) {
    case SemanticClass::kArrowStraight:
    case SemanticClass::kArrowLeft:
    case SemanticClass::kArrowRight:
    case SemanticClass::kDiamond:
    case SemanticClass::kStopLine:
    case SemanticClass::kCrosswalk:
    case SemanticClass::kStreetLamp:
    case SemanticClass::kSignPole:
    case SemanticClass::kTrafficLight:
      return true;
    default:
      return false;
  }
}

FrameLabels ComputeLabels(const World& world,
                          const RayScene& scene,
                          const std::vector<DynamicObject>& objects,
                          const PinholeRadtanCamera& camera,
                          const SE3& T_world_cam,
                          int64_t t_ns,
                          const LabelOptions& options,
                          cv::Mat* instances) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  FrameLabels labels;
  labels.t_ns = t_ns;
  labels.width = camera.width;
  labels.height = camera.height;
  cv::Mat distance;
  const cv::Mat ids =
      scene.InstanceImage(camera, T_world_cam, options.max_range_m, options.threads, &distance);
  if (instances) *instances = ids;

  // Visible pixels, boxes and nearest distance per instance id.
  struct Extent {
    int count = 0;
    std::array<int, 4> box = {1 << 30, 1 << 30, -1, -1};
    float nearest_m = std::numeric_limits<float>::infinity();
  };
  std::vector<Extent> extents(65536);
  for (int v = 0; v < ids.rows; ++v) {
    const uint16_t* row = ids.ptr<uint16_t>(v);
    const float* d = distance.ptr<float>(v);
    for (int u = 0; u < ids.cols; ++u) {
      if (row[u] == 0) continue;
      Extent& e = extents[row[u]];
      e.count += 1;
      e.box = {std::min(e.box[0], u), std::min(e.box[1], v), std::max(e.box[2], u),
               std::max(e.box[3], v)};
      e.nearest_m = std::min(e.nearest_m, d[u]);
    }
  }

  const Visibility visibility(scene, camera, T_world_cam, options);
  for (const Entity& e : world.entities) {
    const Extent& extent = extents.at(e.instance_id);
    if (extent.count == 0) continue;
    ObjectLabel o;
    o.instance_id = e.instance_id;
    o.semantic_class = e.semantic_class;
    o.subtype = e.subtype;
    o.visible_px = extent.count;
    o.box = extent.box;
    o.distance_m = extent.nearest_m;
    if (HasKeypoints(e.semantic_class)) {
      // Ground signs are paint on the road: only their own surface may be that close.
      const bool pole = e.semantic_class == SemanticClass::kStreetLamp ||
                        e.semantic_class == SemanticClass::kSignPole ||
                        e.semantic_class == SemanticClass::kTrafficLight;
      const double tolerance = pole ? options.own_tolerance_m : 0.05;
      for (const Keypoint& k : e.keypoints) {
        if (auto label = visibility.Label(k.p_world, k.index, e.instance_id, tolerance))
          o.keypoints.push_back(*label);
      }
      labels.objects.push_back(std::move(o));
    } else if (e.semantic_class != SemanticClass::kRoad &&
               e.semantic_class != SemanticClass::kTerrain) {
      labels.others.push_back(std::move(o));
    }
  }
  for (const DynamicObject& d : objects) {
    const Extent& extent = extents.at(d.instance_id);
    if (extent.count == 0) continue;
    ObjectLabel o;
    o.instance_id = d.instance_id;
    o.semantic_class = SemanticClass::kParkedCar;  // a vehicle; "subtype" says it moves
    o.subtype = std::string("traffic_") + VehiclePrototypes().at(d.prototype).name;
    o.visible_px = extent.count;
    o.box = extent.box;
    o.distance_m = extent.nearest_m;
    labels.others.push_back(std::move(o));
  }

  const Eigen::Vector3d camera_world = T_world_cam.translation();
  for (const LaneMarking& m : world.lanes) {
    for (bool left : {true, false}) {
      const std::vector<Eigen::Vector3d>& contour = left ? m.left_contour : m.right_contour;
      LaneLabel lane;
      lane.instance_id = m.instance_id;
      lane.semantic_class = m.semantic_class;
      lane.yellow = m.yellow;
      lane.left = left;
      for (size_t i = 0; i < contour.size(); ++i) {
        if ((contour[i] - camera_world).squaredNorm() > options.max_range_m * options.max_range_m)
          continue;
        if (auto label = visibility.Label(contour[i], static_cast<int>(i), m.instance_id, 0.05))
          lane.samples.push_back(*label);
      }
      if (!lane.samples.empty()) labels.lanes.push_back(std::move(lane));
    }
    for (size_t d = 0; d < m.dash_corners.size(); ++d) {
      for (int c = 0; c < 4; ++c) {
        if (auto label = visibility.Label(m.dash_corners[d][c], c, m.instance_id, 0.05)) {
          labels.corners.push_back({m.instance_id, static_cast<int>(d), c, *label});
        }
      }
    }
  }
  return labels;
}

std::string LabelsToJson(const FrameLabels& labels) {
  json j;
  j["format"] = "semroad-labels";
  j["version"] = 1;
  j["t_ns"] = labels.t_ns;
  j["width"] = labels.width;
  j["height"] = labels.height;
  const auto object_json = [](const ObjectLabel& o, bool with_keypoints) {
    json jo = {{"instance_id", o.instance_id}, {"class", SemanticClassName(o.semantic_class)},
               {"subtype", o.subtype},         {"distance_m", Round3(o.distance_m)},
               {"visible_px", o.visible_px},   {"box", BoxJson(o.box)}};
    if (with_keypoints) {
      jo["keypoints"] = json::array();
      for (const KeypointLabel& k : o.keypoints) jo["keypoints"].push_back(KeypointJson(k));
    }
    return jo;
  };
  j["objects"] = json::array();
  for (const ObjectLabel& o : labels.objects) j["objects"].push_back(object_json(o, true));
  j["lanes"] = json::array();
  for (const LaneLabel& l : labels.lanes) {
    json samples = json::array();
    for (const KeypointLabel& s : l.samples) {
      samples.push_back({s.index, Round3(s.pixel.x()), Round3(s.pixel.y()), Round3(s.depth_m),
                         s.visible ? 1 : 0});
    }
    j["lanes"].push_back({{"instance_id", l.instance_id},
                          {"class", SemanticClassName(l.semantic_class)},
                          {"yellow", l.yellow},
                          {"side", l.left ? "left" : "right"},
                          {"samples", samples}});
  }
  j["corners"] = json::array();
  for (const CornerLabel& c : labels.corners) {
    j["corners"].push_back({{"lane_id", c.lane_id},
                            {"dash", c.dash},
                            {"corner", c.corner},
                            {"u", Round3(c.point.pixel.x())},
                            {"v", Round3(c.point.pixel.y())},
                            {"depth_m", Round3(c.point.depth_m)},
                            {"visible", c.point.visible}});
  }
  j["others"] = json::array();
  for (const ObjectLabel& o : labels.others) j["others"].push_back(object_json(o, false));
  return j.dump();
}

Result<FrameLabels> ParseLabels(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return Error{source + ": not valid JSON: " + e.what()};
  }
  std::string field;  // the field being read, for the error message
  try {
    field = "format";
    if (j.at("format").get<std::string>() != "semroad-labels")
      return Error{source + ": format: expected \"semroad-labels\""};
    field = "version";
    if (j.at("version").get<int>() != 1) return Error{source + ": version: expected 1"};
    FrameLabels labels;
    field = "t_ns";
    labels.t_ns = j.at("t_ns").get<int64_t>();
    field = "width";
    labels.width = j.at("width").get<int>();
    field = "height";
    labels.height = j.at("height").get<int>();
    const auto semantic_class = [&](const json& o) {
      const auto c = SemanticClassFromName(o.at("class").get<std::string>());
      if (!c)
        throw std::invalid_argument("unknown class '" + o.at("class").get<std::string>() + "'");
      return *c;
    };
    const auto object = [&](const json& o) {
      ObjectLabel l;
      l.instance_id = o.at("instance_id").get<int>();
      l.semantic_class = semantic_class(o);
      l.subtype = o.at("subtype").get<std::string>();
      l.distance_m = o.at("distance_m").get<double>();
      l.visible_px = o.at("visible_px").get<int>();
      l.box = o.at("box").get<std::array<int, 4>>();
      if (o.contains("keypoints")) {
        for (const json& k : o.at("keypoints")) {
          l.keypoints.push_back({k.at("index").get<int>(),
                                 {k.at("u").get<double>(), k.at("v").get<double>()},
                                 k.at("depth_m").get<double>(),
                                 k.at("visible").get<bool>()});
        }
      }
      return l;
    };
    for (size_t i = 0; i < j.at("objects").size(); ++i) {
      field = "objects[" + std::to_string(i) + "]";
      labels.objects.push_back(object(j["objects"][i]));
    }
    for (size_t i = 0; i < j.at("lanes").size(); ++i) {
      field = "lanes[" + std::to_string(i) + "]";
      const json& l = j["lanes"][i];
      LaneLabel lane;
      lane.instance_id = l.at("instance_id").get<int>();
      lane.semantic_class = semantic_class(l);
      lane.yellow = l.at("yellow").get<bool>();
      const std::string side = l.at("side").get<std::string>();
      if (side != "left" && side != "right") throw std::invalid_argument("side: left or right");
      lane.left = side == "left";
      for (const json& s : l.at("samples")) {
        if (!s.is_array() || s.size() != 5)
          throw std::invalid_argument("samples: [i, u, v, depth, visible]");
        lane.samples.push_back({s[0].get<int>(),
                                {s[1].get<double>(), s[2].get<double>()},
                                s[3].get<double>(),
                                s[4].get<int>() != 0});
      }
      labels.lanes.push_back(std::move(lane));
    }
    for (size_t i = 0; i < j.at("corners").size(); ++i) {
      field = "corners[" + std::to_string(i) + "]";
      const json& c = j["corners"][i];
      labels.corners.push_back({c.at("lane_id").get<int>(),
                                c.at("dash").get<int>(),
                                c.at("corner").get<int>(),
                                {c.at("corner").get<int>(),
                                 {c.at("u").get<double>(), c.at("v").get<double>()},
                                 c.at("depth_m").get<double>(),
                                 c.at("visible").get<bool>()}});
    }
    for (size_t i = 0; i < j.at("others").size(); ++i) {
      field = "others[" + std::to_string(i) + "]";
      labels.others.push_back(object(j["others"][i]));
    }
    return labels;
  } catch (const std::exception& e) {
    return Error{source + ": " + field + ": " + e.what()};
  }
}

}  // namespace semroad::sim
