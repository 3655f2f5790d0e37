#pragma once

// The learned detector: the network of detection_net.h run on a frame (libtorch, one thread),
// its heads decoded (head_decoder.h). Built when libtorch is (SEMROAD_WITH_TORCH).

#include <memory>
#include <string>

#include "core/common/result.h"
#include "core/perception/detector.h"
#include "core/perception/learned/head_decoder.h"
#include "core/perception/learned/model_file.h"

namespace semroad::learned {

/// Whether a model file loads (LoadModel's errors), without keeping it.
Result<ModelInfo> CheckModel(const std::string& path);

class LearnedDetector : public Detector {
 public:
  /// Loads the model; errors as LoadModel's.
  static Result<std::unique_ptr<LearnedDetector>> Create(const std::string& model_path,
                                                         const DecodeOptions& decode = {});
  /// Frames of another width than the model's are scaled to it first.
  Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) override;
  /// The heads' maps of a frame (after the sigmoid), at the model's frame size.
  HeadMaps Heads(const cv::Mat& image_bgr);
  ~LearnedDetector() override;

 private:
  struct Network;  // libtorch's module, kept out of this header
  LearnedDetector(std::unique_ptr<Network> net, const ModelInfo& info, const DecodeOptions& decode);
  std::unique_ptr<Network> net_;
  ModelInfo info_;
  DecodeOptions decode_;
};

}  // namespace semroad::learned
