#pragma once

// One training sample of the learned detector: a labelled frame, scaled, shifted and recoloured
// (scale, colour, blur and noise augmentation), with its labels moved alike and the heads'
// targets. Without torch, so that it is tested (and sanitized) with the rest of core.

#include <opencv2/core.hpp>

#include "core/geometry/random.h"
#include "core/io/frame_labels.h"
#include "core/perception/learned/head_targets.h"

namespace semroad::learned {

struct AugmentOptions {
  double min_scale = 0.8, max_scale = 1.25;  // about the frame's centre
  double max_shift_px = 32.0;
  double brightness = 0.35;  // gain in [1 - b, 1 + b]
  double colour = 0.08;      // per channel gain, beside it
  double min_gamma = 0.75, max_gamma = 1.3;
  double blur_probability = 0.3, max_blur_sigma_px = 1.2;
  double max_noise_dn = 6.0;  // Gaussian, 8-bit grey values
  std::string Check() const;
};

/// No augmentation: the frame as rendered (for evaluation and tests).
AugmentOptions NoAugmentation();

/// The padded input size of a frame: each side rounded up to kInputMultiple.
int PaddedSize(int pixels);

struct TrainingSample {
  cv::Mat input;       // CV_32FC3, padded, BGR in [-0.5, 0.5] (the network's input)
  FrameLabels labels;  // moved with the image
  HeadMaps targets;
};

/// Moves labels by p' = scale (p - centre) + centre + shift: boxes to their visible part inside
/// the frame (visible pixels scaled), keypoints, samples and corners outside it hidden.
FrameLabels TransformLabels(const FrameLabels& labels, double scale, const cv::Point2d& shift);

/// The network's input for an 8-bit BGR frame: BGR / 255 - 0.5, padded with zeros.
cv::Mat NetworkInput(const cv::Mat& image_bgr);

TrainingSample MakeTrainingSample(const cv::Mat& image_bgr,
                                  const FrameLabels& labels,
                                  const AugmentOptions& augment,
                                  const TargetOptions& targets,
                                  Random& random);

}  // namespace semroad::learned
