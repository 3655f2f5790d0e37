// The writer (sensors/) and the reader (core/io/) of the dataset layout, against each other.

#include "core/io/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sensors/dataset_writer.h"

namespace semroad::sensors {
namespace {

DatasetContent SmallContent() {
  DatasetContent c;
  c.origin = {30.274, 120.155, 10.0};
  c.rig = DefaultRig();
  c.rig.camera = c.rig.camera.Scaled(0.5);
  c.gnss_receiver = "rtk";
  for (int i = 0; i < 256; ++i) c.inverse_response.push_back(255.0 * std::pow(i / 255.0, 2.2));
  Random random(9);
  for (int k = 0; k < 50; ++k) {
    ImuMeasurement m;
    m.t_ns = 1767225600000000000LL + k * 5000000LL;
    m.gyro_rad_s =
        Eigen::Vector3d(random.Gaussian(0.1), random.Gaussian(0.1), random.Gaussian(0.1));
    m.accel_mps2 =
        Eigen::Vector3d(random.Gaussian(1), random.Gaussian(1), 9.8 + random.Gaussian(1));
    c.imu.push_back(m);
    GroundTruthState s;
    s.t_ns = m.t_ns;
    s.p_world_imu = Eigen::Vector3d(random.Gaussian(100), random.Gaussian(100), random.Gaussian(1));
    s.q_world_imu = Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(0.1, 0.2, random.Gaussian(1))));
    s.v_world_imu = Eigen::Vector3d(random.Gaussian(5), 0, 0);
    s.gyro_bias_rad_s = Eigen::Vector3d::Constant(random.Gaussian(0.01));
    c.ground_truth.push_back(s);
  }
  for (int k = 0; k < 5; ++k) {
    const int64_t t = 1767225600000000000LL + k * 100000000LL;
    c.frames.push_back({t, std::to_string(t) + ".png"});
    GnssMeasurement g;
    g.t_ns = t;
    g.position = {30.274 + random.Gaussian(1e-4), 120.155 + random.Gaussian(1e-4),
                  10 + random.Gaussian(1)};
    g.covariance_enu_m2 = Eigen::Vector3d(1e-4, 1e-4, 4e-4).asDiagonal();
    g.fix = k == 3 ? FixType::kFloat : FixType::kFixed;
    c.gnss.push_back(g);
  }
  return c;
}

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/dataset_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    ASSERT_TRUE(WriteDataset(SmallContent(), dir_).ok());
  }
  // Replaces line `line` (1-based) of a file of the dataset; "" deletes it.
  void EditLine(const std::string& file, int line, const std::string& text) {
    std::ifstream in(dir_ + "/" + file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    if (text.empty())
      lines.erase(lines.begin() + line - 1);
    else
      lines[line - 1] = text;
    std::ofstream out(dir_ + "/" + file);
    for (const auto& l : lines) out << l << "\n";
  }
  std::string ReadError() {
    const Result<Dataset> d = ReadDataset(dir_);
    return d.ok() ? "(accepted)" : d.error().message;
  }
  std::string dir_;
};

TEST_F(DatasetTest, RoundTripGivesIdenticalValues) {
  const DatasetContent c = SmallContent();
  const Result<Dataset> d = ReadDataset(dir_);
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_EQ(d->imu.size(), c.imu.size());
  for (size_t i = 0; i < c.imu.size(); ++i) {
    EXPECT_EQ(d->imu[i].t_ns, c.imu[i].t_ns);
    EXPECT_EQ(d->imu[i].gyro_rad_s, c.imu[i].gyro_rad_s);  // exact, not approximate
    EXPECT_EQ(d->imu[i].accel_mps2, c.imu[i].accel_mps2);
    EXPECT_EQ(d->ground_truth[i].p_world_imu, c.ground_truth[i].p_world_imu);
    EXPECT_EQ(d->ground_truth[i].q_world_imu.coeffs(), c.ground_truth[i].q_world_imu.coeffs());
    EXPECT_EQ(d->ground_truth[i].gyro_bias_rad_s, c.ground_truth[i].gyro_bias_rad_s);
  }
  ASSERT_EQ(d->gnss.size(), c.gnss.size());
  for (size_t i = 0; i < c.gnss.size(); ++i) {
    EXPECT_EQ(d->gnss[i].position.latitude_deg, c.gnss[i].position.latitude_deg);
    EXPECT_EQ(d->gnss[i].position.altitude_m, c.gnss[i].position.altitude_m);
    EXPECT_EQ(d->gnss[i].covariance_enu_m2, c.gnss[i].covariance_enu_m2);
    EXPECT_EQ(d->gnss[i].fix, c.gnss[i].fix);
  }
  ASSERT_EQ(d->frames.size(), c.frames.size());
  EXPECT_EQ(d->frames[2].filename, c.frames[2].filename);
  EXPECT_EQ(d->camera_calibration.camera.fx, c.rig.camera.fx);
  EXPECT_EQ(d->camera_calibration.camera.k1, c.rig.camera.k1);
  EXPECT_EQ(d->camera_calibration.inverse_response, c.inverse_response);
  EXPECT_TRUE(d->camera_calibration.T_body_cam.isApprox(c.rig.T_body_cam, 1e-15));
  EXPECT_EQ(d->gnss_calibration.p_body_antenna, c.rig.p_body_antenna);
  EXPECT_EQ(d->imu_calibration.gyroscope_noise_density, c.imu_options.noise.gyro_noise_density);
  EXPECT_EQ(d->origin.latitude_deg, 30.274);
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/groundtruth.tum"));
}

TEST_F(DatasetTest, MissingFileIsNamed) {
  std::filesystem::remove(dir_ + "/mav0/imu0/data.csv");
  EXPECT_EQ(ReadError(), dir_ + "/mav0/imu0/data.csv: cannot open: No such file or directory");
}

TEST_F(DatasetTest, MissingColumnIsNamed) {
  EditLine("mav0/imu0/data.csv", 1, "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1]");
  EXPECT_NE(ReadError().find(dir_ + "/mav0/imu0/data.csv:1: expected the header"),
            std::string::npos)
      << ReadError();
}

TEST_F(DatasetTest, NonNumericFieldIsNamed) {
  EditLine("mav0/imu0/data.csv", 4, "1767225600010000000,0.1,zero,0.3,0,0,9.8");
  EXPECT_EQ(
      ReadError(),
      dir_ + "/mav0/imu0/data.csv:4: column 'w_RS_S_y [rad s^-1]': expected a number, got 'zero'");
}

TEST_F(DatasetTest, TimestampsGoingBackIsRefused) {
  EditLine("mav0/gnss0/data.csv", 4,
           "1767225600000000000,30.274,120.155,10,1e-4,0,0,1e-4,0,4e-4,fixed");
  EXPECT_EQ(ReadError(),
            dir_ +
                "/mav0/gnss0/data.csv:4: timestamp 1767225600000000000 does not increase "
                "(previous 1767225600100000000)");
}

TEST_F(DatasetTest, TruncatedLinesAreRefused) {
  EditLine("mav0/imu0/data.csv", 7, "1767225600025000000,0.1,0.2");
  EXPECT_EQ(ReadError(), dir_ + "/mav0/imu0/data.csv:7: expected 7 fields, got 3");
  // A file cut mid-line (no final newline).
  ASSERT_TRUE(WriteDataset(SmallContent(), dir_).ok());
  const std::string path = dir_ + "/mav0/cam0/data.csv";
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  EXPECT_NE(ReadError().find(path + ":6: truncated line"), std::string::npos) << ReadError();
}

TEST_F(DatasetTest, BadFixTypeAndCalibrationAreNamed) {
  EditLine("mav0/gnss0/data.csv", 2,
           "1767225600000000000,30.274,120.155,10,1e-4,0,0,1e-4,0,4e-4,great");
  EXPECT_EQ(ReadError(), dir_ +
                             "/mav0/gnss0/data.csv:2: column 'fix_type': expected none, single, "
                             "float or fixed, got 'great'");
  ASSERT_TRUE(WriteDataset(SmallContent(), dir_).ok());
  EditLine("mav0/imu0/sensor.yaml", 8, "rate_hz: fast");
  EXPECT_NE(ReadError().find("imu0/sensor.yaml:8: rate_hz: expected a number"), std::string::npos)
      << ReadError();
}

// The photometric calibration is optional; when present it must be a whole inverse response.
TEST_F(DatasetTest, ThePhotometricCalibrationIsOptionalButWhole) {
  const std::string path = dir_ + "/mav0/cam0/pcalib.txt";
  std::filesystem::remove(path);
  const Result<Dataset> without = ReadDataset(dir_);
  ASSERT_TRUE(without.ok()) << without.error().message;
  EXPECT_TRUE(without->camera_calibration.inverse_response.empty());
  std::ofstream(path) << "0 1 2 3\n";
  EXPECT_EQ(ReadError(),
            path + ": expected 256 values (the exposure of each 8-bit grey value), got 4");
  std::ofstream(path) << "0 2 1\n";
  EXPECT_EQ(ReadError(),
            path + ": value 3: expected values that do not decrease (an inverse response)");
  std::ofstream(path) << "0 bright\n";
  EXPECT_EQ(ReadError(), path + ": value 2: expected a number, got 'bright'");
}

}  // namespace
}  // namespace semroad::sensors
