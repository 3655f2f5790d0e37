// The estimator (core/estimation) on simulated drives, against their ground truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/estimation/gnss_inertial.h"
#include "core/estimation/gnss_track.h"
#include "tests/simulated_dataset.h"

namespace semroad::sim {
namespace {

struct TrajectoryErrors {
  double rmse_m = 0.0, max_rotation_deg = 0.0;
  size_t keyframes = 0;
};

TrajectoryErrors Compare(const testing::SimulatedDataset& s,
                         const std::vector<KeyframeState>& states) {
  std::map<int64_t, SE3> truth(s.content.camera_poses.begin(), s.content.camera_poses.end());
  TrajectoryErrors e;
  double sum2 = 0.0;
  for (const KeyframeState& k : states) {
    const SE3& T = truth.at(k.t_ns);
    sum2 += (k.p_world_cam - T.translation()).squaredNorm();
    e.max_rotation_deg =
        std::max(e.max_rotation_deg,
                 RotationAngle(k.q_world_cam.toRotationMatrix(), T.linear()) * 180 / M_PI);
  }
  e.keyframes = states.size();
  e.rmse_m = std::sqrt(sum2 / states.size());
  return e;
}

TEST(GnssInertialTest, RtkAndImuGiveTheMappingTrajectory) {
  // map_summer: RTK at 10 Hz, the BMI088 with turn-on biases, a keyframe per metre.
  const testing::SimulatedDataset s =
      testing::SimulateStreams("scenarios/town_loop.yaml", "map_summer");
  const GnssInertialOptions options;
  const std::vector<int64_t> times = SelectKeyframes(s.dataset, 1.0);
  ASSERT_GT(times.size(), 100u);
  auto states = InitialStatesFromGnss(s.dataset, times, options);
  ASSERT_TRUE(states.ok()) << states.error().message;
  const TrajectoryErrors initial = Compare(s, states.value());
  const auto summary = RefineGnssInertial(s.dataset, options, &states.value());
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  const TrajectoryErrors refined = Compare(s, states.value());
  printf(
      "%zu keyframes, %d GNSS factors (%d float): initial RMSE %.3f m, max rotation %.2f deg; "
      "refined "
      "RMSE %.4f m, max rotation %.3f deg (%s)\n",
      refined.keyframes, summary->gnss_factors, summary->float_fixes, initial.rmse_m,
      initial.max_rotation_deg, refined.rmse_m, refined.max_rotation_deg,
      summary->solve.report.c_str());
  // The mapping bound with RTK is 5 cm RMSE (measured 1.3 cm, through a 12 s float
  // episode; 2.3 cm with its fixes weighed each alone). An accelerometer bias reads as a tilt
  // (0.1 m/s^2 as 0.6 deg) until turns separate the two, so the orientation is held to 0.35 deg
  // (measured 0.22 deg at worst, on straight stretches).
  EXPECT_LT(refined.rmse_m, 0.05);
  EXPECT_LT(refined.max_rotation_deg, 0.35);
  // The gyro's turn-on bias (0.5 deg/s, 1 sigma) is estimated to within 0.01 deg/s.
  const Eigen::Vector3d true_bias =
      s.dataset.ground_truth[s.dataset.ground_truth.size() / 2].gyro_bias_rad_s;
  const Eigen::Vector3d estimated = states->at(states->size() / 2).motion.segment<3>(3);
  printf("gyro bias: true (%.5f %.5f %.5f), estimated (%.5f %.5f %.5f) rad/s\n", true_bias.x(),
         true_bias.y(), true_bias.z(), estimated.x(), estimated.y(), estimated.z());
  constexpr double kGyroBiasTolRadS = 0.01 * M_PI / 180.0;  // measured 0.0098 deg/s
  EXPECT_LT((estimated - true_bias).norm(), kGyroBiasTolRadS);
}

// A 30 s RTK float episode (0.75 m sigma, the error wandering over 10 s) placed on map_summer:
// the trajectory inside it against the one the IMU carries across it alone (float fixes left
// out), and against the float fixes weighed each alone.
TEST(GnssInertialTest, FloatEpisodeIsCrossedAsTheImuCarriesIt) {
  Scenario scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
  constexpr double kFloatStartS = 60.0, kFloatS = 30.0;
  for (DriveOptions& d : scenario.drives)
    if (d.name == "map_summer") d.rtk_float = {{kFloatStartS, kFloatS, 0.75}};
  const testing::SimulatedDataset s = testing::SimulateStreams(scenario, "map_summer");
  const std::vector<int64_t> times = SelectKeyframes(s.dataset, 1.0);
  std::map<int64_t, SE3> truth(s.content.camera_poses.begin(), s.content.camera_poses.end());
  const int64_t float_begin = kDriveEpochNs + static_cast<int64_t>(kFloatStartS * 1e9),
                float_end = float_begin + static_cast<int64_t>(kFloatS * 1e9);
  struct Errors {
    double inside_rmse_m = 0.0, outside_rmse_m = 0.0;
  };
  const auto solve = [&](const GnssInertialOptions& options) {
    auto states = InitialStatesFromGnss(s.dataset, times, options).value();
    const auto summary = RefineGnssInertial(s.dataset, options, &states);
    SEMROAD_CHECK(summary.ok()) << summary.error().message;
    double in2 = 0.0, out2 = 0.0;
    int in = 0, out = 0;
    for (const KeyframeState& k : states) {
      const double e2 = (k.p_world_cam - truth.at(k.t_ns).translation()).squaredNorm();
      const bool inside = k.t_ns >= float_begin && k.t_ns < float_end;
      (inside ? in2 : out2) += e2;
      ++(inside ? in : out);
    }
    return Errors{std::sqrt(in2 / in), std::sqrt(out2 / out)};
  };
  GnssInertialOptions correlated, alone, left_out;
  alone.float_correlation_s = 0.0;
  left_out.use_float_fixes = false;
  const Errors c = solve(correlated), a = solve(alone), l = solve(left_out);
  // The float fixes' own error, of the antenna.
  const GnssTrack track(s.dataset);
  double fix2 = 0.0;
  int fixes = 0;
  for (const EnuFix& f : track.fixes()) {
    if (f.fix != FixType::kFloat) continue;
    const auto T = truth.find(f.t_ns);
    if (T == truth.end()) continue;
    const Eigen::Vector3d antenna = T->second * (Inverse(s.dataset.camera_calibration.T_body_cam) *
                                                 s.dataset.gnss_calibration.p_body_antenna);
    fix2 += (f.p_world - antenna).squaredNorm();
    ++fixes;
  }
  ASSERT_GT(fixes, 250);  // 10 Hz over the 30 s
  const double fixes_rmse_m = std::sqrt(fix2 / fixes);
  printf(
      "inside the float episode: correlated %.3f m, each alone %.3f m, left out %.3f m, the "
      "fixes %.3f m RMSE\n",
      c.inside_rmse_m, a.inside_rmse_m, l.inside_rmse_m, fixes_rmse_m);
  printf("outside: correlated %.4f m, each alone %.4f m, left out %.4f m RMSE\n", c.outside_rmse_m,
         a.outside_rmse_m, l.outside_rmse_m);
  // Measured 0.081 m against 0.106 m with the float fixes left out (the IMU alone), 0.43 m with
  // each fix weighed alone, and 2.6 m for the fixes: the episode's fixes may only add to what
  // the IMU carries, and the trajectory follows them no more than a tenth of their error.
  EXPECT_LE(c.inside_rmse_m, l.inside_rmse_m);
  EXPECT_LT(c.inside_rmse_m, 0.1 * fixes_rmse_m);
  // Outside, RTK fixed as before: measured 5.3 mm either way; 1 cm is its CEP.
  EXPECT_LT(c.outside_rmse_m, 0.01);
}

}  // namespace
}  // namespace semroad::sim
