#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "sensors/gnss.h"
#include "sensors/imu.h"
#include "sensors/rig.h"
#include "sim/raycast/labeler.h"
#include "sim/render/appearance.h"
#include "sim/render/frame_renderer.h"
#include "sim/trajectory/route.h"
#include "sim/trajectory/trajectory.h"
#include "sim/world/world.h"

namespace semroad::sim {

enum class DriveRole { kMapping, kLocalization };

/// One drive of a scenario: a route driven once, with its own appearance, traffic and seed.
struct DriveOptions {
  std::string name;
  DriveRole role = DriveRole::kMapping;
  std::string route;
  Season season = Season::kSummer;
  double time_of_day_h = 12.0;
  double traffic_density = 0.3;  // 0: empty roads; 1: dense
  double paint_wear = 0.15;      // share of worn-off lane paint
  SpeedOptions speed;
  /// The GNSS receiver it carries: RTK for mapping, consumer GPS for localization by default.
  bool rtk = true;
  /// RTK float episodes placed for sure (YAML `rtk_float`), in place of the receiver's random
  /// ones; empty: random.
  std::vector<sensors::FloatEpisode> rtk_float;
  /// Faults to test a localizer with (YAML `gps_jumps`, `camera_dropouts`), seconds from the
  /// drive's start: every fix of a jump moved by offset_m toward direction_deg (0 east, 90
  /// north), as a receiver locked on a reflection; no frames during a dropout.
  struct GpsJump {
    double at_s = 0.0, duration_s = 5.0, offset_m = 50.0, direction_deg = 0.0;
  };
  std::vector<GpsJump> gps_jumps;
  struct CameraDropout {
    double at_s = 0.0, duration_s = 2.0;
  };
  std::vector<CameraDropout> camera_dropouts;
  uint64_t seed = 1;
};

/// A scenario (YAML, version 1): the world, the rig, the routes and the drives. All drives share
/// the world's origin; every trajectory is in that local ENU frame.
struct Scenario {
  std::string name;
  std::string source;  // the file it was read from
  // The files its `{from: FILE}` sections were read from (world, rig, routes).
  std::vector<std::string> shared_from;
  WorldOptions world;
  sensors::Rig rig;
  sensors::ImuOptions imu;
  double imu_time_offset_s = 0.0;  // IMU clock minus camera clock
  sensors::RtkOptions rtk;
  sensors::ConsumerGpsOptions gps;
  std::vector<RouteOptions> routes;
  std::vector<DriveOptions> drives;
  RenderOptions render;  // how frames are rendered
  LabelOptions labels;   // and labelled

  const RouteOptions* FindRoute(const std::string& name) const;
  const DriveOptions* FindDrive(const std::string& name) const;
};

/// Reads and checks a scenario. Errors name the file, the line, the key and what was expected:
/// unknown keys, wrong types, values out of range, names that refer to nothing.
Result<Scenario> LoadScenario(const std::string& path);
/// The same from YAML text; `source` names it in errors.
Result<Scenario> ParseScenario(const std::string& yaml_text, const std::string& source);

}  // namespace semroad::sim
