#include "sim/scenario/simulate_job.h"

#include <gtest/gtest.h>

#include "sim/scenario/world_job.h"
#include "tests/imu_integration.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

struct Simulated {
  Scenario scenario;
  sensors::DatasetContent content;
};

Simulated SimulateTownDrive(bool exact) {
  Simulated s{LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value(), {}};
  if (exact) {
    s.scenario.imu.noisy = false;
    s.scenario.imu.quantize = false;
  }
  const World world = GenerateWorld(s.scenario.world);
  const DriveOptions& drive = *s.scenario.FindDrive("map_summer");
  s.content =
      SimulateDrive(s.scenario, world, drive, DriveTrajectory(s.scenario, world, drive).value());
  return s;
}

TEST(SimulateDrive, ExactImuIntegratesToTheGroundTruthOfARealDrive) {
  const Simulated s = SimulateTownDrive(/*exact=*/true);
  const auto& gt = s.content.ground_truth;
  const Eigen::Vector3d g_world(0, 0, -NormalGravityMagnitude(s.scenario.world.origin));
  const testing::ImuState start{gt[0].q_world_imu.toRotationMatrix(), gt[0].v_world_imu,
                                gt[0].p_world_imu};
  const size_t steps =
      static_cast<size_t>(60.0 * s.scenario.imu.rate_hz);  // 60 s: start, stops, curves
  const testing::ImuState end = testing::IntegrateImu(s.content.imu, start, steps, g_world);
  EXPECT_LT((end.p_world - gt[steps].p_world_imu).norm(), 0.01);  // 1 cm, the bound
  EXPECT_LT(RotationAngle(end.R_world_imu, gt[steps].q_world_imu.toRotationMatrix()), 1e-4);
}

TEST(SimulateDrive, GroundTruthVelocityIsTheDerivativeOfItsPositions) {
  const Simulated s = SimulateTownDrive(/*exact=*/false);
  const auto& gt = s.content.ground_truth;
  for (size_t k = 1; k + 1 < gt.size(); k += 97) {
    const double dt = SecondsFromNs(gt[k + 1].t_ns - gt[k - 1].t_ns);
    const Eigen::Vector3d numeric = (gt[k + 1].p_world_imu - gt[k - 1].p_world_imu) / dt;
    // Central difference over 10 ms: error ~ jerk * dt^2 / 6, below 1 mm/s here.
    EXPECT_LT((numeric - gt[k].v_world_imu).norm(), 1e-3) << "sample " << k;
  }
  // Mapping drives carry RTK, frames come at the camera rate, IMU stamps at 200 Hz.
  EXPECT_EQ(s.content.gnss_receiver, "rtk");
  EXPECT_EQ(s.content.frames[1].t_ns - s.content.frames[0].t_ns, 100000000);
  EXPECT_EQ(s.content.imu[1].t_ns - s.content.imu[0].t_ns, 5000000);
}

TEST(SimulateDrive, SameSeedSameStreamsOtherSeedOther) {
  const Simulated a = SimulateTownDrive(false), b = SimulateTownDrive(false);
  ASSERT_EQ(a.content.imu.size(), b.content.imu.size());
  EXPECT_EQ(a.content.imu[1000].accel_mps2, b.content.imu[1000].accel_mps2);
  EXPECT_EQ(a.content.gnss[100].position.latitude_deg, b.content.gnss[100].position.latitude_deg);
  Scenario other = a.scenario;
  const World world = GenerateWorld(other.world);
  DriveOptions drive = *other.FindDrive("map_summer");
  drive.seed += 1;
  const auto c = SimulateDrive(other, world, drive, DriveTrajectory(other, world, drive).value());
  EXPECT_NE(a.content.imu[1000].accel_mps2, c.imu[1000].accel_mps2);
}

}  // namespace
}  // namespace semroad::sim
