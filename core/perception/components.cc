#include "core/perception/components.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad {

Components LabelComponents(const cv::Mat& mask) {
  SEMROAD_CHECK(mask.type() == CV_8U) << "components: expected an 8-bit mask";
  Components out;
  const int n = cv::connectedComponents(mask, out.labels, 8, CV_32S);
  std::vector<int> x0(n, mask.cols), y0(n, mask.rows), x1(n, -1), y1(n, -1);
  out.areas.assign(n, 0);
  for (int v = 0; v < mask.rows; ++v) {
    const uint8_t* m = mask.ptr<uint8_t>(v);
    const int* l = out.labels.ptr<int>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (!m[u]) continue;
      const int k = l[u];
      x0[k] = std::min(x0[k], u);
      x1[k] = std::max(x1[k], u);
      y0[k] = std::min(y0[k], v);
      y1[k] = std::max(y1[k], v);
      ++out.areas[k];
    }
  }
  out.boxes.assign(n, cv::Rect());
  for (int k = 1; k < n; ++k)
    out.boxes[k] = cv::Rect(x0[k], y0[k], x1[k] - x0[k] + 1, y1[k] - y0[k] + 1);
  return out;
}

}  // namespace semroad
