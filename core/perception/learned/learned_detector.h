#pragma once

// The learned detector: the network of detection_net.h run on a frame (libtorch, one thread),
// its heads decoded (head_decoder.h). Built when libtorch is (SEMROAD_WITH_TORCH).

#include <memory>
#include <string>

#include "core/common/result.h"
#include "core/perception/detector.h"
#include "core/perception/learned/detection_net.h"
#include "core/perception/learned/head_decoder.h"

namespace semroad::learned {

/// The frame size a model was trained on, stored with its weights.
struct ModelInfo {
  DetectionNetOptions net;
  int frame_width = 640, frame_height = 400;
};

/// A model file: libtorch's archive of the weights with the architecture and frame size beside
/// them. Written whole or not at all (a temporary file, then a rename).
Status SaveModel(DetectionNet& net, const ModelInfo& info, const std::string& path);
/// Errors name the file and what is wrong with it (missing, not a model, another architecture).
Result<std::pair<DetectionNet, ModelInfo>> LoadModel(const std::string& path);

/// The model semroad ships (models/detector.pt in the source tree).
std::string DefaultModelPath();

class LearnedDetector : public Detector {
 public:
  /// Loads the model; errors as LoadModel's.
  static Result<std::unique_ptr<LearnedDetector>> Create(const std::string& model_path,
                                                         const DecodeOptions& decode = {});
  /// Frames of another width than the model's are scaled to it first.
  Result<FrameDetections> Detect(int64_t t_ns, const cv::Mat& image_bgr) override;
  /// The heads' maps of a frame (after the sigmoid), at the model's frame size.
  HeadMaps Heads(const cv::Mat& image_bgr);

 private:
  LearnedDetector(DetectionNet net, const ModelInfo& info, const DecodeOptions& decode);
  DetectionNet net_;
  ModelInfo info_;
  DecodeOptions decode_;
};

/// The network's output for a batch, as maps (heat after the sigmoid), one per image.
std::vector<HeadMaps> ToHeadMaps(const torch::Tensor& output);

}  // namespace semroad::learned
