#include "core/io/dataset.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/common/file_io.h"
#include "core/io/csv.h"

namespace semroad {
namespace {

// yaml-cpp stays inside this file: the rest of the core sees the structs only.
class YamlFile {
 public:
  static Result<YamlFile> Open(const std::string& path) {
    if (!std::filesystem::exists(path)) return Error{path + ": missing file"};
    YamlFile f;
    f.path_ = path;
    try {
      f.root_ = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      return Error{path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
    }
    if (!f.root_.IsMap()) return Error{path + ": expected a mapping of keys"};
    return f;
  }

  std::optional<double> Number(const std::string& key, Error* error) const {
    const YAML::Node n = root_[key];
    double v = 0;
    if (!n || !n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      *error = Error{Where(n) + key + ": expected a number"};
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::vector<double>> Numbers(const YAML::Node& n,
                                             const std::string& key,
                                             size_t count,
                                             Error* error) const {
    std::vector<double> v;
    if (n && n.IsSequence() && n.size() == count) {
      for (const auto& x : n) {
        double d = 0;
        if (!YAML::convert<double>::decode(x, d)) break;
        v.push_back(d);
      }
    }
    if (v.size() != count) {
      *error = Error{Where(n) + key + ": expected a list of " + std::to_string(count) + " numbers"};
      return std::nullopt;
    }
    return v;
  }

  std::optional<SE3> TBS(Error* error) const {
    const YAML::Node t = root_["T_BS"];
    if (!t || !t.IsMap()) {
      *error = Error{Where(t) + "T_BS: expected a mapping with rows, cols and data"};
      return std::nullopt;
    }
    const auto data = Numbers(t["data"], "T_BS.data", 16, error);
    if (!data) return std::nullopt;
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = (*data)[i];
    const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) {
      *error = Error{Where(t) + "T_BS: the rotation part is not a rotation"};
      return std::nullopt;
    }
    SE3 T = SE3::Identity();
    T.linear() = R;
    T.translation() = m.topRightCorner<3, 1>();
    return T;
  }

  const YAML::Node& root() const { return root_; }
  std::string Where(const YAML::Node& n) const {
    const int line = n && n.Mark().line >= 0 ? n.Mark().line + 1 : 1;
    return path_ + ":" + std::to_string(line) + ": ";
  }

 private:
  std::string path_;
  YAML::Node root_;
};

// Reads all rows of a CSV with strictly increasing timestamps (column 0).
template <typename Row>
Status ReadRows(const std::string& path, const std::vector<std::string>& columns, Row row) {
  Result<CsvReader> opened = CsvReader::Open(path, columns);
  if (!opened.ok()) return opened.error();
  CsvReader csv = opened.value();
  std::vector<std::string> fields;
  int64_t previous = std::numeric_limits<int64_t>::min();
  while (csv.Next(&fields)) {
    const int64_t t = csv.Int(fields, 0);
    if (!csv.status().ok()) break;
    if (t <= previous) {
      csv.Fail("timestamp " + std::to_string(t) + " does not increase (previous " +
               std::to_string(previous) + ")");
      break;
    }
    previous = t;
    row(csv, fields, t);
    if (!csv.status().ok()) break;
  }
  return csv.status();
}

Status ReadImu(const std::string& mav0, Dataset* d) {
  Result<YamlFile> y = YamlFile::Open(mav0 + "/imu0/sensor.yaml");
  if (!y.ok()) return y.error();
  Error error;
  const auto T = y->TBS(&error);
  const auto rate = y->Number("rate_hz", &error);
  const auto gn = y->Number("gyroscope_noise_density", &error);
  const auto gw = y->Number("gyroscope_random_walk", &error);
  const auto an = y->Number("accelerometer_noise_density", &error);
  const auto aw = y->Number("accelerometer_random_walk", &error);
  if (!T || !rate || !gn || !gw || !an || !aw) return error;
  d->imu_calibration = {*T, *rate, *gn, *gw, *an, *aw};
  return ReadRows(mav0 + "/imu0/data.csv", dataset_layout::kImuColumns,
                  [&](CsvReader& csv, const std::vector<std::string>& f, int64_t t) {
                    ImuMeasurement m;
                    m.t_ns = t;
                    for (int i = 0; i < 3; ++i) {
                      m.gyro_rad_s[i] = csv.Double(f, 1 + i);
                      m.accel_mps2[i] = csv.Double(f, 4 + i);
                    }
                    d->imu.push_back(m);
                  });
}

// An optional file: absent, the response stays unknown (empty).
Status ReadInverseResponse(const std::string& path, std::vector<double>* response) {
  if (!std::filesystem::exists(path)) return OkStatus();
  const Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  std::istringstream numbers(text.value());
  std::string word;
  while (numbers >> word) {
    const std::string where = path + ": value " + std::to_string(response->size() + 1) + ": ";
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size() || !std::isfinite(v))
      return Error{where + "expected a number, got '" + word + "'"};
    if (!response->empty() && v < response->back())
      return Error{where + "expected values that do not decrease (an inverse response)"};
    response->push_back(v);
  }
  if (response->size() != 256) {
    return Error{path + ": expected 256 values (the exposure of each 8-bit grey value), got " +
                 std::to_string(response->size())};
  }
  if (!(response->back() > response->front()))
    return Error{path + ": expected the last value above the first"};
  return OkStatus();
}

Status ReadCamera(const std::string& mav0, Dataset* d) {
  Result<YamlFile> y = YamlFile::Open(mav0 + "/cam0/sensor.yaml");
  if (!y.ok()) return y.error();
  Error error;
  const auto T = y->TBS(&error);
  const auto rate = y->Number("rate_hz", &error);
  const auto resolution = y->Numbers(y->root()["resolution"], "resolution", 2, &error);
  const auto intrinsics = y->Numbers(y->root()["intrinsics"], "intrinsics", 4, &error);
  const auto distortion =
      y->Numbers(y->root()["distortion_coefficients"], "distortion_coefficients", 4, &error);
  if (!T || !rate || !resolution || !intrinsics || !distortion) return error;
  const YAML::Node model = y->root()["distortion_model"];
  if (!model || model.as<std::string>("") != "radial-tangential") {
    return Error{y->Where(model) + "distortion_model: expected radial-tangential"};
  }
  CameraCalibration& c = d->camera_calibration;
  c.T_body_cam = *T;
  c.rate_hz = *rate;
  c.camera.width = static_cast<int>((*resolution)[0]);
  c.camera.height = static_cast<int>((*resolution)[1]);
  c.camera.fx = (*intrinsics)[0];
  c.camera.fy = (*intrinsics)[1];
  c.camera.cx = (*intrinsics)[2];
  c.camera.cy = (*intrinsics)[3];
  c.camera.k1 = (*distortion)[0];
  c.camera.k2 = (*distortion)[1];
  c.camera.p1 = (*distortion)[2];
  c.camera.p2 = (*distortion)[3];
  if (const std::string problem = c.camera.Check(); !problem.empty()) {
    return Error{y->Where(y->root()["intrinsics"]) + "camera: " + problem};
  }
  if (Status s = ReadInverseResponse(mav0 + "/cam0/" + dataset_layout::kInverseResponseFile,
                                     &c.inverse_response);
      !s.ok()) {
    return s;
  }
  return ReadRows(mav0 + "/cam0/data.csv", dataset_layout::kCameraColumns,
                  [&](CsvReader& csv, const std::vector<std::string>& f, int64_t t) {
                    if (f[1].empty()) csv.Fail("column 'filename': empty");
                    d->frames.push_back({t, f[1]});
                  });
}

Status ReadGnss(const std::string& mav0, Dataset* d) {
  Result<YamlFile> y = YamlFile::Open(mav0 + "/gnss0/sensor.yaml");
  if (!y.ok()) return y.error();
  Error error;
  const auto T = y->TBS(&error);
  const auto rate = y->Number("rate_hz", &error);
  if (!T || !rate) return error;
  d->gnss_calibration.p_body_antenna = T->translation();
  d->gnss_calibration.rate_hz = *rate;
  d->gnss_calibration.receiver =
      y->root()["receiver"] ? y->root()["receiver"].as<std::string>("") : "";

  Result<YamlFile> g = YamlFile::Open(mav0 + "/georeference.yaml");
  if (!g.ok()) return g.error();
  const auto lat = g->Number("latitude_deg", &error);
  const auto lon = g->Number("longitude_deg", &error);
  const auto alt = g->Number("altitude_m", &error);
  if (!lat || !lon || !alt) return error;
  d->origin = {*lat, *lon, *alt};

  return ReadRows(
      mav0 + "/gnss0/data.csv", dataset_layout::kGnssColumns,
      [&](CsvReader& csv, const std::vector<std::string>& f, int64_t t) {
        GnssMeasurement m;
        m.t_ns = t;
        const std::string& type = f[10];
        if (type == "none")
          m.fix = FixType::kNone;
        else if (type == "single")
          m.fix = FixType::kSingle;
        else if (type == "float")
          m.fix = FixType::kFloat;
        else if (type == "fixed")
          m.fix = FixType::kFixed;
        else {
          csv.Fail("column 'fix_type': expected none, single, float or fixed, got '" + type + "'");
          return;
        }
        if (m.fix == FixType::kNone) {
          // No solution: the receiver writes no position.
          const double nan = std::numeric_limits<double>::quiet_NaN();
          m.position = {nan, nan, nan};
          m.covariance_enu_m2.setConstant(nan);
        } else {
          m.position = {csv.Double(f, 1), csv.Double(f, 2), csv.Double(f, 3)};
          const double c[6] = {csv.Double(f, 4), csv.Double(f, 5), csv.Double(f, 6),
                               csv.Double(f, 7), csv.Double(f, 8), csv.Double(f, 9)};
          m.covariance_enu_m2 << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
        }
        d->gnss.push_back(m);
      });
}

Status ReadGroundTruth(const std::string& mav0, Dataset* d) {
  return ReadRows(mav0 + "/state_groundtruth_estimate0/data.csv",
                  dataset_layout::kGroundTruthColumns,
                  [&](CsvReader& csv, const std::vector<std::string>& f, int64_t t) {
                    GroundTruthState s;
                    s.t_ns = t;
                    double v[16];
                    for (int i = 0; i < 16; ++i) v[i] = csv.Double(f, 1 + i);
                    s.p_world_imu = Eigen::Vector3d(v[0], v[1], v[2]);
                    s.q_world_imu = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
                    if (std::abs(s.q_world_imu.norm() - 1.0) > 1e-6) {
                      csv.Fail("q_RS: not a unit quaternion");
                      return;
                    }
                    s.v_world_imu = Eigen::Vector3d(v[7], v[8], v[9]);
                    s.gyro_bias_rad_s = Eigen::Vector3d(v[10], v[11], v[12]);
                    s.accel_bias_mps2 = Eigen::Vector3d(v[13], v[14], v[15]);
                    d->ground_truth.push_back(s);
                  });
}

}  // namespace

Result<Dataset> ReadDataset(const std::string& dir) {
  Dataset d;
  d.dir = dir;
  const std::string mav0 = dir + "/mav0";
  if (!std::filesystem::is_directory(mav0)) return Error{mav0 + ": missing folder (not a dataset)"};
  for (const auto& read : {ReadImu, ReadCamera, ReadGnss}) {
    if (Status s = read(mav0, &d); !s.ok()) return s.error();
  }
  if (std::filesystem::exists(mav0 + "/state_groundtruth_estimate0/data.csv")) {
    if (Status s = ReadGroundTruth(mav0, &d); !s.ok()) return s.error();
  }
  return d;
}

Result<std::vector<std::string>> DatasetsUnder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> datasets;
  std::error_code ec;
  if (fs::is_directory(dir + "/mav0", ec)) {
    datasets.push_back(dir);
  } else if (fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (fs::is_directory(entry.path() / "mav0")) datasets.push_back(entry.path().string());
    }
    std::sort(datasets.begin(), datasets.end());
  }
  if (datasets.empty()) return Error{dir + ": no dataset (a folder holding mav0/) here or below"};
  return datasets;
}

}  // namespace semroad
