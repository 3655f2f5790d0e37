#pragma once

#include <string>
#include <vector>

#include "core/geometry/geodesy.h"
#include "core/geometry/random.h"
#include "core/io/messages.h"
#include "sensors/motion.h"

namespace semroad::sensors {

/// A zone without satellite visibility (tunnel, under a bridge, urban canyon): no fix inside.
struct OutageZone {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  // world x-y
  double radius_m = 30.0;
  std::string kind = "tunnel";
};

/// A stretch of a drive where the RTK solution is float: its error wanders with `sigma_m` (per
/// horizontal axis, twice that vertically), and the receiver reports that sigma.
struct FloatEpisode {
  double at_s = 0.0;  // from the drive's start
  double duration_s = 10.0;
  double sigma_m = 0.5;
};

/// An RTK receiver like the u-blox ZED-F9P: fixed solutions of 0.01 m + 1 ppm CEP horizontally
/// (of the baseline to the base station) and twice that vertically, float episodes of 0.2-1 m,
/// no fix in outage zones.
struct RtkOptions {
  double rate_hz = 10.0;
  double cep_m = 0.01;
  double cep_ppm = 1.0;
  double vertical_factor = 2.0;
  Eigen::Vector3d base_station_m = Eigen::Vector3d(600.0, -800.0, 0.0);  // world frame
  double float_episodes_per_hour = 12.0;
  double float_duration_min_s = 5.0, float_duration_max_s = 30.0;
  double float_sigma_min_m = 0.2, float_sigma_max_m = 1.0;
  // When given, the drive's float episodes, in place of the random ones above.
  std::vector<FloatEpisode> float_schedule;
  std::vector<OutageZone> outages;
};

/// A consumer GPS receiver for localization drives: 1 Hz, a first-order Gauss-Markov bias per
/// axis plus white noise, and occasional multipath jumps of several metres.
struct ConsumerGpsOptions {
  double rate_hz = 1.0;
  double tau_s = 60.0;
  double horizontal_sigma_m = 2.0;  // of the Gauss-Markov bias, per axis
  double vertical_sigma_m = 4.0;
  double white_horizontal_m = 0.3;
  double white_vertical_m = 0.6;
  double multipath_per_hour = 20.0;
  double multipath_min_m = 3.0, multipath_max_m = 8.0;
  double multipath_duration_min_s = 2.0, multipath_duration_max_s = 10.0;
  std::vector<OutageZone> outages;
};

/// Simulates the receiver on the antenna at `p_body_antenna`, timestamps from t0_ns, positions
/// through `enu` as WGS84 latitude, longitude and ellipsoidal altitude, with the covariance the
/// receiver would report and its fix type.
std::vector<GnssMeasurement> SimulateRtk(const BodyMotion& motion,
                                         const Eigen::Vector3d& p_body_antenna,
                                         const LocalEnu& enu,
                                         const RtkOptions& options,
                                         int64_t t0_ns,
                                         Random& random);
std::vector<GnssMeasurement> SimulateConsumerGps(const BodyMotion& motion,
                                                 const Eigen::Vector3d& p_body_antenna,
                                                 const LocalEnu& enu,
                                                 const ConsumerGpsOptions& options,
                                                 int64_t t0_ns,
                                                 Random& random);

/// The horizontal CEP (50 % radius) of an isotropic 2D Gaussian is 1.1774 sigma.
inline constexpr double kCepPerSigma = 1.1774100225154747;

}  // namespace semroad::sensors
