#include "core/perception/learned/learned_detector.h"

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "core/perception/learned/head_layout.h"
#include "core/perception/learned/training_sample.h"

namespace semroad::learned {
namespace {

constexpr int64_t kModelFormat = 1;

}  // namespace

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
                                 int64_t{kOutputChannels}}));
    archive.write("semroad.frame", torch::tensor({int64_t{info.frame_width}, int64_t{info.frame_height}}));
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
    if (!archive.try_read("semroad.format", format) || format.numel() != 1 ||
        format.item<int64_t>() != kModelFormat)
      return Error{path + ": semroad.format: expected a semroad detector model of format " +
                   std::to_string(kModelFormat)};
    if (!archive.try_read("semroad.architecture", arch) || arch.numel() != 7 ||
        !archive.try_read("semroad.frame", frame) || frame.numel() != 2)
      return Error{path + ": semroad.architecture or semroad.frame: missing or malformed"};
    const auto a = arch.to(torch::kInt64);
    ModelInfo info;
    info.net.stem = a[0].item<int>();
    for (int i = 0; i < 4; ++i) info.net.stages[i] = a[1 + i].item<int>();
    info.net.decoder = a[5].item<int>();
    if (a[6].item<int64_t>() != kOutputChannels)
      return Error{path + ": semroad.architecture: the model has " +
                   std::to_string(a[6].item<int64_t>()) + " output channels, this build's heads " +
                   std::to_string(kOutputChannels) + " (retrain it)"};
    for (int c : {info.net.stem, info.net.stages[0], info.net.stages[1], info.net.stages[2],
                  info.net.stages[3], info.net.decoder})
      if (c < 1 || c > 1024)
        return Error{path + ": semroad.architecture: expected 1 to 1024 channels, got " + std::to_string(c)};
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

std::string DefaultModelPath() { return std::string(SEMROAD_SOURCE_DIR) + "/models/detector.pt"; }

std::vector<HeadMaps> ToHeadMaps(const torch::Tensor& output) {
  const torch::Tensor heat = torch::sigmoid(output.slice(1, 0, kHeatChannels)).contiguous();
  const torch::Tensor regression = output.slice(1, kHeatChannels).contiguous();
  std::vector<HeadMaps> maps;
  for (int64_t n = 0; n < output.size(0); ++n) {
    HeadMaps m;
    m.height = static_cast<int>(output.size(2));
    m.width = static_cast<int>(output.size(3));
    const float* h = heat[n].data_ptr<float>();
    const float* r = regression[n].data_ptr<float>();
    m.heat.assign(h, h + heat[n].numel());
    m.regression.assign(r, r + regression[n].numel());
    maps.push_back(std::move(m));
  }
  return maps;
}

LearnedDetector::LearnedDetector(DetectionNet net, const ModelInfo& info, const DecodeOptions& decode)
    : net_(std::move(net)), info_(info), decode_(decode) {}

Result<std::unique_ptr<LearnedDetector>> LearnedDetector::Create(const std::string& model_path,
                                                                 const DecodeOptions& decode) {
  if (std::string e = decode.Check(); !e.empty()) return Error{"decode options: " + e};
  Result<std::pair<DetectionNet, ModelInfo>> model = LoadModel(model_path);
  if (!model.ok()) return model.error();
  return std::unique_ptr<LearnedDetector>(
      new LearnedDetector(model->first, model->second, decode));
}

HeadMaps LearnedDetector::Heads(const cv::Mat& image_bgr) {
  const cv::Mat input = NetworkInput(image_bgr);
  // One thread: the detector runs beside other work (tracking, a second localization), and one
  // thread's sums are the same on every run.
  torch::set_num_threads(1);
  c10::InferenceMode inference;
  const torch::Tensor x =
      torch::from_blob(input.data, {1, input.rows, input.cols, 3}, torch::kFloat32)
          .permute({0, 3, 1, 2})
          .contiguous();
  return ToHeadMaps(net_->forward(x)).front();
}

Result<FrameDetections> LearnedDetector::Detect(int64_t t_ns, const cv::Mat& image_bgr) {
  if (image_bgr.type() != CV_8UC3 || image_bgr.empty())
    return Error{"frame " + std::to_string(t_ns) + ": expected an 8-bit colour image"};
  const double scale = static_cast<double>(info_.frame_width) / image_bgr.cols;
  cv::Mat frame = image_bgr;
  if (image_bgr.cols != info_.frame_width)
    cv::resize(image_bgr, frame, cv::Size(), scale, scale, cv::INTER_AREA);
  FrameDetections out = DecodeHeads(Heads(frame), frame.cols, frame.rows, decode_);
  out.t_ns = t_ns;
  if (scale != 1.0) {
    // Back to the frame's pixels: p = (p' + 0.5) / scale - 0.5 for pixel centres.
    const auto back = [&](Eigen::Vector2d& p) { p = (p.array() + 0.5) / scale - 0.5; };
    for (ObjectDetection& o : out.objects) {
      for (double& b : o.box) b = (b + 0.5) / scale - 0.5;
      for (KeypointDetection& k : o.keypoints) back(k.pixel);
    }
    for (LaneDetection& l : out.lanes)
      for (Eigen::Vector2d& s : l.samples) back(s);
    for (LaneCornerPair& c : out.corner_pairs)
      for (KeypointDetection& k : c.corners) back(k.pixel);
  }
  return out;
}

}  // namespace semroad::learned
