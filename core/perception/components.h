#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace semroad {

/// The 8-connected components of an 8-bit mask, labelled as cv::connectedComponents labels
/// them, with each one's bounding box and area. OpenCV's own statistics
/// (connectedComponentsWithStats) make a call per pixel of the image, background included: on
/// one core, 4 ms for a 900x600 bird's-eye view whose labelling takes 0.6 ms. These visit the
/// labelled pixels only.
struct Components {
  cv::Mat labels;                                               // CV_32S, 0 for the background
  std::vector<cv::Rect> boxes;                                  // by label; [0] is empty
  std::vector<int> areas;                                       // pixels, by label
  int count() const { return static_cast<int>(boxes.size()); }  // labels, background included
};

Components LabelComponents(const cv::Mat& mask);

}  // namespace semroad
