#pragma once

// The learned detector's network (Sec. II-C): a small encoder to 1/32 of the input, a
// feature-pyramid decoder back to 1/4, and two heads there, one for the heatmaps and one for the
// regressions of head_layout.h. Sized for a CPU core: a 640x400 frame in about 10 ms.

#include <torch/torch.h>

namespace semroad::learned {

struct DetectionNetOptions {
  int stem = 8;
  std::array<int, 4> stages = {16, 32, 64, 96};  // at 1/4, 1/8, 1/16, 1/32
  int decoder = 24;                              // channels of the decoder and heads
};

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

}  // namespace semroad::learned
