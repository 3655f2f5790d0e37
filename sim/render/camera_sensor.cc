#include "sim/render/camera_sensor.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/common/check.h"
#include "core/geometry/random.h"

namespace semroad::sim {
namespace {

// The response: a filmic shoulder that reaches 255 DN at an exposure of 2.4, then gamma.
constexpr float kShoulderDn = 318.75f, kShoulderKnee = 0.6f;
constexpr double kGammaExponent = 2.2;

}  // namespace

std::vector<double> InverseResponse() {
  std::vector<double> exposure(256);
  for (int dn = 0; dn < 256; ++dn) {
    const double linear_dn = 255.0 * std::pow(dn / 255.0, kGammaExponent);
    exposure[dn] = kShoulderKnee * linear_dn / (kShoulderDn - linear_dn);
  }
  const double top = exposure.back();
  for (double& e : exposure) e *= 255.0 / top;
  return exposure;
}

std::string CameraEffectOptions::Check() const {
  if (!(exposure_key > 0.0 && exposure_key < 1.0)) return "exposure_key: expected in (0, 1)";
  if (!(min_gain > 0.0 && max_gain >= min_gain)) return "gain range: expected 0 < min <= max";
  if (!(vignetting >= 0.0 && vignetting < 1.0)) return "vignetting: expected in [0, 1)";
  if (!(read_noise_dn >= 0.0 && read_noise_dn <= 50.0)) return "read_noise_dn: expected 0 to 50";
  if (!(full_well_dn >= 0.0)) return "full_well_dn: expected >= 0 (0: no shot noise)";
  if (motion_blur_samples < 1 || motion_blur_samples > 32)
    return "motion_blur_samples: expected 1 to 32";
  if (!(exposure_time_s >= 0.0 && exposure_time_s <= 0.1))
    return "exposure_time_s: expected 0 to 0.1 s";
  return "";
}

CameraSensor::CameraSensor(const PinholeRadtanCamera& camera, const CameraEffectOptions& options)
    : camera_(camera), options_(options) {
  SEMROAD_CHECK(camera.Check().empty()) << camera.Check();
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  // The undistorted rays of the image's border bound the pinhole render (barrel distortion
  // pulls the corners in, so the render is larger than the image).
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  const auto extend = [&](double u, double v) {
    const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(u, v));
    x_min = std::min(x_min, ray.x());
    x_max = std::max(x_max, ray.x());
    y_min = std::min(y_min, ray.y());
    y_max = std::max(y_max, ray.y());
  };
  for (int u = 0; u < camera.width; ++u) {
    extend(u - 0.5, -0.5);
    extend(u - 0.5, camera.height - 0.5);
  }
  for (int v = 0; v < camera.height; ++v) {
    extend(-0.5, v - 0.5);
    extend(camera.width - 0.5, v - 0.5);
  }
  constexpr double kMarginPx = 2.0;  // room for the bilinear footprint
  render_camera_ = camera;
  render_camera_.k1 = render_camera_.k2 = render_camera_.p1 = render_camera_.p2 = 0.0;
  const double left = -x_min * camera.fx + kMarginPx, right = x_max * camera.fx + kMarginPx;
  const double top = -y_min * camera.fy + kMarginPx, bottom = y_max * camera.fy + kMarginPx;
  render_camera_.width = static_cast<int>(std::ceil(left + right));
  render_camera_.height = static_cast<int>(std::ceil(top + bottom));
  render_camera_.cx = left - 0.5;
  render_camera_.cy = top - 0.5;

  map_x_.create(camera.height, camera.width, CV_32F);
  map_y_.create(camera.height, camera.width, CV_32F);
  vignette_.create(camera.height, camera.width, CV_32F);
  const double corner_r2 = std::pow(0.5 * camera.width, 2) + std::pow(0.5 * camera.height, 2);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(u, v));
      map_x_.at<float>(v, u) = static_cast<float>(render_camera_.fx * ray.x() + render_camera_.cx);
      map_y_.at<float>(v, u) = static_cast<float>(render_camera_.fy * ray.y() + render_camera_.cy);
      // cos^4-like falloff, scaled to lose `vignetting` at the corners.
      const double r2 = (std::pow(u - camera.cx, 2) + std::pow(v - camera.cy, 2)) / corner_r2;
      vignette_.at<float>(v, u) = static_cast<float>(1.0 - options.vignetting * r2 * r2);
    }
  }
}

cv::Mat CameraSensor::Distort(const cv::Mat& pinhole_image, bool nearest) const {
  SEMROAD_CHECK(pinhole_image.cols == render_camera_.width &&
                pinhole_image.rows == render_camera_.height)
      << "pinhole image is " << pinhole_image.cols << "x" << pinhole_image.rows << ", expected "
      << render_camera_.width << "x" << render_camera_.height;
  cv::Mat out;
  cv::remap(pinhole_image, out, map_x_, map_y_, nearest ? cv::INTER_NEAREST : cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
  return out;
}

cv::Mat CameraSensor::Expose(const cv::Mat& radiance_pinhole, uint64_t noise_seed) const {
  SEMROAD_CHECK(radiance_pinhole.type() == CV_32FC4) << "radiance must be CV_32FC4 (RGBA)";
  const cv::Mat linear = Distort(radiance_pinhole);
  // Auto exposure on the log-mean luminance of this frame alone (every 4th pixel), so a frame
  // never depends on the ones before it.
  double log_sum = 0.0;
  int count = 0;
  for (int v = 0; v < linear.rows; v += 4) {
    const cv::Vec4f* row = linear.ptr<cv::Vec4f>(v);
    const float* gain_row = vignette_.ptr<float>(v);
    for (int u = 0; u < linear.cols; u += 4) {
      const double y = gain_row[u] * (0.2126 * row[u][0] + 0.7152 * row[u][1] + 0.0722 * row[u][2]);
      log_sum += std::log(y + 1e-4);
      ++count;
    }
  }
  const double gain = std::clamp(options_.exposure_key / std::exp(log_sum / count),
                                 options_.min_gain, options_.max_gain);

  // sRGB-like gamma of the linear sensor signal, tabulated in 1/16 DN steps.
  constexpr int kLutSteps = 16;
  static const std::vector<uint8_t> kGamma = [] {
    std::vector<uint8_t> lut(256 * kLutSteps);
    for (size_t i = 0; i < lut.size(); ++i) {
      lut[i] = static_cast<uint8_t>(std::lround(
          255.0 * std::pow(static_cast<double>(i) / (lut.size() - 1), 1.0 / kGammaExponent)));
    }
    return lut;
  }();
  const float dn_per_electron =
      options_.full_well_dn > 0.0 ? static_cast<float>(255.0 / options_.full_well_dn) : 0.0f;
  const float read_variance = static_cast<float>(options_.read_noise_dn * options_.read_noise_dn);
  cv::Mat bgr(linear.size(), CV_8UC3);
  // Rows are independent, each with noise from its own seed, so the result is the same for any
  // number of OpenCV threads.
  cv::parallel_for_(cv::Range(0, linear.rows), [&](const cv::Range& range) {
    cv::Mat noise(1, linear.cols * 3, CV_32F);
    for (int v = range.start; v < range.end; ++v) {
      cv::RNG rng(MixSeed(noise_seed, static_cast<uint64_t>(v)));
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
      const cv::Vec4f* in = linear.ptr<cv::Vec4f>(v);
      const float* vignette = vignette_.ptr<float>(v);
      const float* n = noise.ptr<float>(0);
      cv::Vec3b* out = bgr.ptr<cv::Vec3b>(v);
      for (int u = 0; u < linear.cols; ++u) {
        for (int c = 0; c < 3; ++c) {
          // A filmic shoulder, then shot noise (Poisson, Gaussian at these counts) and read
          // noise.
          const float exposed = in[u][c] * vignette[u] * static_cast<float>(gain);
          const float dn = std::min(255.0f, kShoulderDn * exposed / (exposed + kShoulderKnee));
          const float sigma = std::sqrt(dn * dn_per_electron + read_variance);
          const float noisy = std::clamp(dn + sigma * n[3 * u + c], 0.0f, 255.0f);
          out[u][2 - c] = kGamma[static_cast<size_t>(noisy * (kGamma.size() - 1) / 255.0f)];
        }
      }
    }
  });
  return bgr;
}

}  // namespace semroad::sim
