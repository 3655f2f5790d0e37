#include "core/perception/learned/detection_net.h"

#include "core/perception/learned/head_layout.h"

namespace semroad::learned {
namespace {

namespace nn = torch::nn;

Stack ConvBnRelu(int in, int out, int stride) {
  return Stack(
      nn::Conv2d(nn::Conv2dOptions(in, out, 3).stride(stride).padding(1).bias(false)),
      nn::BatchNorm2d(out), nn::ReLU(nn::ReLUOptions().inplace(true)));
}

// A depthwise 3x3 then a pointwise 1x1 convolution: most of a 3x3's reach for a ninth of its cost.
Stack Separable(int channels) {
  return Stack(
      nn::Conv2d(nn::Conv2dOptions(channels, channels, 3).padding(1).groups(channels).bias(false)),
      nn::BatchNorm2d(channels), nn::ReLU(nn::ReLUOptions().inplace(true)),
      nn::Conv2d(nn::Conv2dOptions(channels, channels, 1).bias(false)), nn::BatchNorm2d(channels),
      nn::ReLU(nn::ReLUOptions().inplace(true)));
}

Stack Head(int channels, int outputs, double bias) {
  Stack head(Separable(channels), nn::Conv2d(nn::Conv2dOptions(channels, outputs, 1)));
  auto last = head->ptr(1)->as<nn::Conv2d>();
  torch::NoGradGuard no_grad;
  last->bias.fill_(bias);
  return head;
}

torch::Tensor UpsampleTo(const torch::Tensor& x, const torch::Tensor& like) {
  return nn::functional::interpolate(
      x, nn::functional::InterpolateFuncOptions()
             .size(std::vector<int64_t>{like.size(2), like.size(3)})
             .mode(torch::kNearest));
}

}  // namespace

DetectionNetImpl::DetectionNetImpl(const DetectionNetOptions& options) : options_(options) {
  stem_ = register_module("stem", ConvBnRelu(3, options.stem, 2));
  int in = options.stem;
  for (int i = 0; i < 4; ++i) {
    const int out = options.stages[i];
    stages_[i] = register_module("stage" + std::to_string(i),
                                 Stack(ConvBnRelu(in, out, 2), Separable(out)));
    lateral_[i] = register_module("lateral" + std::to_string(i),
                                  nn::Conv2d(nn::Conv2dOptions(out, options.decoder, 1)));
    in = out;
  }
  for (int i = 0; i < 3; ++i)
    smooth_[i] = register_module("smooth" + std::to_string(i), Separable(options.decoder));
  // Heatmap logits start at a prior of 0.1 (CenterNet's focal-loss start).
  heat_ = register_module("heat", Head(options.decoder, kHeatChannels, -2.19));
  regression_ = register_module("regression", Head(options.decoder, kRegressionChannels, 0.0));
}

torch::Tensor DetectionNetImpl::forward(torch::Tensor x) {
  std::array<torch::Tensor, 4> features;
  x = stem_->forward(x);
  for (int i = 0; i < 4; ++i) x = features[i] = stages_[i]->forward(x);
  torch::Tensor p = lateral_[3]->forward(features[3]);
  for (int i = 2; i >= 0; --i)
    p = smooth_[i]->forward(lateral_[i]->forward(features[i]) + UpsampleTo(p, features[i]));
  return torch::cat({heat_->forward(p), regression_->forward(p)}, 1);
}

}  // namespace semroad::learned
