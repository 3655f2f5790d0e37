#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry/pinhole_camera.h"

namespace semroad::sim {

/// What the camera does to the light: exposure, lens and sensor. Defaults are a global-shutter
/// automotive camera in daylight.
struct CameraEffectOptions {
  double exposure_key = 0.09;  // auto exposure maps the log-mean luminance to this grey
  // The auto exposure's range; a day scene needs about 0.2, night saturates the top.
  double min_gain = 0.02, max_gain = 1.5;
  double vignetting = 0.25;      // relative light loss at the image corners
  double read_noise_dn = 1.0;    // sigma of the read noise, 8-bit digital numbers
  double full_well_dn = 2000.0;  // shot noise: variance = signal / (full well / 255)
  int motion_blur_samples = 1;   // 1: off; n: n sub-frames averaged over the exposure
  double exposure_time_s = 0.008;
  std::string Check() const;
};

/// The camera's response without noise, inverted: the exposure (linear light) of each 8-bit
/// value, scaled to 0-255 (DSO's pcalib.txt). The response is a filmic shoulder, then sRGB-like
/// gamma; photometric calibration is what measures it on a real camera.
std::vector<double> InverseResponse();

/// The lens and sensor of a pinhole-radtan camera: the world is rendered through an ideal pinhole
/// (render_camera()) wide enough to cover the distorted image, then warped through the exact
/// radial-tangential model of the calibration, exposed, vignetted, noised and quantized.
class CameraSensor {
 public:
  CameraSensor(const PinholeRadtanCamera& camera, const CameraEffectOptions& options);

  /// The ideal pinhole camera to render with: the calibration's focal lengths, no distortion, an
  /// image that contains every distorted pixel's ray.
  const PinholeRadtanCamera& render_camera() const { return render_camera_; }
  const PinholeRadtanCamera& camera() const { return camera_; }

  /// Warps a pinhole image (any type cv::remap takes) into the distorted camera image; pixels
  /// are sampled bilinearly (or nearest for labels).
  cv::Mat Distort(const cv::Mat& pinhole_image, bool nearest = false) const;

  /// The 8-bit BGR frame of linear RGBA radiance (CV_32FC4, pinhole; alpha unused): distortion,
  /// vignetting, auto exposure, shot and read noise from `noise_seed`, sRGB gamma, quantization.
  cv::Mat Expose(const cv::Mat& radiance_pinhole, uint64_t noise_seed) const;

 private:
  PinholeRadtanCamera camera_;
  PinholeRadtanCamera render_camera_;
  CameraEffectOptions options_;
  cv::Mat map_x_, map_y_;  // pinhole pixel of each distorted pixel
  cv::Mat vignette_;       // CV_32F gain per pixel
};

}  // namespace semroad::sim
