#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "core/common/result.h"
#include "core/perception/detection.h"

namespace semroad {

/// Detects the semantic entities of one camera frame. Implementations: the image detector (from
/// pixels alone) and, in the simulator, the oracle that reads the ground-truth labels.
class Detector {
 public:
  virtual ~Detector() = default;
  /// `image_bgr` is the 8-bit colour frame taken at `t_ns`.
  virtual Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) = 0;
  /// False when Detect ignores the image (the oracle), so callers can skip decoding it.
  virtual bool NeedsImage() const { return true; }
};

}  // namespace semroad
