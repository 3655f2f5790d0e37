#include "sensors/gnss.h"

#include <cmath>
#include <limits>

namespace semroad::sensors {
namespace {

bool InOutage(const std::vector<OutageZone>& zones, const Eigen::Vector3d& p) {
  for (const OutageZone& z : zones) {
    if ((p.head<2>() - z.center_m).norm() < z.radius_m) return true;
  }
  return false;
}

GnssMeasurement Fix(int64_t t_ns,
                    const LocalEnu& enu,
                    const Eigen::Vector3d& p_enu,
                    const Eigen::Vector3d& sigma,
                    FixType type) {
  GnssMeasurement m;
  m.t_ns = t_ns;
  m.fix = type;
  if (type == FixType::kNone) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.position = {nan, nan, nan};
    m.covariance_enu_m2.setConstant(nan);
    return m;
  }
  m.position = enu.ToGeodetic(p_enu);
  m.covariance_enu_m2 = sigma.cwiseAbs2().asDiagonal();
  return m;
}

template <typename Each>
void ForEachEpoch(const BodyMotion& motion,
                  const Eigen::Vector3d& p_body_antenna,
                  double rate_hz,
                  int64_t t0_ns,
                  Each each) {
  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  for (int64_t k = 0;; ++k) {
    const double t = 1e-9 * static_cast<double>(k * period_ns);
    if (t > motion.duration_s() + 1e-12) break;
    each(t, t0_ns + k * period_ns, motion.Pose(t) * p_body_antenna);
  }
}

}  // namespace

std::vector<GnssMeasurement> SimulateRtk(const BodyMotion& motion,
                                         const Eigen::Vector3d& p_body_antenna,
                                         const LocalEnu& enu,
                                         const RtkOptions& o,
                                         int64_t t0_ns,
                                         Random& random) {
  std::vector<GnssMeasurement> out;
  const double dt = 1.0 / o.rate_hz;
  double float_left_s = 0.0, float_sigma = 0.0;
  Eigen::Vector3d float_error = Eigen::Vector3d::Zero();
  constexpr double kFloatTauS = 10.0;  // the float solution wanders slowly, as it converges
  const auto start_float = [&](double duration_s, double sigma_m) {
    float_left_s = duration_s;
    float_sigma = sigma_m;
    float_error = float_sigma *
                  Eigen::Vector3d(random.Gaussian(1.0), random.Gaussian(1.0), random.Gaussian(2.0));
  };
  size_t next_scheduled = 0;
  ForEachEpoch(
      motion, p_body_antenna, o.rate_hz, t0_ns,
      [&](double t, int64_t t_ns, const Eigen::Vector3d& p) {
        if (InOutage(o.outages, p)) {
          out.push_back(Fix(t_ns, enu, p, Eigen::Vector3d::Zero(), FixType::kNone));
          float_left_s = 0.0;
          return;
        }
        if (!o.float_schedule.empty()) {
          while (next_scheduled < o.float_schedule.size() &&
                 o.float_schedule[next_scheduled].at_s <= t + 1e-9) {
            const FloatEpisode& e = o.float_schedule[next_scheduled++];
            start_float(e.duration_s, e.sigma_m);
          }
          // By the clock, not by counting epochs down: an episode ends at its end to the epoch.
          if (next_scheduled > 0) {
            const FloatEpisode& e = o.float_schedule[next_scheduled - 1];
            float_left_s = e.at_s + e.duration_s - t > 1e-9 ? float_left_s : 0.0;
          }
        } else if (float_left_s <= 0.0 &&
                   random.Bernoulli(o.float_episodes_per_hour / 3600.0 * dt)) {
          const double duration_s = random.Uniform(o.float_duration_min_s, o.float_duration_max_s);
          start_float(duration_s, random.Uniform(o.float_sigma_min_m, o.float_sigma_max_m));
        }
        if (float_left_s > 0.0) {
          float_left_s -= dt;
          // First-order Gauss-Markov with stationary sigma float_sigma (2x vertically).
          const double phi = std::exp(-dt / kFloatTauS), q = std::sqrt(1.0 - phi * phi);
          float_error =
              phi * float_error +
              q * float_sigma *
                  Eigen::Vector3d(random.Gaussian(1.0), random.Gaussian(1.0), random.Gaussian(2.0));
          const Eigen::Vector3d sigma(float_sigma, float_sigma, 2.0 * float_sigma);
          out.push_back(Fix(t_ns, enu, p + float_error, sigma, FixType::kFloat));
          return;
        }
        const double baseline_m = (p - o.base_station_m).norm();
        const double sigma_h = (o.cep_m + 1e-6 * o.cep_ppm * baseline_m) / kCepPerSigma;
        const Eigen::Vector3d sigma(sigma_h, sigma_h, o.vertical_factor * sigma_h);
        const Eigen::Vector3d error(random.Gaussian(sigma.x()), random.Gaussian(sigma.y()),
                                    random.Gaussian(sigma.z()));
        out.push_back(Fix(t_ns, enu, p + error, sigma, FixType::kFixed));
      });
  return out;
}

std::vector<GnssMeasurement> SimulateConsumerGps(const BodyMotion& motion,
                                                 const Eigen::Vector3d& p_body_antenna,
                                                 const LocalEnu& enu,
                                                 const ConsumerGpsOptions& o,
                                                 int64_t t0_ns,
                                                 Random& random) {
  std::vector<GnssMeasurement> out;
  const double dt = 1.0 / o.rate_hz;
  const Eigen::Vector3d sigma_gm(o.horizontal_sigma_m, o.horizontal_sigma_m, o.vertical_sigma_m);
  const Eigen::Vector3d sigma_white(o.white_horizontal_m, o.white_horizontal_m, o.white_vertical_m);
  // Start in the stationary distribution, so the first fix is as wrong as any other.
  Eigen::Vector3d bias(random.Gaussian(sigma_gm.x()), random.Gaussian(sigma_gm.y()),
                       random.Gaussian(sigma_gm.z()));
  const double phi = std::exp(-dt / o.tau_s), q = std::sqrt(1.0 - phi * phi);
  double jump_left_s = 0.0;
  Eigen::Vector3d jump = Eigen::Vector3d::Zero();
  ForEachEpoch(
      motion, p_body_antenna, o.rate_hz, t0_ns,
      [&](double, int64_t t_ns, const Eigen::Vector3d& p) {
        for (int i = 0; i < 3; ++i) bias[i] = phi * bias[i] + q * random.Gaussian(sigma_gm[i]);
        if (jump_left_s <= 0.0 && random.Bernoulli(o.multipath_per_hour / 3600.0 * dt)) {
          jump_left_s = random.Uniform(o.multipath_duration_min_s, o.multipath_duration_max_s);
          const double angle = random.Uniform(0.0, 2.0 * M_PI);
          jump = random.Uniform(o.multipath_min_m, o.multipath_max_m) *
                 Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
        }
        Eigen::Vector3d error = bias;
        if (jump_left_s > 0.0) {
          error += jump;
          jump_left_s -= dt;
        }
        for (int i = 0; i < 3; ++i) error[i] += random.Gaussian(sigma_white[i]);
        if (InOutage(o.outages, p)) {
          out.push_back(Fix(t_ns, enu, p, Eigen::Vector3d::Zero(), FixType::kNone));
          return;
        }
        // The receiver reports its bias and noise, not the multipath it cannot see.
        const Eigen::Vector3d sigma = (sigma_gm.cwiseAbs2() + sigma_white.cwiseAbs2()).cwiseSqrt();
        out.push_back(Fix(t_ns, enu, p + error, sigma, FixType::kSingle));
      });
  return out;
}

}  // namespace semroad::sensors
