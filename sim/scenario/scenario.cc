#include "sim/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

#include "core/common/file_io.h"

namespace semroad::sim {
namespace {

// Thrown inside the parser only; ParseScenario turns it into an Error.
struct ParseError {
  std::string message;
};

// A YAML mapping read key by key: every read names the key path and line in its error, and
// Finish() refuses keys nobody read (typos must not be ignored silently).
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (!node_.IsMap()) Fail(node_, path_, "expected a mapping of keys");
  }

  bool Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  double Number(const std::string& key, double fallback, double lo, double hi) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      Fail(n, Path(key), "expected a number, got '" + Text(n) + "'");
    }
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << "expected a number in [" << lo << ", " << hi << "], got " << v;
      Fail(n, Path(key), s.str());
    }
    return v;
  }

  int Integer(const std::string& key, int fallback, int lo, int hi) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
      Fail(n, Path(key), "expected an integer, got '" + Text(n) + "'");
    }
    if (v < lo || v > hi) {
      Fail(n, Path(key),
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               std::to_string(v));
    }
    return static_cast<int>(v);
  }

  uint64_t Seed(const std::string& key, uint64_t fallback) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    unsigned long long v = 0;
    if (!n.IsScalar() || Text(n).find('-') != std::string::npos ||
        !YAML::convert<unsigned long long>::decode(n, v)) {
      Fail(n, Path(key), "expected a non-negative integer seed, got '" + Text(n) + "'");
    }
    return v;
  }

  std::string String(const std::string& key, const std::string& fallback, bool required = false) {
    const YAML::Node n = Take(key);
    if (!n) {
      if (required) Fail(node_, Path(key), "is required");
      return fallback;
    }
    if (!n.IsScalar() || Text(n).empty()) Fail(n, Path(key), "expected a non-empty string");
    return n.Scalar();
  }

  bool Bool(const std::string& key, bool fallback) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      Fail(n, Path(key), "expected true or false, got '" + Text(n) + "'");
    }
    return v;
  }

  // One of `choices`, returned as its index.
  int Choice(const std::string& key, int fallback, const std::vector<std::string>& choices) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    const std::string text = n.IsScalar() ? n.Scalar() : "";
    for (size_t i = 0; i < choices.size(); ++i) {
      if (text == choices[i]) return static_cast<int>(i);
    }
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    Fail(n, Path(key), "expected one of " + list + ", got '" + Text(n) + "'");
    return fallback;
  }

  // A [lo, hi] pair of numbers, each within [min, max].
  std::pair<double, double> Range(const std::string& key,
                                  std::pair<double, double> fallback,
                                  double min,
                                  double max) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    if (!n.IsSequence() || n.size() != 2) Fail(n, Path(key), "expected [low, high]");
    std::pair<double, double> v;
    for (int i = 0; i < 2; ++i) {
      double x = 0;
      if (!YAML::convert<double>::decode(n[i], x))
        Fail(n[i], Path(key), "expected a number, got '" + Text(n[i]) + "'");
      (i == 0 ? v.first : v.second) = x;
    }
    if (v.first > v.second || v.first < min || v.second > max) {
      std::ostringstream s;
      s << "expected low <= high within [" << min << ", " << max << "]";
      Fail(n, Path(key), s.str());
    }
    return v;
  }

  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback, double limit) {
    return Vector<3>(key, fallback, limit);
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const std::string& key,
                                     const Eigen::Matrix<double, N, 1>& fallback,
                                     double limit) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    if (!n.IsSequence() || n.size() != N)
      Fail(n, Path(key), N == 2 ? "expected [x, y]" : "expected [x, y, z]");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      if (!YAML::convert<double>::decode(n[i], v[i]) || std::abs(v[i]) > limit) {
        Fail(n[i], Path(key),
             "expected a number within +-" + std::to_string(limit) + ", got '" + Text(n[i]) + "'");
      }
    }
    return v;
  }

  MapReader Map(const std::string& key) {
    const YAML::Node n = Take(key);
    return MapReader(n ? n : YAML::Node(YAML::NodeType::Map), Path(key), source_);
  }

  // Elements of a sequence of mappings.
  std::vector<MapReader> List(const std::string& key, bool required) {
    const YAML::Node n = Take(key);
    std::vector<MapReader> out;
    if (!n) {
      if (required) Fail(node_, Path(key), "is required (a list)");
      return out;
    }
    if (!n.IsSequence()) Fail(n, Path(key), "expected a list");
    for (size_t i = 0; i < n.size(); ++i)
      out.emplace_back(n[i], Path(key) + "[" + std::to_string(i) + "]", source_);
    return out;
  }

  void Finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!taken_.count(key)) Fail(kv.first, Path(key), "unknown key");
    }
  }

  [[noreturn]] void Fail(const YAML::Node& n,
                         const std::string& path,
                         const std::string& what) const {
    const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : node_.Mark().line + 1;
    throw ParseError{source_ + ":" + std::to_string(line) + ": " + path + ": " + what};
  }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Take(const std::string& key) {
    taken_.insert(key);
    return node_[key];
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  static std::string Text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }

  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> taken_;
};

WorldOptions ReadWorld(MapReader m) {
  WorldOptions w;
  w.seed = m.Seed("seed", w.seed);
  {
    MapReader o = m.Map("origin");
    w.origin.latitude_deg = o.Number("latitude_deg", w.origin.latitude_deg, -85, 85);
    w.origin.longitude_deg = o.Number("longitude_deg", w.origin.longitude_deg, -180, 180);
    w.origin.altitude_m = o.Number("altitude_m", w.origin.altitude_m, -500, 9000);
    o.Finish();
  }
  {
    MapReader l = m.Map("loop");
    w.loop_width_m = l.Number("width_m", w.loop_width_m, 150, 5000);
    w.loop_height_m = l.Number("height_m", w.loop_height_m, 150, 5000);
    w.corner_radius_m = l.Number("corner_radius_m", w.corner_radius_m, 15, 500);
    w.corner_clothoid_m = l.Number("clothoid_m", w.corner_clothoid_m, 0, 200);
    w.corner_jitter_m = l.Number("jitter_m", w.corner_jitter_m, 0, 200);
    l.Finish();
  }
  w.cross_streets = m.Integer("cross_streets", w.cross_streets, 0, 2);
  w.cross_street_overhang_m =
      m.Number("cross_street_overhang_m", w.cross_street_overhang_m, 20, 1000);
  {
    MapReader l = m.Map("lanes");
    w.lanes_per_direction = l.Integer("per_direction", w.lanes_per_direction, 1, 4);
    w.cross_lanes_per_direction =
        l.Integer("cross_per_direction", w.cross_lanes_per_direction, 1, 4);
    w.lane_width_m = l.Number("width_m", w.lane_width_m, 2.5, 5.0);
    l.Finish();
  }
  w.design_speed_kmh = m.Number("design_speed_kmh", w.design_speed_kmh, 20, 130);
  {
    MapReader e = m.Map("elevation");
    w.max_grade = e.Number("max_grade", w.max_grade, 0, 0.06);
    w.hills = e.Integer("hills", w.hills, 0, 20);
    w.vertical_curve_m = e.Number("vertical_curve_m", w.vertical_curve_m, 10, 500);
    w.max_crossfall = e.Number("max_crossfall", w.max_crossfall, 0, 0.08);
    e.Finish();
  }
  {
    MapReader p = m.Map("poles");
    std::tie(w.lamp_spacing_min_m, w.lamp_spacing_max_m) =
        p.Range("lamp_spacing_m", {w.lamp_spacing_min_m, w.lamp_spacing_max_m}, 10, 200);
    std::tie(w.lamp_height_min_m, w.lamp_height_max_m) =
        p.Range("lamp_height_m", {w.lamp_height_min_m, w.lamp_height_max_m}, 4, 20);
    w.lamp_arrangement = static_cast<LampArrangement>(
        p.Choice("lamp_arrangement", static_cast<int>(w.lamp_arrangement),
                 {"one_side", "both_sides", "staggered"}));
    w.sign_spacing_m = p.Number("sign_spacing_m", w.sign_spacing_m, 20, 2000);
    p.Finish();
  }
  w.background_density = m.Number("background_density", w.background_density, 0, 1);
  m.Finish();
  if (const std::string problem = w.Check(); !problem.empty()) m.Fail(m.node(), "world", problem);
  return w;
}

void ReadRig(MapReader m, Scenario* s) {
  sensors::Rig& rig = s->rig;
  rig = sensors::DefaultRig();
  {
    MapReader c = m.Map("camera");
    const double scale = c.Number("resolution_scale", 1.0, 0.1, 2.0);
    rig.camera = rig.camera.Scaled(scale);
    rig.camera_rate_hz = c.Number("rate_hz", rig.camera_rate_hz, 1, 60);
    c.Finish();
  }
  {
    MapReader mount = m.Map("camera_mount");
    const double forward = mount.Number("forward_m", 1.8, -5, 5);
    const double height = mount.Number("height_m", 1.5, 0.3, 4);
    const double pitch = mount.Number("pitch_down_deg", 5.0, -30, 45);
    rig.T_body_cam = sensors::ForwardCameraExtrinsics(forward, height, pitch * M_PI / 180.0);
    mount.Finish();
  }
  rig.T_body_imu.translation() = m.Vector3("imu_position_m", rig.T_body_imu.translation(), 10);
  rig.p_body_antenna = m.Vector3("antenna_position_m", rig.p_body_antenna, 10);
  {
    MapReader imu = m.Map("imu");
    s->imu.rate_hz = imu.Number("rate_hz", s->imu.rate_hz, 50, 1000);
    s->imu.noisy = imu.Bool("noisy", s->imu.noisy);
    s->imu_time_offset_s = imu.Number("time_offset_s", 0.0, -0.1, 0.1);
    imu.Finish();
  }
  {
    MapReader gnss = m.Map("gnss");
    s->rtk.base_station_m = gnss.Vector3("base_station_m", s->rtk.base_station_m, 1e5);
    for (MapReader z : gnss.List("outages", false)) {
      sensors::OutageZone zone;
      zone.center_m = z.Vector<2>("center_m", Eigen::Vector2d::Zero(), 1e5);
      zone.radius_m = z.Number("radius_m", zone.radius_m, 1, 1000);
      const std::vector<std::string> kinds = {"tunnel", "bridge", "urban_canyon"};
      zone.kind = kinds[z.Choice("kind", 0, kinds)];
      // Which receivers lose the sky there: a zone only the localization drives' consumer
      // receiver meets keeps the map's RTK whole (a mapping van mapping the road by night).
      const int receivers = z.Choice("receivers", 0, {"all", "consumer", "rtk"});
      z.Finish();
      if (receivers != 1) s->rtk.outages.push_back(zone);
      if (receivers != 2) s->gps.outages.push_back(zone);
    }
    gnss.Finish();
  }
  m.Finish();
}

RouteOptions ReadRoute(MapReader m) {
  RouteOptions r;
  r.name = m.String("name", "", true);
  r.road = m.String("road", "", true);
  r.forward = m.Choice("direction", 0, {"forward", "backward"}) == 0;
  r.lane = m.Integer("lane", 0, 0, 3);
  r.start_s_m = m.Number("start_s_m", 0.0, 0, 1e6);
  const bool has_laps = m.Has("laps"), has_length = m.Has("length_m");
  if (has_laps == has_length) m.Fail(m.node(), m.path(), "give exactly one of length_m and laps");
  r.length_m = m.Number("length_m", 0.0, 10, 1e6);
  r.laps = m.Number("laps", 0.0, 0.01, 100);
  for (MapReader c : m.List("lane_changes", false)) {
    LaneChange change;
    change.at_m = c.Number("at_m", 0.0, 0, 1e6);
    change.to_lane = c.Integer("to_lane", 0, 0, 3);
    change.length_m = c.Number("length_m", change.length_m, 10, 500);
    c.Finish();
    r.lane_changes.push_back(change);
  }
  for (MapReader t : m.List("turns", false)) {
    Turn turn;
    turn.road = t.String("road", "", true);
    turn.forward = t.Choice("direction", 0, {"forward", "backward"}) == 0;
    turn.lane = t.Integer("lane", 0, 0, 3);
    turn.length_m = t.Number("length_m", turn.length_m, 10, 1e6);
    t.Finish();
    r.turns.push_back(turn);
  }
  m.Finish();
  return r;
}

void ReadRender(MapReader m, Scenario* s) {
  RenderOptions& r = s->render;
  r.scene.threads = m.Integer("threads", r.scene.threads, 1, 16);
  s->labels.threads = r.scene.threads;
  r.scene.shadow_map_px = m.Integer("shadow_map_px", r.scene.shadow_map_px, 0, 8192);
  r.scene.draw_distance_m = m.Number("draw_distance_m", r.scene.draw_distance_m, 20, 5000);
  r.supersampling = m.Integer("supersampling", r.supersampling, 1, 4);
  r.effects.read_noise_dn = m.Number("read_noise_dn", r.effects.read_noise_dn, 0, 50);
  r.effects.vignetting = m.Number("vignetting", r.effects.vignetting, 0, 0.9);
  r.effects.motion_blur_samples =
      m.Integer("motion_blur_samples", r.effects.motion_blur_samples, 1, 32);
  r.effects.exposure_time_s = m.Number("exposure_time_s", r.effects.exposure_time_s, 0, 0.1);
  s->labels.max_range_m = m.Number("label_range_m", s->labels.max_range_m, 5, 500);
  m.Finish();
  if (const std::string problem = r.Check(); !problem.empty()) m.Fail(m.node(), "render", problem);
}

DriveOptions ReadDrive(MapReader m) {
  DriveOptions d;
  d.name = m.String("name", "", true);
  d.role = static_cast<DriveRole>(m.Choice("role", 0, {"mapping", "localization"}));
  d.route = m.String("route", "", true);
  d.season =
      static_cast<Season>(m.Choice("season", 0, {"summer", "autumn", "winter", "rain", "night"}));
  d.time_of_day_h = m.Number("time_of_day_h", d.time_of_day_h, 0, 24);
  d.traffic_density = m.Number("traffic_density", d.traffic_density, 0, 1);
  d.paint_wear = m.Number("paint_wear", d.paint_wear, 0, 1);
  d.speed.cruise_speed_mps = m.Number("cruise_speed_kmh", 40.0, 10, 120) / 3.6;
  d.speed.stop_duration_s = m.Number("stop_duration_s", d.speed.stop_duration_s, 0, 120);
  d.rtk = m.Choice("gnss", d.role == DriveRole::kMapping ? 0 : 1, {"rtk", "consumer"}) == 0;
  const bool has_float = m.Has("rtk_float");
  for (MapReader e : m.List("rtk_float", false)) {
    sensors::FloatEpisode episode;
    episode.at_s = e.Number("at_s", 0.0, 0, 1e5);
    episode.duration_s = e.Number("duration_s", episode.duration_s, 0.1, 600);
    episode.sigma_m = e.Number("sigma_m", episode.sigma_m, 0.01, 10);
    if (!d.rtk_float.empty() &&
        episode.at_s < d.rtk_float.back().at_s + d.rtk_float.back().duration_s)
      e.Fail(e.node(), e.path() + ".at_s", "expected after the end of the episode before it");
    e.Finish();
    d.rtk_float.push_back(episode);
  }
  if (has_float && !d.rtk)
    m.Fail(m.node(), m.path() + ".rtk_float", "float episodes need the rtk receiver");
  for (MapReader e : m.List("gps_jumps", false)) {
    DriveOptions::GpsJump jump;
    jump.at_s = e.Number("at_s", 0.0, 0, 1e5);
    jump.duration_s = e.Number("duration_s", jump.duration_s, 0.1, 600);
    jump.offset_m = e.Number("offset_m", jump.offset_m, 0, 1e4);
    jump.direction_deg = e.Number("direction_deg", jump.direction_deg, -360, 360);
    e.Finish();
    d.gps_jumps.push_back(jump);
  }
  for (MapReader e : m.List("camera_dropouts", false)) {
    DriveOptions::CameraDropout dropout;
    dropout.at_s = e.Number("at_s", 0.0, 0, 1e5);
    dropout.duration_s = e.Number("duration_s", dropout.duration_s, 0.1, 600);
    e.Finish();
    d.camera_dropouts.push_back(dropout);
  }
  d.seed = m.Seed("seed", d.seed);
  m.Finish();
  return d;
}

}  // namespace

const RouteOptions* Scenario::FindRoute(const std::string& name) const {
  for (const auto& r : routes) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

const DriveOptions* Scenario::FindDrive(const std::string& name) const {
  for (const auto& d : drives) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

Result<Scenario> ParseScenario(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Error{source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  }
  try {
    if (!root || root.IsNull()) return Error{source + ": empty file, expected a scenario"};
    MapReader m(root, "", source);
    Scenario s;
    s.source = source;
    const int version = m.Integer("version", 0, 0, 1000);
    if (version != 1)
      m.Fail(root["version"] ? root["version"] : root, "version",
             "expected 1 (the only scenario format so far)");
    s.name = m.String("name", "", true);
    // `world: {from: OTHER.yaml}` (or rig, routes): that section of another scenario file, by a
    // path relative to this one, so scenarios that drive one world share it. One level only.
    std::deque<std::string> sources;  // of the sections read elsewhere, alive as their readers
    std::deque<YAML::Node> roots;
    const auto shared = [&](const std::string& key) -> std::optional<MapReader> {
      const YAML::Node n = root[key];
      if (!n || !n.IsMap() || !n["from"]) return std::nullopt;
      MapReader here = m.Map(key);
      const std::string from = here.String("from", "", true);
      here.Finish();
      const std::filesystem::path path =
          std::filesystem::path(source).parent_path() / std::filesystem::path(from);
      Result<std::string> text = ReadFile(path.string());
      if (!text.ok()) here.Fail(n["from"], key + ".from", text.error().message);
      try {
        roots.push_back(YAML::Load(text.value()));
      } catch (const YAML::Exception& e) {
        here.Fail(n["from"], key + ".from", path.string() + " is not valid YAML: " + e.msg);
      }
      const YAML::Node section = roots.back()[key];
      if (!section) here.Fail(n["from"], key + ".from", path.string() + " has no " + key);
      if (section.IsMap() && section["from"])
        here.Fail(n["from"], key + ".from",
                  path.string() + "'s " + key + " is itself from another file");
      sources.push_back(path.string());
      s.shared_from.push_back(path.string());
      roots.push_back(YAML::Node(YAML::NodeType::Map));
      roots.back()[key] = section;
      return MapReader(roots.back(), "", sources.back());
    };
    if (std::optional<MapReader> other = shared("world")) {
      s.world = ReadWorld(other->Map("world"));
    } else {
      s.world = ReadWorld(m.Map("world"));
    }
    if (std::optional<MapReader> other = shared("rig")) {
      ReadRig(other->Map("rig"), &s);
    } else {
      ReadRig(m.Map("rig"), &s);
    }
    ReadRender(m.Map("render"), &s);
    std::optional<MapReader> other_routes = shared("routes");
    const std::vector<MapReader> route_nodes =
        other_routes ? other_routes->List("routes", true) : m.List("routes", true);
    for (const MapReader& r : route_nodes) s.routes.push_back(ReadRoute(r));
    const std::vector<MapReader> drive_nodes = m.List("drives", true);
    for (const MapReader& d : drive_nodes) s.drives.push_back(ReadDrive(d));
    m.Finish();
    std::set<std::string> names;
    for (size_t i = 0; i < s.routes.size(); ++i) {
      if (!names.insert("route:" + s.routes[i].name).second) {
        route_nodes[i].Fail(route_nodes[i].node()["name"], route_nodes[i].path() + ".name",
                            "duplicate route name '" + s.routes[i].name + "'");
      }
    }
    for (size_t i = 0; i < s.drives.size(); ++i) {
      const MapReader& node = drive_nodes[i];
      if (!names.insert("drive:" + s.drives[i].name).second) {
        node.Fail(node.node()["name"], node.path() + ".name",
                  "duplicate drive name '" + s.drives[i].name + "'");
      }
      if (!s.FindRoute(s.drives[i].route)) {
        node.Fail(node.node()["route"], node.path() + ".route",
                  "no route named '" + s.drives[i].route + "'");
      }
    }
    if (s.drives.empty()) m.Fail(root["drives"], "drives", "expected at least one drive");
    return s;
  } catch (const ParseError& e) {
    return Error{e.message};
  }
}

Result<Scenario> LoadScenario(const std::string& path) {
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  return ParseScenario(text.value(), path);
}

}  // namespace semroad::sim
