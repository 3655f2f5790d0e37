#pragma once

// The learned detector's network (Sec. II-C): a small encoder to 1/32 of the input, a
// feature-pyramid decoder back to 1/4, and two heads there, one for the heatmaps and one for the
// regressions of head_layout.h. Sized for a CPU core: a 640x400 frame in about 10 ms.

#include <torch/torch.h>

#include "core/common/result.h"
#include "core/perception/learned/head_targets.h"
#include "core/perception/learned/model_file.h"

namespace semroad::learned {

/// nn::Sequential with a plain forward, so that one can hold another.
class StackImpl : public torch::nn::SequentialImpl {
 public:
  using SequentialImpl::SequentialImpl;
  torch::Tensor forward(torch::Tensor x) { return SequentialImpl::forward(std::move(x)); }
};
TORCH_MODULE(Stack);

class DetectionNetImpl : public torch::nn::Module {
 public:
  explicit DetectionNetImpl(const DetectionNetOptions& options = {});
  /// (N, 3, H, W) BGR in [-0.5, 0.5], H and W multiples of kInputMultiple, to
  /// (N, kOutputChannels, H / 4, W / 4): heatmap logits, then regressions.
  torch::Tensor forward(torch::Tensor x);
  /// The same as heatmap logits and regressions apart (inference: no concatenation).
  std::pair<torch::Tensor, torch::Tensor> Heads(torch::Tensor x);
  /// Inference: the weights in channels-last order, the faster one for libtorch's CPU
  /// convolutions given an input in it.
  void UseChannelsLast();
  const DetectionNetOptions& options() const { return options_; }

 private:
  DetectionNetOptions options_;
  Stack stem_{nullptr};
  std::array<Stack, 4> stages_{nullptr, nullptr, nullptr, nullptr};
  std::array<torch::nn::Conv2d, 4> lateral_{nullptr, nullptr, nullptr, nullptr};
  std::array<Stack, 3> smooth_{nullptr, nullptr, nullptr};
  Stack heat_{nullptr}, regression_{nullptr};
};
TORCH_MODULE(DetectionNet);

/// A model file: libtorch's archive of the weights with the architecture and frame size beside
/// them. Written whole or not at all (a temporary file, then a rename).
Status SaveModel(DetectionNet& net, const ModelInfo& info, const std::string& path);
/// Errors name the file and what is wrong with it (missing, not a model, another architecture).
Result<std::pair<DetectionNet, ModelInfo>> LoadModel(const std::string& path);

/// The network's heads for a batch (DetectionNetImpl::Heads), as maps (heat after the sigmoid),
/// one per image.
std::vector<HeadMaps> ToHeadMaps(const torch::Tensor& heat_logits,
                                 const torch::Tensor& regressions);

}  // namespace semroad::learned
