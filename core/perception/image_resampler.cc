#include "core/perception/image_resampler.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad {

ImageResampler::ImageResampler(const cv::Mat& map_x,
                               const cv::Mat& map_y,
                               const cv::Size& image_size)
    : image_size_(image_size) {
  SEMROAD_CHECK(map_x.type() == CV_32F && map_y.type() == CV_32F && map_x.size() == map_y.size())
      << "resampler: expected two CV_32F maps of one size";
  cv::convertMaps(map_x, map_y, xy_, weights_, CV_16SC2);
  // The framed image's pixel (kFrame, kFrame) is the image's (0, 0): the integer parts move by
  // the frame, the fractions stay.
  cv::add(xy_, cv::Scalar(kFrame, kFrame), xy_);
  // A grid pixel reads zeros only (its bilinear neighbours all outside the image) when it lies
  // a pixel or more beyond the outer pixels' centres.
  for (int v0 = 0; v0 < map_x.rows; v0 += kBandRows) {
    int c0 = map_x.cols, c1 = -1;
    const int v1 = std::min(map_x.rows, v0 + kBandRows);
    for (int v = v0; v < v1; ++v) {
      for (int u = 0; u < map_x.cols; ++u) {
        const float x = map_x.at<float>(v, u), y = map_y.at<float>(v, u);
        if (x > -1.0f && y > -1.0f && x < image_size.width && y < image_size.height) {
          c0 = std::min(c0, u);
          c1 = std::max(c1, u);
        }
      }
    }
    if (c1 >= c0) bands_.emplace_back(c0, v0, c1 - c0 + 1, v1 - v0);
  }
}

cv::Mat ImageResampler::Frame(const cv::Mat& image) {
  cv::Mat framed;
  cv::copyMakeBorder(image, framed, kFrame, kFrame, kFrame, kFrame, cv::BORDER_CONSTANT,
                     cv::Scalar::all(0));
  return framed;
}

cv::Mat ImageResampler::Apply(const cv::Mat& image) const {
  SEMROAD_CHECK(image.size() == image_size_)
      << "resampler: expected a " << image_size_.width << "x" << image_size_.height << " image";
  const cv::Mat framed = Frame(image);
  cv::Mat out(xy_.size(), image.type(), cv::Scalar::all(0));
  for (const cv::Rect& band : bands_) {
    cv::Mat part = out(band);  // remap writes into it: it has the size and type already
    cv::remap(framed, part, xy_(band), weights_(band), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  }
  return out;
}

cv::Mat ImageResampler::Apply(const cv::Mat& framed, const cv::Rect& roi) const {
  SEMROAD_CHECK(framed.cols == image_size_.width + 2 * kFrame &&
                framed.rows == image_size_.height + 2 * kFrame)
      << "resampler: expected an image from Frame()";
  cv::Mat out;
  cv::remap(framed, out, xy_(roi), weights_(roi), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

}  // namespace semroad
