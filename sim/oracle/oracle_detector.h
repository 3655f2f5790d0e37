#pragma once

#include <cstdint>
#include <string>

#include "core/eval/perception_eval.h"
#include "core/geometry/random.h"
#include "core/perception/detector.h"
#include "sim/raycast/labeler.h"

namespace semroad::sim {

/// The perception quality the oracle simulates, per class group (the columns of the paper's
/// Table I: poles, signs, ground signs, lane samples, lane corners).
struct OracleGroupOptions {
  double sigma_px = 1.0;   // isotropic Gaussian pixel noise
  double recall = 1.0;     // share of true entities reported
  double precision = 1.0;  // share of reports that are true (the rest are false positives)
};

/// Defaults: the paper's median pixel errors as sigmas (Table I; for a 2D Gaussian the median
/// radial error is 1.1774 sigma), perfect recall and precision unless asked.
struct OracleOptions {
  OracleGroupOptions poles{1.952 / 1.1774};
  OracleGroupOptions signs{1.405 / 1.1774};
  OracleGroupOptions ground{1.077 / 1.1774};
  OracleGroupOptions lane_samples{0.524 / 1.1774};
  OracleGroupOptions lane_corners{0.717 / 1.1774};
  double confusion = 0.0;  // share of objects reported with a wrong class of their group
  // What is detectable at all: what the evaluation asks a detector for.
  int min_visible_px = PerceptionEvalOptions{}.min_visible_px;
  int min_visible_keypoints = PerceptionEvalOptions{}.min_visible_keypoints;
  int min_lane_samples = PerceptionEvalOptions{}.min_lane_samples;
  uint64_t seed = 1;
  std::string Check() const;
};

/// The oracle with a twentieth of a pixel of noise (and that sigma reported), nothing missed or
/// made up: the floor of what mapping and localization can do with perfect detections. Not
/// zero: the factors weigh each observation by its sigma.
OracleOptions NearlyExactOracleOptions();

/// A detector that reads the dataset's ground-truth labels (mav0/cam0/labels/<t_ns>.json) and
/// reports them through the detector interface with controlled noise, misses, false positives
/// and class confusion, seeded per frame (the same frame gives the same detections whatever the
/// order). For testing mapping and localization against known perception quality; it never
/// stands in for the image detector in the main job.
class OracleDetector : public Detector {
 public:
  OracleDetector(std::string dataset_dir, const OracleOptions& options);

  Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) override;
  bool NeedsImage() const override { return false; }
  /// The same from labels already in memory.
  FrameDetections FromLabels(const FrameLabels& labels) const;

 private:
  std::string labels_dir_;
  OracleOptions options_;
};

}  // namespace semroad::sim
