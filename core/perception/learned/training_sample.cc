#include "core/perception/learned/training_sample.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/perception/learned/head_layout.h"

namespace semroad::learned {
namespace {

bool InFrame(const Eigen::Vector2d& p, int width, int height) {
  return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width - 0.5 && p.y() < height - 0.5;
}

}  // namespace

std::string AugmentOptions::Check() const {
  if (!(min_scale > 0.0 && min_scale <= max_scale)) return "scale: expected 0 < min <= max";
  if (!(min_gamma > 0.0 && min_gamma <= max_gamma)) return "gamma: expected 0 < min <= max";
  if (max_shift_px < 0 || brightness < 0 || brightness >= 1 || colour < 0 || max_noise_dn < 0 ||
      max_blur_sigma_px < 0 || blur_probability < 0 || blur_probability > 1)
    return "expected non-negative ranges (brightness below 1, probabilities in [0, 1])";
  return "";
}

AugmentOptions NoAugmentation() {
  AugmentOptions a;
  a.min_scale = a.max_scale = 1.0;
  a.max_shift_px = 0.0;
  a.brightness = a.colour = 0.0;
  a.min_gamma = a.max_gamma = 1.0;
  a.blur_probability = 0.0;
  a.max_noise_dn = 0.0;
  return a;
}

int PaddedSize(int pixels) {
  return (pixels + kInputMultiple - 1) / kInputMultiple * kInputMultiple;
}

FrameLabels TransformLabels(const FrameLabels& labels, double scale, const cv::Point2d& shift) {
  const Eigen::Vector2d centre(0.5 * (labels.width - 1), 0.5 * (labels.height - 1));
  const Eigen::Vector2d t(shift.x, shift.y);
  const auto move = [&](const Eigen::Vector2d& p) { return scale * (p - centre) + centre + t; };
  const auto move_keypoint = [&](KeypointLabel& k) {
    k.pixel = move(k.pixel);
    k.visible = k.visible && InFrame(k.pixel, labels.width, labels.height);
  };
  FrameLabels out = labels;
  const auto move_box = [&](ObjectLabel& o) {
    // Box edges, not pixel centres, scale.
    const Eigen::Vector2d lo = move(Eigen::Vector2d(o.box[0] - 0.5, o.box[1] - 0.5));
    const Eigen::Vector2d hi = move(Eigen::Vector2d(o.box[2] + 0.5, o.box[3] + 0.5));
    const double u0 = std::max(0.0, std::round(lo.x() + 0.5)),
                 v0 = std::max(0.0, std::round(lo.y() + 0.5));
    const double u1 = std::min(labels.width - 1.0, std::round(hi.x() - 0.5));
    const double v1 = std::min(labels.height - 1.0, std::round(hi.y() - 0.5));
    const double area = (hi.x() - lo.x()) * (hi.y() - lo.y());
    const double kept = std::max(0.0, u1 - u0 + 1) * std::max(0.0, v1 - v0 + 1);
    o.box = {static_cast<int>(u0), static_cast<int>(v0), static_cast<int>(u1),
             static_cast<int>(v1)};
    o.visible_px = area > 0.0 ? static_cast<int>(o.visible_px * scale * scale * kept / area) : 0;
    if (u1 < u0 || v1 < v0) o.visible_px = 0;
    for (KeypointLabel& k : o.keypoints) move_keypoint(k);
  };
  for (ObjectLabel& o : out.objects) move_box(o);
  for (ObjectLabel& o : out.others) move_box(o);
  for (LaneLabel& l : out.lanes)
    for (KeypointLabel& s : l.samples) move_keypoint(s);
  for (CornerLabel& c : out.corners) move_keypoint(c.point);
  return out;
}

cv::Mat NetworkInput(const cv::Mat& image_bgr) {
  cv::Mat input(PaddedSize(image_bgr.rows), PaddedSize(image_bgr.cols), CV_32FC3,
                cv::Scalar::all(0.0));
  image_bgr.convertTo(input(cv::Rect(0, 0, image_bgr.cols, image_bgr.rows)), CV_32FC3, 1.0 / 255.0,
                      -0.5);
  return input;
}

TrainingSample MakeTrainingSample(const cv::Mat& image_bgr,
                                  const FrameLabels& labels,
                                  const AugmentOptions& augment,
                                  const TargetOptions& targets,
                                  Random& random) {
  const double scale =
      std::exp(random.Uniform(std::log(augment.min_scale), std::log(augment.max_scale)));
  const cv::Point2d shift(random.Uniform(-augment.max_shift_px, augment.max_shift_px),
                          random.Uniform(-augment.max_shift_px, augment.max_shift_px));
  const double cx = 0.5 * (image_bgr.cols - 1), cy = 0.5 * (image_bgr.rows - 1);
  cv::Mat moved;
  if (scale == 1.0 && shift.x == 0.0 && shift.y == 0.0) {
    moved = image_bgr;
  } else {
    const cv::Matx23d affine(scale, 0, (1 - scale) * cx + shift.x, 0, scale,
                             (1 - scale) * cy + shift.y);
    cv::warpAffine(image_bgr, moved, affine, image_bgr.size(), cv::INTER_LINEAR,
                   cv::BORDER_REFLECT_101);
  }
  // Colour in linear-ish light: a gain per channel, then a gamma, then blur and sensor noise.
  cv::Mat f;
  moved.convertTo(f, CV_32FC3, 1.0 / 255.0);
  const double gain = 1.0 + random.Uniform(-augment.brightness, augment.brightness);
  const cv::Scalar gains(gain * (1 + random.Uniform(-augment.colour, augment.colour)),
                         gain * (1 + random.Uniform(-augment.colour, augment.colour)),
                         gain * (1 + random.Uniform(-augment.colour, augment.colour)));
  cv::multiply(f, gains, f);
  const double gamma =
      std::exp(random.Uniform(std::log(augment.min_gamma), std::log(augment.max_gamma)));
  cv::max(f, 0.0, f);
  if (gamma != 1.0) cv::pow(f, gamma, f);
  if (random.Bernoulli(augment.blur_probability)) {
    const double sigma = random.Uniform(0.3, std::max(0.3, augment.max_blur_sigma_px));
    cv::GaussianBlur(f, f, cv::Size(0, 0), sigma);
  }
  const double noise = random.Uniform(0.0, augment.max_noise_dn) / 255.0;
  if (noise > 0.0) {
    cv::Mat n(f.size(), CV_32FC3);
    cv::RNG rng(random.Fork(1).seed());
    rng.fill(n, cv::RNG::NORMAL, 0.0, noise);
    f += n;
  }
  cv::min(f, 1.0, f);
  cv::max(f, 0.0, f);

  TrainingSample sample;
  sample.input = cv::Mat(PaddedSize(f.rows), PaddedSize(f.cols), CV_32FC3, cv::Scalar::all(0.0));
  cv::Mat(f - cv::Scalar::all(0.5)).copyTo(sample.input(cv::Rect(0, 0, f.cols, f.rows)));
  sample.labels = TransformLabels(labels, scale, shift);
  sample.targets = EncodeTargets(sample.labels, sample.input.cols, sample.input.rows, targets);
  return sample;
}

}  // namespace semroad::learned
