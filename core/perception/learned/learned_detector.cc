#include "core/perception/learned/learned_detector.h"

#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "core/perception/learned/detection_net.h"
#include "core/perception/learned/head_layout.h"
#include "core/perception/learned/training_sample.h"

namespace semroad::learned {
std::string DefaultModelPath() { return std::string(SEMROAD_SOURCE_DIR) + "/models/detector.pt"; }

Result<ModelInfo> CheckModel(const std::string& path) {
  Result<std::pair<DetectionNet, ModelInfo>> model = LoadModel(path);
  if (!model.ok()) return model.error();
  return model->second;
}

struct LearnedDetector::Network {
  DetectionNet net;
};

LearnedDetector::LearnedDetector(std::unique_ptr<Network> net,
                                 const ModelInfo& info,
                                 const DecodeOptions& decode)
    : net_(std::move(net)), info_(info), decode_(decode) {}

LearnedDetector::~LearnedDetector() = default;

Result<std::unique_ptr<LearnedDetector>> LearnedDetector::Create(const std::string& model_path,
                                                                 const DecodeOptions& decode) {
  if (std::string e = decode.Check(); !e.empty()) return Error{"decode options: " + e};
  Result<std::pair<DetectionNet, ModelInfo>> model = LoadModel(model_path);
  if (!model.ok()) return model.error();
  DetectionNet net = model->first;  // a handle: the same module
  net->UseChannelsLast();
  return std::unique_ptr<LearnedDetector>(
      new LearnedDetector(std::make_unique<Network>(Network{net}), model->second, decode));
}

HeadMaps LearnedDetector::Heads(const cv::Mat& image_bgr) {
  const cv::Mat input = NetworkInput(image_bgr);
  // One thread: the detector runs beside other work (tracking, a second localization), and one
  // thread's sums are the same on every run.
  torch::set_num_threads(1);
  c10::InferenceMode inference;
  // The image's own layout (rows of BGR pixels) is channels-last already.
  const torch::Tensor x =
      torch::from_blob(input.data, {1, input.rows, input.cols, 3}, torch::kFloat32)
          .permute({0, 3, 1, 2})
          .contiguous(torch::MemoryFormat::ChannelsLast);
  const auto [heat, regression] = net_->net->Heads(x);
  return ToHeadMaps(heat, regression).front();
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
