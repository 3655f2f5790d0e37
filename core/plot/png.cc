#include "core/plot/png.h"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/common/file_io.h"

namespace semroad {

Status WritePng(const cv::Mat& image, const std::string& path) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) return Error{path + ": cannot encode the image as PNG"};
  return WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace semroad
