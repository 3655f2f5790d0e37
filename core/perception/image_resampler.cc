#include "core/perception/image_resampler.h"

#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad {

ImageResampler::ImageResampler(const cv::Mat& map_x, const cv::Mat& map_y) {
  SEMROAD_CHECK(map_x.type() == CV_32F && map_y.type() == CV_32F && map_x.size() == map_y.size())
      << "resampler: expected two CV_32F maps of one size";
  cv::convertMaps(map_x, map_y, xy_, weights_, CV_16SC2);
  // The framed image's pixel (kFrame, kFrame) is the image's (0, 0): the integer parts move by
  // the frame, the fractions stay.
  cv::add(xy_, cv::Scalar(kFrame, kFrame), xy_);
}

cv::Mat ImageResampler::Frame(const cv::Mat& image) {
  cv::Mat framed;
  cv::copyMakeBorder(image, framed, kFrame, kFrame, kFrame, kFrame, cv::BORDER_CONSTANT,
                     cv::Scalar::all(0));
  return framed;
}

cv::Mat ImageResampler::Apply(const cv::Mat& image) const {
  return Apply(Frame(image), cv::Rect(0, 0, xy_.cols, xy_.rows));
}

cv::Mat ImageResampler::Apply(const cv::Mat& framed, const cv::Rect& roi) const {
  cv::Mat out;
  cv::remap(framed, out, xy_(roi), weights_(roi), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

}  // namespace semroad
