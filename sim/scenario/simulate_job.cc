#include "sim/scenario/simulate_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "sensors/gnss.h"
#include "sensors/imu.h"
#include "sim/scenario/world_job.h"

namespace semroad::sim {

sensors::DatasetContent SimulateDrive(const Scenario& scenario,
                                      const World& world,
                                      const DriveOptions& drive,
                                      const Trajectory& trajectory) {
  const Random root(drive.seed);
  Random imu_random = root.Fork(1), gnss_random = root.Fork(2);
  const LocalEnu enu(world.options.origin);
  sensors::DatasetContent c;
  c.origin = world.options.origin;
  c.rig = scenario.rig;
  c.imu_options = scenario.imu;
  c.true_time_offset_s = scenario.imu_time_offset_s;

  const double gravity = NormalGravityMagnitude(world.options.origin);
  const std::vector<ImuMeasurement> ideal = sensors::IdealImu(
      trajectory, scenario.rig.T_body_imu, gravity, scenario.imu.rate_hz, kDriveEpochNs);
  std::vector<sensors::ImuBias> biases;
  c.imu = sensors::CorruptImu(ideal, scenario.imu, imu_random, &biases);
  // The IMU's clock runs ahead of the camera's by the time offset.
  const int64_t offset_ns = static_cast<int64_t>(std::llround(scenario.imu_time_offset_s * 1e9));
  for (ImuMeasurement& m : c.imu) m.t_ns += offset_ns;

  for (size_t i = 0; i < ideal.size(); ++i) {
    const double t = SecondsFromNs(ideal[i].t_ns - kDriveEpochNs);
    const SE3 T_world_body = trajectory.Pose(t);
    const SE3 T_world_imu = T_world_body * scenario.rig.T_body_imu;
    GroundTruthState s;
    s.t_ns = ideal[i].t_ns;
    s.p_world_imu = T_world_imu.translation();
    s.q_world_imu = Eigen::Quaterniond(T_world_imu.linear());
    s.v_world_imu = trajectory.VelocityWorld(t) +
                    T_world_body.linear() * trajectory.AngularVelocityBody(t).cross(
                                                scenario.rig.T_body_imu.translation());
    s.gyro_bias_rad_s = biases[i].gyro_rad_s;
    s.accel_bias_mps2 = biases[i].accel_mps2;
    c.ground_truth.push_back(s);
  }

  if (drive.rtk) {
    c.gnss_receiver = "rtk";
    c.gnss_rate_hz = scenario.rtk.rate_hz;
    c.gnss = sensors::SimulateRtk(trajectory, scenario.rig.p_body_antenna, enu, scenario.rtk,
                                  kDriveEpochNs, gnss_random);
  } else {
    c.gnss_receiver = "consumer";
    c.gnss_rate_hz = scenario.gps.rate_hz;
    c.gnss = sensors::SimulateConsumerGps(trajectory, scenario.rig.p_body_antenna, enu,
                                          scenario.gps, kDriveEpochNs, gnss_random);
  }

  const int64_t frame_ns = static_cast<int64_t>(std::llround(1e9 / scenario.rig.camera_rate_hz));
  for (int64_t k = 0; k * frame_ns <= static_cast<int64_t>(trajectory.duration_s() * 1e9); ++k) {
    const int64_t t_ns = kDriveEpochNs + k * frame_ns;
    c.frames.push_back({t_ns, std::to_string(t_ns) + ".png"});
    c.camera_poses.push_back(
        {t_ns, trajectory.Pose(SecondsFromNs(t_ns - kDriveEpochNs)) * scenario.rig.T_body_cam});
  }
  return c;
}

Result<SimulateSummary> RunSimulateJob(const Scenario& scenario,
                                       const World& world,
                                       const std::string& out_dir,
                                       std::ostream& progress) {
  SimulateSummary summary;
  for (size_t i = 0; i < scenario.drives.size(); ++i) {
    const DriveOptions& drive = scenario.drives[i];
    const auto start = std::chrono::steady_clock::now();
    progress << "[drive " << i + 1 << "/" << scenario.drives.size() << "] " << drive.name << " ... "
             << std::flush;
    Result<Trajectory> trajectory = DriveTrajectory(scenario, world, drive);
    if (!trajectory.ok()) return trajectory.error();
    const sensors::DatasetContent content =
        SimulateDrive(scenario, world, drive, trajectory.value());
    if (Status s = sensors::WriteDataset(content, out_dir + "/" + drive.name); !s.ok())
      return s.error();
    summary.drives += 1;
    summary.imu_samples += content.imu.size();
    summary.gnss_fixes += content.gnss.size();
    summary.frames += content.frames.size();
    summary.duration_s += trajectory->duration_s();
    char line[160];
    std::snprintf(line, sizeof(line),
                  "%.0f s of driving: %zu IMU samples, %zu %s fixes, %zu frames (%.2f s)",
                  trajectory->duration_s(), content.imu.size(), content.gnss.size(),
                  content.gnss_receiver.c_str(), content.frames.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    progress << line << std::endl;
  }
  return summary;
}

}  // namespace semroad::sim
