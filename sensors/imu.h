#pragma once

#include <string>
#include <vector>

#include "core/geometry/random.h"
#include "core/io/messages.h"
#include "sensors/motion.h"

namespace semroad::sensors {

/// Noise of an IMU as Kalibr and OpenVINS model it, per axis: white noise of continuous density
/// sigma_c (discrete sigma_c / sqrt(dt)) and a bias random walk of density sigma_b (stepped by
/// sigma_b * sqrt(dt)), plus a bias drawn once per drive at turn-on.
struct ImuNoiseOptions {
  double gyro_noise_density = 2.44e-4;   // rad/s/sqrt(Hz); BMI088: 0.014 deg/s/sqrt(Hz)
  double accel_noise_density = 1.72e-3;  // m/s^2/sqrt(Hz); BMI088: 175 ug/sqrt(Hz)
  // The datasheet gives no random walk; these are values of the order used for MEMS IMUs of this
  // class in public VIO datasets. Over an hour the bias drifts (1 sigma) by 2e-5 * 60 = 1.2e-3
  // rad/s = 0.07 deg/s (gyro) and 1e-4 * 60 = 6e-3 m/s^2 (accel).
  double gyro_random_walk = 2.0e-5;   // rad/s^2/sqrt(Hz)
  double accel_random_walk = 1.0e-4;  // m/s^3/sqrt(Hz)
  // Turn-on biases: the datasheet's zero-rate offset is +-1 deg/s, zero-g offset +-20 mg; drawn
  // as Gaussians with half of those as sigma.
  double gyro_turn_on_sigma = 8.7e-3;  // rad/s (0.5 deg/s)
  double accel_turn_on_sigma = 0.098;  // m/s^2 (10 mg)
};

/// A Bosch BMI088 at 200 Hz: range, resolution and noise.
struct ImuOptions {
  double rate_hz = 200.0;
  double gyro_range_rad_s = 2000.0 * M_PI / 180.0;
  double accel_range_mps2 = 24.0 * 9.80665;
  int bits = 16;  // quantization over the full range
  ImuNoiseOptions noise;
  bool noisy = true;     // false: exact measurements (still saturated and quantized if asked)
  bool quantize = true;  // 16-bit resolution
  std::string Check() const;
  double GyroLsb() const { return 2.0 * gyro_range_rad_s / (1 << bits); }
  double AccelLsb() const { return 2.0 * accel_range_mps2 / (1 << bits); }
};

/// The exact IMU measurements of a motion at the IMU's rate from t = 0: the angular rate in the
/// IMU frame and the specific force R_imu_world (a_imu_world - g_world) of the IMU's own point
/// (lever arm included), with g_world = (0, 0, -gravity).
std::vector<ImuMeasurement> IdealImu(const BodyMotion& motion,
                                     const SE3& T_body_imu,
                                     double gravity_mps2,
                                     double rate_hz,
                                     int64_t t0_ns);

/// The true biases of each sample of a noisy stream.
struct ImuBias {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};

/// Adds turn-on bias, bias random walk and white noise (when options.noisy), then saturates and
/// quantizes (when options.quantize). `biases`, if given, receives the true bias of each sample.
std::vector<ImuMeasurement> CorruptImu(const std::vector<ImuMeasurement>& ideal,
                                       const ImuOptions& options,
                                       Random& random,
                                       std::vector<ImuBias>* biases = nullptr);

}  // namespace semroad::sensors
