#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/io/dataset.h"
#include "sensors/imu.h"
#include "sensors/rig.h"

namespace semroad::sensors {

/// What a simulated drive's logger writes: the streams, the calibration, and ground truth.
struct DatasetContent {
  GeodeticPosition origin;
  Rig rig;
  ImuOptions imu_options;
  std::string gnss_receiver;  // "rtk" or "consumer"
  double gnss_rate_hz = 10.0;
  std::vector<ImuMeasurement> imu;
  std::vector<CameraFrame> frames;
  std::vector<GnssMeasurement> gnss;
  std::vector<GroundTruthState> ground_truth;         // of the IMU frame, at the IMU rate
  std::vector<std::pair<int64_t, SE3>> camera_poses;  // T_world_cam per frame (ground truth)
  double true_time_offset_s = 0.0;                    // IMU clock minus camera clock
  // The camera's inverse response (mav0/cam0/pcalib.txt), 256 values; empty: not written.
  std::vector<double> inverse_response;
};

/// Writes the dataset in the layout of core/io/dataset.h under `dir` (the folder that will hold
/// mav0/), every file atomically, numbers printed so that they read back exactly. Also writes
/// groundtruth.tum and cam0_groundtruth.tum (T_world_cam per frame) beside mav0/.
Status WriteDataset(const DatasetContent& content, const std::string& dir);

}  // namespace semroad::sensors
