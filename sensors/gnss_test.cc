#include "sensors/gnss.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace semroad::sensors {
namespace {

const LocalEnu kEnu({30.274, 120.155, 10.0});

std::vector<Eigen::Vector3d> Errors(const std::vector<GnssMeasurement>& fixes,
                                    const Eigen::Vector3d& truth,
                                    FixType only) {
  std::vector<Eigen::Vector3d> e;
  for (const auto& f : fixes) {
    if (f.fix == only) e.push_back(kEnu.ToEnu(f.position) - truth);
  }
  return e;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(Rtk, FixedCepIsOneCentimetrePlusOnePpmOfTheBaseline) {
  for (double baseline_km : {0.5, 8.0}) {
    RtkOptions o;
    o.float_episodes_per_hour = 0.0;
    o.base_station_m = Eigen::Vector3d(baseline_km * 1000.0, 0.0, 0.0);
    SE3 T = SE3::Identity();
    const StaticMotion still(T, 3600.0);  // an hour at 10 Hz
    Random random(7);
    const auto fixes = SimulateRtk(still, Eigen::Vector3d::Zero(), kEnu, o, 0, random);
    const auto errors = Errors(fixes, Eigen::Vector3d::Zero(), FixType::kFixed);
    ASSERT_EQ(errors.size(), fixes.size());
    std::vector<double> horizontal, vertical;
    for (const auto& e : errors) {
      horizontal.push_back(e.head<2>().norm());
      vertical.push_back(e.z() * e.z());
    }
    const double cep = 0.01 + 1e-6 * baseline_km * 1000.0;
    EXPECT_NEAR(Median(horizontal), cep, 0.2 * cep) << baseline_km << " km";
    // Vertical: about twice the horizontal per-axis sigma.
    const double sigma_v =
        std::sqrt(std::accumulate(vertical.begin(), vertical.end(), 0.0) / vertical.size());
    EXPECT_NEAR(sigma_v, 2.0 * cep / kCepPerSigma, 0.1 * 2.0 * cep / kCepPerSigma);
    EXPECT_NEAR(fixes[0].covariance_enu_m2(0, 0), std::pow(cep / kCepPerSigma, 2), 1e-12);
  }
}

TEST(Rtk, FloatEpisodesAndOutagesShowInTheFixType) {
  RtkOptions o;
  o.float_episodes_per_hour = 30.0;
  o.outages.push_back({Eigen::Vector2d(0, 0), 50.0, "tunnel"});
  const StaticMotion in_tunnel(SE3::Identity(), 10.0);
  Random random(3);
  for (const auto& f : SimulateRtk(in_tunnel, Eigen::Vector3d::Zero(), kEnu, o, 0, random)) {
    EXPECT_EQ(f.fix, FixType::kNone);
    EXPECT_TRUE(std::isnan(f.position.latitude_deg));
  }
  o.outages.clear();
  const StaticMotion open_sky(SE3::Identity(), 7200.0);
  const auto fixes = SimulateRtk(open_sky, Eigen::Vector3d::Zero(), kEnu, o, 0, random);
  const auto floats = Errors(fixes, Eigen::Vector3d::Zero(), FixType::kFloat);
  // 30 episodes an hour of 5-30 s: about 60 episodes, 1050 s of 7200 s.
  EXPECT_GT(floats.size(), 4000u);
  EXPECT_LT(floats.size(), 18000u);
  double max_h = 0.0;
  for (const auto& e : floats) max_h = std::max(max_h, e.head<2>().norm());
  EXPECT_GT(max_h, 0.2);  // float errors are decimetres, not centimetres
  EXPECT_LT(max_h, 5.0);
}

TEST(Rtk, ScheduledFloatEpisodesReplaceTheRandomOnes) {
  RtkOptions o;
  o.float_episodes_per_hour = 3600.0;  // would start one at once: the schedule replaces them
  o.float_schedule = {{20.0, 10.0, 0.5}, {40.0, 5.0, 2.0}};
  const StaticMotion still(SE3::Identity(), 60.0);
  Random random(4);
  const auto fixes = SimulateRtk(still, Eigen::Vector3d::Zero(), kEnu, o, 0, random);
  for (const GnssMeasurement& f : fixes) {
    const double t = 1e-9 * static_cast<double>(f.t_ns);
    // Epochs are 0.1 s apart: each episode holds the epochs from its start to its end.
    const bool first = t >= 20.0 - 1e-9 && t < 30.0 - 1e-9,
               second = t >= 40.0 - 1e-9 && t < 45.0 - 1e-9;
    EXPECT_EQ(f.fix, first || second ? FixType::kFloat : FixType::kFixed) << t << " s";
    // The receiver reports the episode's sigma.
    if (first) EXPECT_NEAR(f.covariance_enu_m2(0, 0), 0.25, 1e-12);
    if (second) EXPECT_NEAR(f.covariance_enu_m2(0, 0), 4.0, 1e-12);
  }
}

TEST(ConsumerGps, BiasAutocorrelationTimeIsTau) {
  ConsumerGpsOptions o;
  o.multipath_per_hour = 0.0;
  const StaticMotion still(SE3::Identity(), 6 * 3600.0);
  Random random(11);
  const auto fixes = SimulateConsumerGps(still, Eigen::Vector3d::Zero(), kEnu, o, 0, random);
  const auto errors = Errors(fixes, Eigen::Vector3d::Zero(), FixType::kSingle);
  // Fit ln rho(k) = ln rho(1) - (k - 1) / tau over lags 1..60 s (lag 0 also holds the white
  // noise); east, north and up pooled.
  double tau_sum = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> x;
    for (const auto& e : errors) x.push_back(e[axis]);
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
    const auto autocov = [&](int lag) {
      double s = 0.0;
      for (size_t i = 0; i + lag < x.size(); ++i) s += (x[i] - mean) * (x[i + lag] - mean);
      return s / (x.size() - lag);
    };
    double sk = 0, sy = 0, skk = 0, sky = 0;
    int n = 0;
    for (int lag = 1; lag <= 60; ++lag) {
      const double y = std::log(autocov(lag));
      sk += lag;
      sy += y;
      skk += lag * lag;
      sky += lag * y;
      ++n;
    }
    const double slope = (n * sky - sk * sy) / (n * skk - sk * sk);
    tau_sum += -1.0 / slope;
    // The bias's spread is the configured sigma.
    EXPECT_NEAR(std::sqrt(autocov(1)), axis < 2 ? o.horizontal_sigma_m : o.vertical_sigma_m,
                0.25 * (axis < 2 ? o.horizontal_sigma_m : o.vertical_sigma_m));
  }
  EXPECT_NEAR(tau_sum / 3.0, o.tau_s, 0.25 * o.tau_s);
}

TEST(ConsumerGps, MultipathJumpsAreSeveralMetres) {
  ConsumerGpsOptions o;
  o.multipath_per_hour = 120.0;
  o.horizontal_sigma_m = o.vertical_sigma_m = 0.01;  // isolate the jumps
  o.white_horizontal_m = o.white_vertical_m = 0.01;
  const StaticMotion still(SE3::Identity(), 3600.0);
  Random random(5);
  const auto errors =
      Errors(SimulateConsumerGps(still, Eigen::Vector3d::Zero(), kEnu, o, 0, random),
             Eigen::Vector3d::Zero(), FixType::kSingle);
  int jumped = 0;
  for (const auto& e : errors) {
    if (e.head<2>().norm() > 1.0) {
      ++jumped;
      EXPECT_GT(e.head<2>().norm(), o.multipath_min_m - 0.1);
      EXPECT_LT(e.head<2>().norm(), o.multipath_max_m + 0.1);
    }
  }
  // 120 an hour of 2-10 s: roughly 720 s of 3600 s.
  EXPECT_GT(jumped, 300);
  EXPECT_LT(jumped, 1500);
}

TEST(Gnss, LeverArmIsApplied) {
  SE3 T = SE3::Identity();
  T.linear() = ExpSO3(Eigen::Vector3d(0, 0, M_PI / 2));  // facing north
  T.translation() = Eigen::Vector3d(100, 200, 5);
  const StaticMotion still(T, 1.0);
  RtkOptions o;
  o.float_episodes_per_hour = 0;
  Random random(1);
  const auto fixes = SimulateRtk(still, Eigen::Vector3d(1.0, 0, 1.7), kEnu, o, 0, random);
  // The antenna 1 m ahead of a north-facing body is 1 m north of it.
  EXPECT_LT((kEnu.ToEnu(fixes[0].position) - Eigen::Vector3d(100, 201, 6.7)).norm(), 0.1);
}

}  // namespace
}  // namespace semroad::sensors
