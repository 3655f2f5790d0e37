#include "core/perception/learned/detection_net.h"

#include <filesystem>

#include "core/perception/learned/head_layout.h"

namespace semroad::learned {
namespace {

namespace nn = torch::nn;

Stack ConvBnRelu(int in, int out, int stride) {
  return Stack(nn::Conv2d(nn::Conv2dOptions(in, out, 3).stride(stride).padding(1).bias(false)),
               nn::BatchNorm2d(out), nn::ReLU(nn::ReLUOptions().inplace(true)));
}

// A depthwise 3x3 then a pointwise 1x1 convolution: most of a 3x3's reach for a ninth of its cost.
Stack Separable(int channels, int dilation = 1) {
  return Stack(nn::Conv2d(nn::Conv2dOptions(channels, channels, 3)
                              .padding(dilation)
                              .dilation(dilation)
                              .groups(channels)
                              .bias(false)),
               nn::BatchNorm2d(channels), nn::ReLU(nn::ReLUOptions().inplace(true)),
               nn::Conv2d(nn::Conv2dOptions(channels, channels, 1).bias(false)),
               nn::BatchNorm2d(channels), nn::ReLU(nn::ReLUOptions().inplace(true)));
}

Stack Head(int channels, int outputs, double bias) {
  Stack head(Separable(channels), nn::Conv2d(nn::Conv2dOptions(channels, outputs, 1)));
  auto last = head->ptr(1)->as<nn::Conv2d>();
  torch::NoGradGuard no_grad;
  last->bias.fill_(bias);
  return head;
}

torch::Tensor UpsampleTo(const torch::Tensor& x, const torch::Tensor& like) {
  return nn::functional::interpolate(x, nn::functional::InterpolateFuncOptions()
                                            .size(std::vector<int64_t>{like.size(2), like.size(3)})
                                            .mode(torch::kNearest));
}

}  // namespace

DetectionNetImpl::DetectionNetImpl(const DetectionNetOptions& options) : options_(options) {
  stem_ = register_module("stem", ConvBnRelu(3, options.stem, 2));
  int in = options.stem;
  for (int i = 0; i < 4; ++i) {
    const int out = options.stages[i];
    Stack stage(ConvBnRelu(in, out, 2), Separable(out));
    // The coarsest stage looks wider with dilated blocks (2, 4, ...): a near lamp post is 400 px
    // tall, and the box of a centre is only known from both its ends.
    if (i == 3)
      for (int d = 0; d < options.context_blocks; ++d) stage->push_back(Separable(out, 2 << d));
    stages_[i] = register_module("stage" + std::to_string(i), stage);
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
  auto [heat, regression] = Heads(std::move(x));
  return torch::cat({heat, regression}, 1);
}

std::pair<torch::Tensor, torch::Tensor> DetectionNetImpl::Heads(torch::Tensor x) {
  std::array<torch::Tensor, 4> features;
  x = stem_->forward(x);
  for (int i = 0; i < 4; ++i) x = features[i] = stages_[i]->forward(x);
  torch::Tensor p = lateral_[3]->forward(features[3]);
  for (int i = 2; i >= 0; --i)
    p = smooth_[i]->forward(lateral_[i]->forward(features[i]) + UpsampleTo(p, features[i]));
  return {heat_->forward(p), regression_->forward(p)};
}

void DetectionNetImpl::UseChannelsLast() {
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : parameters())
    if (p.dim() == 4) p.set_data(p.contiguous(torch::MemoryFormat::ChannelsLast));
}

// The model file's layout: bump when what it holds changes.
constexpr int64_t kModelFormat = 2;

Status SaveModel(DetectionNet& net, const ModelInfo& info, const std::string& path) {
  const std::string tmp = path + ".tmp";
  try {
    torch::serialize::OutputArchive archive;
    net->save(archive);
    const DetectionNetOptions& o = info.net;
    archive.write("semroad.format", torch::tensor({kModelFormat}));
    archive.write("semroad.architecture",
                  torch::tensor({int64_t{o.stem}, int64_t{o.stages[0]}, int64_t{o.stages[1]},
                                 int64_t{o.stages[2]}, int64_t{o.stages[3]}, int64_t{o.decoder},
                                 int64_t{o.context_blocks}, int64_t{kOutputChannels}}));
    archive.write("semroad.frame",
                  torch::tensor({int64_t{info.frame_width}, int64_t{info.frame_height}}));
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    return Error{tmp + ": cannot write the model: " + e.what_without_backtrace()};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{path + ": cannot rename " + tmp + " to it: " + ec.message()};
  return OkStatus();
}

Result<std::pair<DetectionNet, ModelInfo>> LoadModel(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Error{path + ": no model file (train one with semroad train-detector)"};
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    torch::Tensor format, arch, frame;
    if (!archive.try_read("semroad.format", format) || format.numel() != 1)
      return Error{path + ": semroad.format: expected a semroad detector model of format " +
                   std::to_string(kModelFormat)};
    if (format.item<int64_t>() != kModelFormat)
      return Error{path + ": semroad.format: the model is of format " +
                   std::to_string(format.item<int64_t>()) + ", this build reads " +
                   std::to_string(kModelFormat) + " (retrain it)"};
    if (!archive.try_read("semroad.architecture", arch) || arch.numel() != 8 ||
        !archive.try_read("semroad.frame", frame) || frame.numel() != 2)
      return Error{path + ": semroad.architecture or semroad.frame: missing or malformed"};
    const auto a = arch.to(torch::kInt64);
    ModelInfo info;
    info.net.stem = a[0].item<int>();
    for (int i = 0; i < 4; ++i) info.net.stages[i] = a[1 + i].item<int>();
    info.net.decoder = a[5].item<int>();
    info.net.context_blocks = a[6].item<int>();
    if (info.net.context_blocks < 0 || info.net.context_blocks > 4)
      return Error{path + ": semroad.architecture: expected 0 to 4 context blocks, got " +
                   std::to_string(info.net.context_blocks)};
    if (a[7].item<int64_t>() != kOutputChannels)
      return Error{path + ": semroad.architecture: the model has " +
                   std::to_string(a[7].item<int64_t>()) + " output channels, this build's heads " +
                   std::to_string(kOutputChannels) + " (retrain it)"};
    for (int c : {info.net.stem, info.net.stages[0], info.net.stages[1], info.net.stages[2],
                  info.net.stages[3], info.net.decoder})
      if (c < 1 || c > 1024)
        return Error{path + ": semroad.architecture: expected 1 to 1024 channels, got " +
                     std::to_string(c)};
    info.frame_width = frame[0].item<int>();
    info.frame_height = frame[1].item<int>();
    if (info.frame_width < kInputMultiple || info.frame_height < kInputMultiple ||
        info.frame_width > 8192 || info.frame_height > 8192)
      return Error{path + ": semroad.frame: expected 32 to 8192 pixels a side"};
    DetectionNet net(info.net);
    net->load(archive);
    net->eval();
    return std::make_pair(net, info);
  } catch (const c10::Error& e) {
    return Error{path + ": not a readable model: " + e.what_without_backtrace()};
  }
}

std::vector<HeadMaps> ToHeadMaps(const torch::Tensor& heat_logits,
                                 const torch::Tensor& regressions) {
  const torch::Tensor heat = torch::sigmoid(heat_logits).contiguous();
  const torch::Tensor regression = regressions.contiguous();
  std::vector<HeadMaps> maps;
  for (int64_t n = 0; n < heat.size(0); ++n) {
    HeadMaps m;
    m.height = static_cast<int>(heat.size(2));
    m.width = static_cast<int>(heat.size(3));
    const float* h = heat[n].data_ptr<float>();
    const float* r = regression[n].data_ptr<float>();
    m.heat.assign(h, h + heat[n].numel());
    m.regression.assign(r, r + regression[n].numel());
    maps.push_back(std::move(m));
  }
  return maps;
}

}  // namespace semroad::learned
