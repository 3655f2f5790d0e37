#include "sim/render/appearance.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad::sim {

const char* SeasonName(Season s) {
  switch (s) {
    case Season::kSummer:
      return "summer";
    case Season::kAutumn:
      return "autumn";
    case Season::kWinter:
      return "winter";
    case Season::kRain:
      return "rain";
    case Season::kNight:
      return "night";
  }
  return "?";
}

Eigen::Vector3d SunDirection(Season season, double time_of_day_h, double latitude_deg) {
  constexpr double kDeg = M_PI / 180.0;
  const double declination = (season == Season::kSummer   ? 23.44
                              : season == Season::kWinter ? -23.44
                                                          : 0.0) *
                             kDeg;
  const double latitude = latitude_deg * kDeg;
  const double hour_angle = (time_of_day_h - 12.0) * 15.0 * kDeg;
  // Equatorial to horizontal coordinates: x east, y north, z up.
  const double cd = std::cos(declination), sd = std::sin(declination);
  const double cl = std::cos(latitude), sl = std::sin(latitude);
  const Eigen::Vector3d d(-cd * std::sin(hour_angle), sd * cl - cd * std::cos(hour_angle) * sl,
                          sd * sl + cd * std::cos(hour_angle) * cl);
  return d.normalized();
}

Appearance MakeAppearance(Season season,
                          double time_of_day_h,
                          double latitude_deg,
                          double paint_wear) {
  SEMROAD_CHECK(paint_wear >= 0.0 && paint_wear <= 1.0) << "paint_wear must be in [0, 1]";
  Appearance a;
  a.season = season;
  a.paint_wear = static_cast<float>(paint_wear);
  a.sun_direction_world = SunDirection(season, time_of_day_h, latitude_deg);
  // Daylight falls off towards the horizon and turns warm (dusk); below -6 deg it is night.
  const double elevation = season == Season::kNight ? -0.5 : std::asin(a.sun_direction_world.z());
  const float day = static_cast<float>(std::clamp((elevation + 0.10) / 0.35, 0.0, 1.0));
  const float low = static_cast<float>(std::clamp(1.0 - elevation / 0.35, 0.0, 1.0));  // dusk
  const Eigen::Vector3f white(1.0f, 0.97f, 0.92f), orange(1.0f, 0.55f, 0.25f);
  const Eigen::Vector3f sun_colour = white + (orange - white) * low;
  a.sun_radiance = (elevation > 0.0 ? 3.2f * day : 0.0f) * sun_colour;
  a.sky_zenith = Eigen::Vector3f(0.25f, 0.45f, 0.95f) * (0.05f + 0.95f * day);
  a.sky_horizon = (Eigen::Vector3f(0.75f, 0.82f, 0.95f) +
                   (Eigen::Vector3f(1.0f, 0.6f, 0.35f) - Eigen::Vector3f(0.75f, 0.82f, 0.95f)) *
                       (0.8f * low * day)) *
                  (0.04f + 0.96f * day);
  a.ambient_ground = Eigen::Vector3f(0.30f, 0.28f, 0.22f) * (0.03f + 0.97f * day);
  a.fog_color = a.sky_horizon;
  a.fog_density_per_m = 0.0015f;
  a.lamps_on = day < 0.3f;

  switch (season) {
    case Season::kSummer:
      break;
    case Season::kAutumn:
      a.autumn = 1.0f;
      a.bare_trees = 0.3f;
      a.fog_density_per_m = 0.004f;
      break;
    case Season::kWinter:
      a.snow = 1.0f;
      a.bare_trees = 1.0f;
      a.ambient_ground = Eigen::Vector3f(0.8f, 0.82f, 0.88f) * (0.03f + 0.97f * day);
      a.fog_density_per_m = 0.005f;
      a.sky_zenith = Eigen::Vector3f(0.55f, 0.62f, 0.78f) * (0.05f + 0.95f * day);
      break;
    case Season::kRain:
      a.wetness = 1.0f;
      a.cloud_cover = 1.0f;
      a.sun_radiance *= 0.08f;
      a.sky_zenith = Eigen::Vector3f(0.42f, 0.44f, 0.47f) * (0.04f + 0.96f * day);
      a.sky_horizon = Eigen::Vector3f(0.55f, 0.56f, 0.58f) * (0.04f + 0.96f * day);
      a.fog_color = a.sky_horizon;
      a.fog_density_per_m = 0.007f;
      break;
    case Season::kNight:
      a.sun_radiance.setZero();
      a.lamps_on = true;
      a.fog_density_per_m = 0.003f;
      break;
  }
  return a;
}

}  // namespace semroad::sim
