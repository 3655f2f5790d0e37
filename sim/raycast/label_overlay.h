#pragma once

#include <opencv2/core.hpp>

#include "sim/raycast/labeler.h"

namespace semroad::sim {

/// The frame with its labels drawn on it, for people: boxes per class, keypoints (filled when
/// visible, hollow when occluded) with their index, lane samples and dash corners.
cv::Mat DrawLabels(const cv::Mat& image_bgr, const FrameLabels& labels);

/// Instance ids as colours (a fixed hash per id; black where nothing was hit).
cv::Mat ColorizeInstances(const cv::Mat& instances);

}  // namespace semroad::sim
