#pragma once

#include <Eigen/Core>

namespace semroad::sim {

/// Appearance presets a drive names. They change the background strongly and the standardized
/// road elements (paint, signs, poles) only mildly, as on real roads.
enum class Season { kSummer, kAutumn, kWinter, kRain, kNight };
inline constexpr Season kAllSeasons[] = {Season::kSummer, Season::kAutumn, Season::kWinter,
                                         Season::kRain, Season::kNight};
const char* SeasonName(Season s);

/// How the world looks for one drive: light, sky, weather, vegetation, paint. Radiances are
/// linear RGB in arbitrary units (the camera's auto exposure scales them).
struct Appearance {
  Season season = Season::kSummer;
  Eigen::Vector3d sun_direction_world = Eigen::Vector3d::UnitZ();  // towards the sun, ENU
  Eigen::Vector3f sun_radiance = Eigen::Vector3f::Zero();  // zero below the horizon or overcast
  Eigen::Vector3f sky_zenith = Eigen::Vector3f::Zero();
  Eigen::Vector3f sky_horizon = Eigen::Vector3f::Zero();
  Eigen::Vector3f ambient_ground = Eigen::Vector3f::Zero();  // light bounced from below
  Eigen::Vector3f fog_color = Eigen::Vector3f::Zero();
  float fog_density_per_m = 0.0f;
  float snow = 0.0f;         // 0..1: snow on everything that faces up, except the driven road
  float wetness = 0.0f;      // 0..1: darker, specular asphalt
  float bare_trees = 0.0f;   // 0..1: deciduous crowns lose their leaves
  float autumn = 0.0f;       // 0..1: foliage and grass turn
  float paint_wear = 0.0f;   // 0..1: share of worn-off paint
  bool lamps_on = false;     // street lamps and the vehicle's headlights
  float cloud_cover = 0.0f;  // 0..1
};

/// The sun's direction (unit, ENU, towards the sun) at `time_of_day_h` local solar time on the
/// preset's day of the year (summer: June solstice, autumn: equinox, winter: December solstice)
/// at `latitude_deg`.
Eigen::Vector3d SunDirection(Season season, double time_of_day_h, double latitude_deg);

/// The appearance of a preset at a time of day. Night ignores the time (the sun is down); the
/// other presets are dark too when the time puts the sun below the horizon.
Appearance MakeAppearance(Season season,
                          double time_of_day_h,
                          double latitude_deg,
                          double paint_wear);

}  // namespace semroad::sim
