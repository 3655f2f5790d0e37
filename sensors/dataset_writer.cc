#include "sensors/dataset_writer.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include "core/common/file_io.h"
#include "core/io/tum.h"

namespace semroad::sensors {
namespace {

// Shortest text that reads back to the same double.
std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

std::string Header(const std::vector<std::string>& columns) {
  std::string h = "#";
  for (size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i];
  return h + "\n";
}

void EmitTBS(YAML::Emitter& y, const SE3& T) {
  y << YAML::Key << "T_BS" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "cols" << YAML::Value << 4 << YAML::Key << "rows" << YAML::Value << 4;
  y << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  const Eigen::Matrix4d m = T.matrix();
  for (int i = 0; i < 16; ++i) y << m(i / 4, i % 4);
  y << YAML::EndSeq << YAML::EndMap;
}

std::string Yaml(const std::function<void(YAML::Emitter&)>& body) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap;
  body(y);
  y << YAML::EndMap;
  return std::string("%YAML:1.0\n") + y.c_str() + "\n";
}

}  // namespace

Status WriteDataset(const DatasetContent& c, const std::string& dir) {
  namespace layout = dataset_layout;
  const std::string mav0 = dir + "/mav0";
  std::vector<std::pair<std::string, std::string>> files;

  std::ostringstream imu;
  imu << Header(layout::kImuColumns);
  for (const ImuMeasurement& m : c.imu) {
    imu << m.t_ns;
    for (int i = 0; i < 3; ++i) imu << "," << Num(m.gyro_rad_s[i]);
    for (int i = 0; i < 3; ++i) imu << "," << Num(m.accel_mps2[i]);
    imu << "\n";
  }
  files.push_back({mav0 + "/imu0/data.csv", imu.str()});
  files.push_back(
      {mav0 + "/imu0/sensor.yaml", Yaml([&](YAML::Emitter& y) {
         y << YAML::Key << "sensor_type" << YAML::Value << "imu";
         y << YAML::Key << "comment" << YAML::Value << "Bosch BMI088 (simulated by semroad)";
         EmitTBS(y, c.rig.T_body_imu);
         y << YAML::Key << "rate_hz" << YAML::Value << c.imu_options.rate_hz;
         const ImuNoiseOptions& n = c.imu_options.noise;
         y << YAML::Key << "gyroscope_noise_density" << YAML::Value << n.gyro_noise_density;
         y << YAML::Key << "gyroscope_random_walk" << YAML::Value << n.gyro_random_walk;
         y << YAML::Key << "accelerometer_noise_density" << YAML::Value << n.accel_noise_density;
         y << YAML::Key << "accelerometer_random_walk" << YAML::Value << n.accel_random_walk;
       })});

  std::ostringstream cam;
  cam << Header(layout::kCameraColumns);
  for (const CameraFrame& f : c.frames) cam << f.t_ns << "," << f.filename << "\n";
  files.push_back({mav0 + "/cam0/data.csv", cam.str()});
  const PinholeRadtanCamera& k = c.rig.camera;
  files.push_back({mav0 + "/cam0/sensor.yaml", Yaml([&](YAML::Emitter& y) {
                     y << YAML::Key << "sensor_type" << YAML::Value << "camera";
                     y << YAML::Key << "comment" << YAML::Value
                       << "ON Semi AR0144-like global shutter (simulated)";
                     EmitTBS(y, c.rig.T_body_cam);
                     y << YAML::Key << "rate_hz" << YAML::Value << c.rig.camera_rate_hz;
                     y << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq
                       << k.width << k.height << YAML::EndSeq;
                     y << YAML::Key << "camera_model" << YAML::Value << "pinhole";
                     y << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq
                       << k.fx << k.fy << k.cx << k.cy << YAML::EndSeq;
                     y << YAML::Key << "distortion_model" << YAML::Value << "radial-tangential";
                     y << YAML::Key << "distortion_coefficients" << YAML::Value << YAML::Flow
                       << YAML::BeginSeq << k.k1 << k.k2 << k.p1 << k.p2 << YAML::EndSeq;
                   })});

  if (!c.inverse_response.empty()) {
    // DSO's photometric calibration: one line, the exposure of each grey value.
    std::string line;
    for (double v : c.inverse_response) line += (line.empty() ? "" : " ") + Num(v);
    files.push_back({mav0 + "/cam0/" + layout::kInverseResponseFile, line + "\n"});
  }

  std::ostringstream gnss;
  gnss << Header(layout::kGnssColumns);
  for (const GnssMeasurement& m : c.gnss) {
    const Eigen::Matrix3d& P = m.covariance_enu_m2;
    gnss << m.t_ns << "," << Num(m.position.latitude_deg) << "," << Num(m.position.longitude_deg)
         << "," << Num(m.position.altitude_m) << "," << Num(P(0, 0)) << "," << Num(P(0, 1)) << ","
         << Num(P(0, 2)) << "," << Num(P(1, 1)) << "," << Num(P(1, 2)) << "," << Num(P(2, 2)) << ","
         << FixTypeName(m.fix) << "\n";
  }
  files.push_back({mav0 + "/gnss0/data.csv", gnss.str()});
  SE3 T_body_antenna = SE3::Identity();
  T_body_antenna.translation() = c.rig.p_body_antenna;
  files.push_back({mav0 + "/gnss0/sensor.yaml", Yaml([&](YAML::Emitter& y) {
                     y << YAML::Key << "sensor_type" << YAML::Value << "gnss";
                     y << YAML::Key << "comment" << YAML::Value
                       << (c.gnss_receiver == "rtk" ? "u-blox ZED-F9P RTK (simulated)"
                                                    : "consumer GPS (simulated)");
                     y << YAML::Key << "receiver" << YAML::Value << c.gnss_receiver;
                     EmitTBS(y, T_body_antenna);
                     y << YAML::Key << "rate_hz" << YAML::Value << c.gnss_rate_hz;
                   })});
  files.push_back({mav0 + "/georeference.yaml", Yaml([&](YAML::Emitter& y) {
                     y << YAML::Key << "comment" << YAML::Value
                       << "origin of the local ENU frame of every trajectory and map "
                          "(GeographicLib LocalCartesian)";
                     y << YAML::Key << "latitude_deg" << YAML::Value << c.origin.latitude_deg;
                     y << YAML::Key << "longitude_deg" << YAML::Value << c.origin.longitude_deg;
                     y << YAML::Key << "altitude_m" << YAML::Value << c.origin.altitude_m;
                   })});

  if (!c.ground_truth.empty()) {
    std::ostringstream gt;
    gt << Header(layout::kGroundTruthColumns);
    std::vector<std::pair<int64_t, SE3>> poses;
    for (const GroundTruthState& s : c.ground_truth) {
      const Eigen::Quaterniond& q = s.q_world_imu;
      gt << s.t_ns;
      for (double v : {s.p_world_imu.x(), s.p_world_imu.y(), s.p_world_imu.z(), q.w(), q.x(), q.y(),
                       q.z(), s.v_world_imu.x(), s.v_world_imu.y(), s.v_world_imu.z(),
                       s.gyro_bias_rad_s.x(), s.gyro_bias_rad_s.y(), s.gyro_bias_rad_s.z(),
                       s.accel_bias_mps2.x(), s.accel_bias_mps2.y(), s.accel_bias_mps2.z()}) {
        gt << "," << Num(v);
      }
      gt << "\n";
      poses.push_back({s.t_ns, MakeSE3(q, s.p_world_imu)});
    }
    files.push_back({mav0 + "/state_groundtruth_estimate0/data.csv", gt.str()});
    files.push_back(
        {mav0 + "/state_groundtruth_estimate0/sensor.yaml", Yaml([&](YAML::Emitter& y) {
           y << YAML::Key << "sensor_type" << YAML::Value << "visual-inertial";
           y << YAML::Key << "comment" << YAML::Value
             << "true state of the IMU frame (simulation); biases are the IMU's true ones";
           EmitTBS(y, c.rig.T_body_imu);
           y << YAML::Key << "true_time_offset_imu_minus_camera_s" << YAML::Value
             << c.true_time_offset_s;
         })});
    files.push_back({dir + "/groundtruth.tum", TumTrajectory(poses)});
  }
  if (!c.camera_poses.empty())
    files.push_back({dir + "/cam0_groundtruth.tum", TumTrajectory(c.camera_poses)});

  std::error_code ec;
  std::filesystem::create_directories(mav0 + "/cam0/data", ec);
  if (ec) return Error{mav0 + "/cam0/data: cannot create folder: " + ec.message()};
  for (const auto& [path, content] : files) {
    if (Status s = WriteFileAtomic(path, content); !s.ok()) return s;
  }
  return OkStatus();
}

}  // namespace semroad::sensors
