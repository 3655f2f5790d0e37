#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace semroad {

/// A fixed bilinear resampling of images onto another grid (a bird's-eye view, a levelled
/// view), zero where the grid leaves the image: cv::remap with BORDER_CONSTANT, to the bit.
/// Faster: OpenCV's remap takes a slow path, a border lookup per pixel, for every grid pixel
/// whose four neighbours are not all inside the image, and most of a bird's-eye view lies
/// outside it. The image is resampled from a copy in a frame of zeros instead, which holds the
/// neighbours of every pixel within half a pixel of the image and of the detectors' "none"
/// (-1, -1), so that all of them take the fast path. And the grid is resampled in bands of
/// rows, each over the columns that see the image (a bird's-eye view's near rows see it only
/// straight ahead).
class ImageResampler {
 public:
  ImageResampler() = default;
  /// `map_x`, `map_y` (CV_32F): the pixel of an `image_size` image each grid pixel reads.
  ImageResampler(const cv::Mat& map_x, const cv::Mat& map_y, const cv::Size& image_size);

  /// The image resampled onto the grid (any depth and channels cv::remap takes).
  cv::Mat Apply(const cv::Mat& image) const;
  /// Part of the grid (`roi`, inside it) resampled, from the image as Frame gives it: for
  /// callers that need the view only around what they found.
  cv::Mat Apply(const cv::Mat& framed, const cv::Rect& roi) const;
  static cv::Mat Frame(const cv::Mat& image);

 private:
  static constexpr int kFrame = 1;  // pixels of zeros around the image
  static constexpr int kBandRows = 8;
  cv::Size image_size_;
  cv::Mat xy_, weights_;         // cv::convertMaps' fixed point, in the framed image
  std::vector<cv::Rect> bands_;  // the grid pixels that may read the image
};

}  // namespace semroad
