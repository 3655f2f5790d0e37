#include "core/io/frame_labels.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace semroad {
namespace {

using nlohmann::json;

double Round3(double x) { return std::round(x * 1000.0) / 1000.0; }

json KeypointJson(const KeypointLabel& k) {
  return {{"index", k.index},
          {"u", Round3(k.pixel.x())},
          {"v", Round3(k.pixel.y())},
          {"depth_m", Round3(k.depth_m)},
          {"visible", k.visible}};
}

json BoxJson(const std::array<int, 4>& b) { return json::array({b[0], b[1], b[2], b[3]}); }

}  // namespace

bool HasKeypoints(SemanticClass c) {
  return IsMapClass(c) && c != SemanticClass::kLaneSolid && c != SemanticClass::kLaneDashed;
}

std::vector<std::vector<KeypointLabel>> VisibleRuns(const LaneLabel& lane,
                                                    int min_samples,
                                                    double max_depth_m) {
  std::vector<std::vector<KeypointLabel>> runs;
  std::vector<KeypointLabel> run;
  const auto flush = [&] {
    if (static_cast<int>(run.size()) >= min_samples) runs.push_back(run);
    run.clear();
  };
  int last = -2;
  for (const KeypointLabel& s : lane.samples) {
    const bool seen = s.visible && s.depth_m <= max_depth_m;
    if (!seen || s.index != last + 1) flush();
    if (seen) run.push_back(s);
    last = seen ? s.index : -2;
  }
  flush();
  return runs;
}

bool ContourRecedes(const LaneLabel& lane) {
  double receding = 0.0;
  for (size_t i = 1; i < lane.samples.size(); ++i) {
    const KeypointLabel &a = lane.samples[i - 1], &b = lane.samples[i];
    if (a.depth_m > 0.0 && b.depth_m > 0.0) receding += b.depth_m - a.depth_m;
  }
  return receding >= 0.0;
}

std::string LabelsToJson(const FrameLabels& labels) {
  json j;
  j["format"] = "semroad-labels";
  j["version"] = 1;
  j["t_ns"] = labels.t_ns;
  j["appearance"] = labels.appearance;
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
    field = "appearance";
    labels.appearance = j.at("appearance").get<std::string>();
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

}  // namespace semroad
