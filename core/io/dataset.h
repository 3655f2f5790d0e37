#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/geometry/geodesy.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/io/messages.h"

namespace semroad {

// The dataset on disk: the EuRoC/ASL layout that VIO systems read, plus GNSS and a georeference.
//   mav0/imu0/data.csv, sensor.yaml          IMU samples (kImuColumns)
//   mav0/cam0/data.csv, sensor.yaml, data/   frames (kCameraColumns), images <ns>.png
//   mav0/cam0/pcalib.txt                     (optional) the camera's inverse response, DSO's format
//   mav0/gnss0/data.csv, sensor.yaml         fixes (kGnssColumns): WGS84, ENU covariance, fix type
//   mav0/georeference.yaml                   the local ENU frame's origin
//   mav0/state_groundtruth_estimate0/        (simulated data only) true IMU states
//   groundtruth.tum                          (simulated data only) the same poses, TUM format
namespace dataset_layout {
inline const std::vector<std::string> kImuColumns = {
    "timestamp [ns]",    "w_RS_S_x [rad s^-1]", "w_RS_S_y [rad s^-1]", "w_RS_S_z [rad s^-1]",
    "a_RS_S_x [m s^-2]", "a_RS_S_y [m s^-2]",   "a_RS_S_z [m s^-2]"};
inline const std::vector<std::string> kCameraColumns = {"timestamp [ns]", "filename"};
inline const std::vector<std::string> kGnssColumns = {
    "timestamp [ns]", "latitude [deg]", "longitude [deg]", "altitude [m]",
    "cov_ee [m^2]",   "cov_en [m^2]",   "cov_eu [m^2]",    "cov_nn [m^2]",
    "cov_nu [m^2]",   "cov_uu [m^2]",   "fix_type"};
inline const std::vector<std::string> kGroundTruthColumns = {"timestamp",
                                                             "p_RS_R_x [m]",
                                                             "p_RS_R_y [m]",
                                                             "p_RS_R_z [m]",
                                                             "q_RS_w []",
                                                             "q_RS_x []",
                                                             "q_RS_y []",
                                                             "q_RS_z []",
                                                             "v_RS_R_x [m s^-1]",
                                                             "v_RS_R_y [m s^-1]",
                                                             "v_RS_R_z [m s^-1]",
                                                             "b_w_RS_S_x [rad s^-1]",
                                                             "b_w_RS_S_y [rad s^-1]",
                                                             "b_w_RS_S_z [rad s^-1]",
                                                             "b_a_RS_S_x [m s^-2]",
                                                             "b_a_RS_S_y [m s^-2]",
                                                             "b_a_RS_S_z [m s^-2]"};
// DSO's photometric calibration: one line of 256 numbers, the exposure of each grey value.
inline const std::string kInverseResponseFile = "pcalib.txt";
}  // namespace dataset_layout

/// Calibration of the IMU (imu0/sensor.yaml): extrinsics and Kalibr-style noise densities.
struct ImuCalibration {
  SE3 T_body_imu = SE3::Identity();
  double rate_hz = 200.0;
  double gyroscope_noise_density = 0.0;      // rad/s/sqrt(Hz)
  double gyroscope_random_walk = 0.0;        // rad/s^2/sqrt(Hz)
  double accelerometer_noise_density = 0.0;  // m/s^2/sqrt(Hz)
  double accelerometer_random_walk = 0.0;    // m/s^3/sqrt(Hz)
};

/// Calibration of the camera (cam0/sensor.yaml, cam0/pcalib.txt).
struct CameraCalibration {
  SE3 T_body_cam = SE3::Identity();
  double rate_hz = 10.0;
  PinholeRadtanCamera camera;
  // The exposure (linear light, 0-255) of each 8-bit grey value, non-decreasing; empty when the
  // dataset has no photometric calibration.
  std::vector<double> inverse_response;
};

/// The GNSS antenna (gnss0/sensor.yaml): its lever arm is T_BS's translation.
struct GnssCalibration {
  Eigen::Vector3d p_body_antenna = Eigen::Vector3d::Zero();
  double rate_hz = 10.0;
  std::string receiver;  // "rtk" or "consumer"
};

/// Everything a drive's dataset holds, as the core consumes it.
struct Dataset {
  std::string dir;
  GeodeticPosition origin;
  ImuCalibration imu_calibration;
  CameraCalibration camera_calibration;
  GnssCalibration gnss_calibration;
  std::vector<ImuMeasurement> imu;
  std::vector<CameraFrame> frames;
  std::vector<GnssMeasurement> gnss;
  std::vector<GroundTruthState> ground_truth;  // empty unless the dataset has ground truth
};

/// Reads a dataset folder (the one holding mav0/). Refuses malformed input with the file, the
/// line and what was wrong: a missing file or column, a non-numeric field, timestamps that do
/// not increase, a truncated line.
Result<Dataset> ReadDataset(const std::string& dir);

/// The datasets at `dir`: the folder itself if it holds mav0/, else its subfolders that do
/// (sorted); an error naming `dir` when there are none.
Result<std::vector<std::string>> DatasetsUnder(const std::string& dir);

}  // namespace semroad
