#include "sim/scenario/simulate_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "core/common/file_io.h"
#include "sensors/gnss.h"
#include "sensors/imu.h"
#include "sim/render/camera_sensor.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/world_job.h"

namespace semroad::sim {

sensors::DatasetContent SimulateDrive(const Scenario& scenario,
                                      const World& world,
                                      const DriveOptions& drive,
                                      const sensors::BodyMotion& trajectory) {
  const Random root(drive.seed);
  Random imu_random = root.Fork(1), gnss_random = root.Fork(2);
  const LocalEnu enu(world.options.origin);
  sensors::DatasetContent c;
  c.origin = world.options.origin;
  c.rig = scenario.rig;
  c.imu_options = scenario.imu;
  c.true_time_offset_s = scenario.imu_time_offset_s;
  c.inverse_response = InverseResponse();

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
    sensors::RtkOptions rtk = scenario.rtk;
    rtk.float_schedule = drive.rtk_float;
    c.gnss = sensors::SimulateRtk(trajectory, scenario.rig.p_body_antenna, enu, rtk, kDriveEpochNs,
                                  gnss_random);
  } else {
    c.gnss_receiver = "consumer";
    c.gnss_rate_hz = scenario.gps.rate_hz;
    c.gnss = sensors::SimulateConsumerGps(trajectory, scenario.rig.p_body_antenna, enu,
                                          scenario.gps, kDriveEpochNs, gnss_random);
  }
  for (const DriveOptions::GpsJump& jump : drive.gps_jumps) {
    const double angle = jump.direction_deg * M_PI / 180.0;
    const Eigen::Vector3d offset(jump.offset_m * std::cos(angle), jump.offset_m * std::sin(angle),
                                 0.0);
    for (GnssMeasurement& g : c.gnss) {
      const double t = SecondsFromNs(g.t_ns - kDriveEpochNs);
      if (g.fix == FixType::kNone || t < jump.at_s || t >= jump.at_s + jump.duration_s) continue;
      g.position = enu.ToGeodetic(enu.ToEnu(g.position) + offset);
    }
  }
  const auto dropped = [&](int64_t t_ns) {
    const double t = SecondsFromNs(t_ns - kDriveEpochNs);
    return std::any_of(drive.camera_dropouts.begin(), drive.camera_dropouts.end(),
                       [&](const DriveOptions::CameraDropout& d) {
                         return t >= d.at_s && t < d.at_s + d.duration_s;
                       });
  };

  const int64_t frame_ns = static_cast<int64_t>(std::llround(1e9 / scenario.rig.camera_rate_hz));
  for (int64_t k = 0; k * frame_ns <= static_cast<int64_t>(trajectory.duration_s() * 1e9); ++k) {
    const int64_t t_ns = kDriveEpochNs + k * frame_ns;
    if (dropped(t_ns)) continue;
    c.frames.push_back({t_ns, std::to_string(t_ns) + ".png"});
    c.camera_poses.push_back(
        {t_ns, trajectory.Pose(SecondsFromNs(t_ns - kDriveEpochNs)) * scenario.rig.T_body_cam});
  }
  return c;
}

namespace {

// A body motion cut after `duration_s` (for short test datasets).
class CutMotion : public sensors::BodyMotion {
 public:
  CutMotion(const sensors::BodyMotion& motion, double duration_s)
      : motion_(motion), duration_s_(std::min(duration_s, motion.duration_s())) {}
  double duration_s() const override { return duration_s_; }
  SE3 Pose(double t) const override { return motion_.Pose(t); }
  Eigen::Vector3d AngularVelocityBody(double t) const override {
    return motion_.AngularVelocityBody(t);
  }
  Eigen::Vector3d VelocityWorld(double t) const override { return motion_.VelocityWorld(t); }
  Eigen::Vector3d AccelerationWorld(double t) const override {
    return motion_.AccelerationWorld(t);
  }

 private:
  const sensors::BodyMotion& motion_;
  double duration_s_;
};

// Writes files on a thread of its own, so that PNG encoding overlaps rendering. The first
// error is kept and reported by Finish().
class BackgroundWriter {
 public:
  BackgroundWriter() : thread_([this] { Run(); }) {}
  ~BackgroundWriter() { Finish(); }

  void Write(std::string path, std::function<std::string()> make_bytes) {
    std::unique_lock<std::mutex> lock(mutex_);
    // Bounded, so that rendering cannot run far ahead of the disk.
    space_.wait(lock, [&] { return queue_.size() < 16; });
    queue_.push_back({std::move(path), std::move(make_bytes)});
    ready_.notify_one();
  }

  Status Finish() {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      done_ = true;
      ready_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
    return status_;
  }

 private:
  void Run() {
    for (;;) {
      std::pair<std::string, std::function<std::string()>> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] { return done_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
        space_.notify_one();
      }
      if (!status_.ok()) continue;
      if (Status s = WriteFileAtomic(job.first, job.second()); !s.ok()) status_ = s;
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<std::pair<std::string, std::function<std::string()>>> queue_;
  bool done_ = false;
  Status status_ = OkStatus();
  std::thread thread_;
};

std::string EncodeFramePng(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

Result<SimulateSummary> RunSimulateJob(const Scenario& scenario,
                                       const World& world,
                                       const std::string& out_dir,
                                       const SimulateOptions& options,
                                       std::ostream& progress) {
  for (const std::string& name : options.drives) {
    if (!scenario.FindDrive(name))
      return Error{scenario.source + ": no drive named '" + name + "'"};
  }
  std::vector<const DriveOptions*> drives;
  for (const DriveOptions& d : scenario.drives) {
    if (options.drives.empty() ||
        std::find(options.drives.begin(), options.drives.end(), d.name) != options.drives.end())
      drives.push_back(&d);
  }
  std::unique_ptr<FrameMaker> frames;
  if (options.render_frames) {
    progress << "uploading the world to the renderer and the ray caster ... " << std::flush;
    const auto start = std::chrono::steady_clock::now();
    frames = std::make_unique<FrameMaker>(scenario, world);
    char line[64];
    std::snprintf(line, sizeof(line), "%.2f s",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    progress << line << std::endl;
  }
  SimulateSummary summary;
  for (size_t i = 0; i < drives.size(); ++i) {
    const DriveOptions& drive = *drives[i];
    const auto start = std::chrono::steady_clock::now();
    progress << "[drive " << i + 1 << "/" << drives.size() << "] " << drive.name << " ("
             << SeasonName(drive.season) << ") ... " << std::flush;
    Result<Trajectory> trajectory = DriveTrajectory(scenario, world, drive);
    if (!trajectory.ok()) return trajectory.error();
    const CutMotion motion(trajectory.value(), options.max_duration_s > 0.0
                                                   ? options.max_duration_s
                                                   : trajectory->duration_s());
    const sensors::DatasetContent content = SimulateDrive(scenario, world, drive, motion);
    const std::string dir = out_dir + "/" + drive.name;
    if (Status s = sensors::WriteDataset(content, dir); !s.ok()) return s.error();
    if (frames) {
      const std::string cam0 = dir + "/mav0/cam0";
      for (const char* sub : {"/labels", "/instances"}) {
        std::error_code ec;
        std::filesystem::create_directories(cam0 + sub, ec);
        if (ec) return Error{cam0 + sub + ": cannot create folder: " + ec.message()};
      }
      std::vector<double> times;
      for (const CameraFrame& f : content.frames)
        times.push_back(SecondsFromNs(f.t_ns - kDriveEpochNs));
      frames->StartDrive(drive, trajectory.value(), times);
      const auto render_start = std::chrono::steady_clock::now();
      BackgroundWriter writer;
      progress << "\n";
      for (size_t k = 0; k < content.frames.size(); ++k) {
        const int64_t t_ns = content.frames[k].t_ns;
        auto frame = std::make_shared<RenderedFrame>(frames->Make(times[k], t_ns, k));
        const std::string name = std::to_string(t_ns);
        writer.Write(cam0 + "/data/" + name + ".png",
                     [frame] { return EncodeFramePng(frame->image); });
        writer.Write(cam0 + "/instances/" + name + ".png",
                     [frame] { return EncodeFramePng(frame->instances); });
        writer.Write(cam0 + "/labels/" + name + ".json",
                     [frame] { return LabelsToJson(frame->labels); });
        if ((k + 1) % 50 == 0 || k + 1 == content.frames.size()) {
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start)
                  .count();
          char line[128];
          std::snprintf(line, sizeof(line), "\r  rendering %zu/%zu frames (%.1f frames/s)", k + 1,
                        content.frames.size(), (k + 1) / elapsed);
          progress << line << std::flush;
        }
      }
      if (Status s = writer.Finish(); !s.ok()) return s.error();
      summary.rendered += content.frames.size();
      summary.render_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
      progress << "\n  ";
    }
    summary.drives += 1;
    summary.imu_samples += content.imu.size();
    summary.gnss_fixes += content.gnss.size();
    summary.frames += content.frames.size();
    summary.duration_s += motion.duration_s();
    char line[160];
    std::snprintf(line, sizeof(line),
                  "%.0f s of driving: %zu IMU samples, %zu %s fixes, %zu frames (%.2f s)",
                  motion.duration_s(), content.imu.size(), content.gnss.size(),
                  content.gnss_receiver.c_str(), content.frames.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    progress << line << std::endl;
  }
  return summary;
}

}  // namespace semroad::sim
