#include "sim/world/ground_truth_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/file_io.h"

namespace semroad::sim {
namespace {

using nlohmann::json;

double Round(double v) { return std::round(v * 1e4) / 1e4; }  // 0.1 mm
json Point(const Eigen::Vector3d& p) {
  return json::array({Round(p.x()), Round(p.y()), Round(p.z())});
}

json Header(const World& world, const std::string& format) {
  json j;
  j["format"] = format;
  j["version"] = 1;
  j["frame"] = "ENU";
  j["origin"] = {{"latitude_deg", world.options.origin.latitude_deg},
                 {"longitude_deg", world.options.origin.longitude_deg},
                 {"altitude_m", world.options.origin.altitude_m}};
  return j;
}

json RoadsJson(const World& world) {
  json j = Header(world, "semroad roads");
  j["roads"] = json::array();
  for (const Road& r : world.roads) {
    json primitives = json::array();
    for (const PlanPrimitive& p : r.surface.plan.primitives()) {
      primitives.push_back({{"length_m", p.length_m},
                            {"curvature_start_per_m", p.curvature_start_per_m},
                            {"curvature_end_per_m", p.curvature_end_per_m}});
    }
    const PlanPose start = r.surface.plan.Evaluate(0.0);
    j["roads"].push_back({{"id", r.id},
                          {"name", r.name},
                          {"closed", r.closed},
                          {"length_m", r.length_m()},
                          {"lanes_forward", r.lanes_forward},
                          {"lanes_backward", r.lanes_backward},
                          {"lane_width_m", r.lane_width_m},
                          {"half_width_m", r.HalfWidth()},
                          {"start", {start.position_m.x(), start.position_m.y()}},
                          {"start_heading_rad", start.heading_rad},
                          {"plan", primitives},
                          {"max_grade", r.surface.grade.MaxAbsValue()},
                          {"max_crossfall", r.surface.crossfall.MaxAbsValue()}});
  }
  j["junctions"] = json::array();
  for (const Junction& jn : world.junctions) {
    j["junctions"].push_back({{"id", jn.id},
                              {"roads", {jn.road_a, jn.road_b}},
                              {"s_m", {jn.s_a_m, jn.s_b_m}},
                              {"half_length_m", {jn.half_length_a_m, jn.half_length_b_m}},
                              {"position", Point(jn.position_m)}});
  }
  return j;
}

json EntitiesJson(const World& world) {
  json j = Header(world, "semroad entities");
  j["entities"] = json::array();
  for (const Entity& e : world.entities) {
    if (e.semantic_class == SemanticClass::kRoad || e.semantic_class == SemanticClass::kTerrain)
      continue;
    json keypoints = json::array();
    for (const Keypoint& k : e.keypoints)
      keypoints.push_back({{"index", k.index}, {"p", Point(k.p_world)}});
    const Eigen::AlignedBox3d b = e.mesh.Bounds();
    j["entities"].push_back({{"instance_id", e.instance_id},
                             {"class", SemanticClassName(e.semantic_class)},
                             {"subtype", e.subtype},
                             {"road", e.road_id},
                             {"keypoints", keypoints},
                             {"bounds_min", Point(b.min())},
                             {"bounds_max", Point(b.max())}});
  }
  return j;
}

json LanesJson(const World& world) {
  json j = Header(world, "semroad lanes");
  j["contour_step_m"] = kContourStepM;
  j["lanes"] = json::array();
  for (const LaneMarking& m : world.lanes) {
    json left = json::array(), right = json::array(), dashes = json::array();
    for (const auto& p : m.left_contour) left.push_back(Point(p));
    for (const auto& p : m.right_contour) right.push_back(Point(p));
    for (size_t i = 0; i < m.dash_corners.size(); ++i) {
      json corners = json::array();
      for (const auto& c : m.dash_corners[i]) corners.push_back(Point(c));
      dashes.push_back({{"s_m", {m.dash_s_m[i][0], m.dash_s_m[i][1]}}, {"corners", corners}});
    }
    j["lanes"].push_back({{"instance_id", m.instance_id},
                          {"class", SemanticClassName(m.semantic_class)},
                          {"color", m.yellow ? "yellow" : "white"},
                          {"road", m.road_id},
                          {"lateral_m", m.lateral_m},
                          {"width_m", m.width_m},
                          {"s_begin_m", m.s_begin_m},
                          {"s_end_m", m.s_end_m},
                          {"left_contour", left},
                          {"right_contour", right},
                          {"dashes", dashes}});
  }
  return j;
}

}  // namespace

Status WriteWorldGroundTruth(const World& world, const std::string& dir) {
  for (const auto& [name, content] : {std::pair<std::string, json>{"roads.json", RoadsJson(world)},
                                      {"entities.json", EntitiesJson(world)},
                                      {"lanes.json", LanesJson(world)}}) {
    if (Status s = WriteFileAtomic(dir + "/" + name, content.dump(1) + "\n"); !s.ok()) return s;
  }
  return OkStatus();
}

}  // namespace semroad::sim
