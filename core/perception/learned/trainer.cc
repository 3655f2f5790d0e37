#include "core/perception/learned/trainer.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/common/file_io.h"
#include "core/io/dataset.h"
#include "core/perception/learned/detection_net.h"
#include "core/perception/learned/head_layout.h"
#include "core/plot/png.h"

namespace semroad::learned {
namespace {

// Channel ranges of the loss terms: heatmaps, then regressions.
constexpr std::array<std::pair<int, int>, 4> kHeatGroups = {std::pair{kObjectHeat, kKeypointHeat},
                                                            {kKeypointHeat, kLaneHeat},
                                                            {kLaneHeat, kCornerHeat},
                                                            {kCornerHeat, kHeatChannels}};
constexpr std::array<std::pair<int, int>, 6> kRegressionGroups = {
    std::pair{kBoxSize, kCentreOffset},     {kCentreOffset, kKeypointFromCentre},
    {kKeypointFromCentre, kKeypointOffset}, {kKeypointOffset, kLaneOffset},
    {kLaneOffset, kCornerOffset},           {kCornerOffset, kRegressionChannels}};

struct Frame {
  cv::Mat image;
  FrameLabels labels;
};

Result<std::vector<Frame>> LoadFrames(const TrainOptions& options, std::ostream& progress) {
  std::vector<Frame> frames;
  for (const std::string& dir : options.data) {
    Result<std::vector<std::string>> datasets = DatasetsUnder(dir);
    if (!datasets.ok()) return datasets.error();
    for (const std::string& d : datasets.value()) {
      Result<Dataset> dataset = ReadDataset(d);
      if (!dataset.ok()) return dataset.error();
      int kept = 0;
      for (size_t i = 0; i < dataset->frames.size(); i += options.frame_stride) {
        const CameraFrame& f = dataset->frames[i];
        const std::string label_path = d + "/mav0/cam0/labels/" + std::to_string(f.t_ns) + ".json";
        Result<std::string> text = ReadFile(label_path);
        if (!text.ok())
          return Error{label_path + ": no labels for this frame (simulate with --frames png)"};
        Result<FrameLabels> labels = ParseLabels(text.value(), label_path);
        if (!labels.ok()) return labels.error();
        const std::string image_path = d + "/mav0/cam0/data/" + f.filename;
        cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
        if (image.empty()) return Error{image_path + ": cannot read the frame"};
        if (!frames.empty() && image.size() != frames.front().image.size())
          return Error{image_path + ": expected every frame " +
                       std::to_string(frames.front().image.cols) + "x" +
                       std::to_string(frames.front().image.rows) + ", got " +
                       std::to_string(image.cols) + "x" + std::to_string(image.rows)};
        frames.push_back({image, std::move(labels.value())});
        ++kept;
      }
      progress << "train-detector: " << d << ": " << kept << " frames\n" << std::flush;
    }
  }
  if (frames.empty()) return Error{"train-detector: no frames in the --data folders"};
  return frames;
}

torch::Tensor ToTensor(const std::vector<float>& v, int channels, int height, int width) {
  return torch::from_blob(const_cast<float*>(v.data()), {channels, height, width}, torch::kFloat32)
      .clone();
}

// The batch of iterations `iteration`: epoch-wise shuffled frames, each augmented from its own
// seed, so that any iteration's batch is the same however training got there (a resume).
struct Batch {
  torch::Tensor input, heat, regression, weight;
};
Batch MakeBatch(const std::vector<Frame>& frames,
                const TrainOptions& options,
                int iteration,
                std::vector<int>* order,
                int* order_epoch) {
  std::vector<torch::Tensor> inputs, heats, regressions, weights;
  const int n = static_cast<int>(frames.size());
  for (int j = 0; j < options.batch; ++j) {
    const int64_t k = static_cast<int64_t>(iteration) * options.batch + j;
    const int epoch = static_cast<int>(k / n);
    if (epoch != *order_epoch) {
      order->resize(n);
      std::iota(order->begin(), order->end(), 0);
      Random shuffle(MixSeed(options.seed, 0x5eed0000ull + epoch));
      for (int i = n - 1; i > 0; --i) std::swap((*order)[i], (*order)[shuffle.UniformInt(0, i)]);
      *order_epoch = epoch;
    }
    const Frame& f = frames[(*order)[k % n]];
    Random random(MixSeed(options.seed, static_cast<uint64_t>(k)));
    const TrainingSample s =
        MakeTrainingSample(f.image, f.labels, options.augment, options.targets, random);
    inputs.push_back(
        torch::from_blob(s.input.data, {s.input.rows, s.input.cols, 3}, torch::kFloat32)
            .permute({2, 0, 1})
            .clone());
    const HeadMaps& t = s.targets;
    heats.push_back(ToTensor(t.heat, kHeatChannels, t.height, t.width));
    regressions.push_back(ToTensor(t.regression, kRegressionChannels, t.height, t.width));
    weights.push_back(ToTensor(t.regression_weight, kRegressionChannels, t.height, t.width));
  }
  return {torch::stack(inputs), torch::stack(heats), torch::stack(regressions),
          torch::stack(weights)};
}

double LearningRate(const TrainOptions& o, int iteration) {
  if (iteration < o.warmup) return o.learning_rate * (iteration + 1) / o.warmup;
  const double t = static_cast<double>(iteration - o.warmup) / std::max(1, o.iterations - o.warmup);
  return o.learning_rate * (0.05 + 0.95 * 0.5 * (1.0 + std::cos(M_PI * std::min(1.0, t))));
}

// What a checkpoint must agree on to be resumed.
torch::Tensor RunKey(const TrainOptions& o, int frames) {
  return torch::tensor({int64_t{o.iterations}, int64_t{o.batch}, static_cast<int64_t>(o.seed),
                        int64_t{frames}, int64_t{o.net.stem}, int64_t{o.net.decoder},
                        static_cast<int64_t>(o.learning_rate * 1e9), int64_t{o.frame_stride}});
}

Status SaveCheckpoint(DetectionNet& net,
                      torch::optim::Adam& optimizer,
                      const TrainOptions& o,
                      int frames,
                      int iteration,
                      const std::string& path) {
  const std::string tmp = path + ".tmp";
  try {
    torch::serialize::OutputArchive archive, model, adam;
    net->save(model);
    optimizer.save(adam);
    archive.write("model", model);
    archive.write("optimizer", adam);
    archive.write("run", RunKey(o, frames));
    archive.write("iteration", torch::tensor({int64_t{iteration}}));
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    return Error{tmp + ": cannot write the checkpoint: " + e.what_without_backtrace()};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{path + ": cannot rename the checkpoint: " + ec.message()};
  return OkStatus();
}

// The iteration to go on from: the checkpoint's, or 0 without one (or with one of another run).
Result<int> LoadCheckpoint(DetectionNet& net,
                           torch::optim::Adam& optimizer,
                           const TrainOptions& o,
                           int frames,
                           const std::string& path,
                           std::ostream& progress) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return 0;
  try {
    torch::serialize::InputArchive archive, model, adam;
    archive.load_from(path);
    torch::Tensor run, iteration;
    archive.read("run", run);
    if (!torch::equal(run, RunKey(o, frames))) {
      progress << "train-detector: " << path
               << " is of another run (options or data); starting over\n";
      return 0;
    }
    archive.read("iteration", iteration);
    archive.read("model", model);
    archive.read("optimizer", adam);
    net->load(model);
    optimizer.load(adam);
    progress << "train-detector: resuming from " << path << " at iteration "
             << iteration.item<int64_t>() << "\n";
    return static_cast<int>(iteration.item<int64_t>());
  } catch (const c10::Error& e) {
    return Error{path + ": not a readable checkpoint (delete it to start over): " +
                 e.what_without_backtrace()};
  }
}

// The loss curves of OUT.loss.csv on a log scale.
cv::Mat DrawLossCurves(const std::vector<std::pair<int, LossTerms>>& rows, int iterations) {
  const int w = 900, h = 500, left = 70, right = 200, top = 30, bottom = 50;
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  if (rows.empty()) return image;
  double lo = 1e9, hi = -1e9;
  for (const auto& [it, t] : rows) {
    for (double v : t.terms)
      if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
    hi = std::max(hi, t.total);
  }
  lo = std::pow(10.0, std::floor(std::log10(lo))), hi = std::pow(10.0, std::ceil(std::log10(hi)));
  const auto X = [&](double it) {
    return left + (w - left - right) * it / std::max(1, iterations);
  };
  const auto Y = [&](double v) {
    return top + (h - top - bottom) * (std::log10(hi) - std::log10(std::max(v, lo))) /
                     (std::log10(hi) - std::log10(lo));
  };
  for (double d = lo; d <= hi * 1.001; d *= 10) {
    cv::line(image, {left, static_cast<int>(Y(d))}, {w - right, static_cast<int>(Y(d))},
             {220, 220, 220});
    char label[32];
    std::snprintf(label, sizeof(label), "%g", d);
    cv::putText(image, label, {5, static_cast<int>(Y(d)) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0});
  }
  cv::putText(image, "iteration", {w / 2 - 60, h - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  char end[32];
  std::snprintf(end, sizeof(end), "%d", iterations);
  cv::putText(image, end, {w - right - 40, h - bottom + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              {0, 0, 0});
  const cv::Scalar colours[] = {{200, 0, 0},   {0, 140, 0},    {0, 0, 220},  {0, 150, 220},
                                {150, 0, 150}, {120, 120, 0},  {0, 90, 160}, {90, 90, 90},
                                {220, 120, 0}, {60, 180, 120}, {0, 0, 0}};
  for (int term = 0; term <= LossTerms::kCount; ++term) {
    std::vector<cv::Point> line;
    for (const auto& [it, t] : rows)
      line.emplace_back(static_cast<int>(X(it)),
                        static_cast<int>(Y(term == LossTerms::kCount ? t.total : t.terms[term])));
    const int thickness = term == LossTerms::kCount ? 2 : 1;
    cv::polylines(image, line, false, colours[term], thickness, cv::LINE_AA);
    const int y = top + 16 * term;
    cv::line(image, {w - right + 10, y}, {w - right + 30, y}, colours[term], thickness);
    cv::putText(image, term == LossTerms::kCount ? "total" : LossTerms::Name(term),
                {w - right + 35, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0});
  }
  return image;
}

ModelInfo ModelInfoOf(const TrainOptions& options, const std::vector<Frame>& frames) {
  ModelInfo info;
  info.net = options.net;
  info.frame_width = frames.front().image.cols;
  info.frame_height = frames.front().image.rows;
  return info;
}

std::string CsvLine(int iteration, const LossTerms& t) {
  std::ostringstream s;
  s << iteration;
  for (double v : t.terms) s << "," << v;
  s << "," << t.total << "\n";
  return s.str();
}

// The loss of the network's output for a batch of targets, with its terms.
torch::Tensor DetectionLoss(const torch::Tensor& output,
                            const torch::Tensor& heat_target,
                            const torch::Tensor& regression_target,
                            const torch::Tensor& regression_weight,
                            LossTerms* terms) {
  // CenterNet's penalty-reduced focal loss on the heatmaps, per group over its peaks (at least
  // one a frame: a batch without a group's peaks would weigh its background alone).
  const torch::Tensor logits = output.slice(1, 0, kHeatChannels);
  const torch::Tensor p = torch::sigmoid(logits);
  const torch::Tensor positive = heat_target.ge(0.999).to(torch::kFloat32);
  const torch::Tensor positive_loss = torch::log_sigmoid(logits) * torch::pow(1 - p, 2) * positive;
  const torch::Tensor negative_loss = torch::log_sigmoid(-logits) * torch::pow(p, 2) *
                                      torch::pow(1 - heat_target, 4) * (1 - positive);
  torch::Tensor total = torch::zeros({}, output.options());
  int term = 0;
  for (const auto& [a, b] : kHeatGroups) {
    const torch::Tensor n =
        positive.slice(1, a, b).sum().clamp_min(static_cast<double>(output.size(0)));
    const torch::Tensor l =
        -(positive_loss.slice(1, a, b).sum() + negative_loss.slice(1, a, b).sum()) / n;
    if (terms) terms->terms[term] = l.item<double>();
    total = total + l;
    ++term;
  }
  const torch::Tensor regression = output.slice(1, kHeatChannels);
  const torch::Tensor l1 = torch::abs(regression - regression_target) * regression_weight;
  for (const auto& [a, b] : kRegressionGroups) {
    const torch::Tensor l =
        l1.slice(1, a, b).sum() / regression_weight.slice(1, a, b).sum().clamp_min(1.0);
    if (terms) terms->terms[term] = l.item<double>();
    total = total + l;
    ++term;
  }
  if (terms) terms->total = total.item<double>();
  return total;
}

}  // namespace

const char* LossTerms::Name(int i) {
  static const char* kNames[kCount] = {"objects",
                                       "keypoints",
                                       "lanes",
                                       "corners",
                                       "box_size",
                                       "centre_offset",
                                       "keypoint_from_centre",
                                       "keypoint_offset",
                                       "lane_offset",
                                       "corner_offset"};
  return kNames[i];
}

std::string TrainOptions::Check() const {
  if (data.empty()) return "--data: expected at least one dataset folder";
  if (out.empty()) return "--out: expected the model file to write";
  if (iterations < 1 || batch < 1 || threads < 1 || checkpoint_every < 1 || log_every < 1 ||
      frame_stride < 1 || warmup < 0)
    return "iterations, batch, threads, intervals and frame stride: expected >= 1";
  if (!(learning_rate > 0.0 && learning_rate < 1.0)) return "learning rate: expected in (0, 1)";
  return augment.Check();
}

Result<TrainSummary> TrainDetector(const TrainOptions& options, std::ostream& progress) {
  if (std::string e = options.Check(); !e.empty()) return Error{"train-detector: " + e};
  Result<std::vector<Frame>> loaded = LoadFrames(options, progress);
  if (!loaded.ok()) return loaded.error();
  const std::vector<Frame>& frames = loaded.value();
  const int n = static_cast<int>(frames.size());

  torch::set_num_threads(options.threads);
  torch::manual_seed(options.seed);
  DetectionNet net(options.net);
  torch::optim::Adam optimizer(
      net->parameters(),
      torch::optim::AdamOptions(options.learning_rate).weight_decay(options.weight_decay));
  const std::string checkpoint = options.out + ".checkpoint";
  Result<int> start = LoadCheckpoint(net, optimizer, options, n, checkpoint, progress);
  if (!start.ok()) return start.error();

  // The loss log, kept up to the iteration training goes on from.
  const std::string csv_path = options.out + ".loss.csv";
  std::vector<std::pair<int, LossTerms>> rows;
  {
    std::ifstream in(csv_path);
    std::string line;
    while (start.value() > 0 && std::getline(in, line)) {
      if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) continue;
      std::istringstream s(line);
      std::pair<int, LossTerms> row;
      char comma;
      s >> row.first;
      for (double& v : row.second.terms) s >> comma >> v;
      s >> comma >> row.second.total;
      if (s && row.first <= start.value()) rows.push_back(row);
    }
  }

  TrainSummary summary;
  summary.frames = n;
  progress << "train-detector: " << n << " frames, iterations " << start.value() << " to "
           << options.iterations << ", batch " << options.batch << ", " << options.threads
           << " threads\n"
           << std::flush;
  std::vector<int> order;
  int order_epoch = -1;
  LossTerms window;
  int in_window = 0;
  auto window_start = std::chrono::steady_clock::now();
  net->train();
  const int end =
      options.stop_at > 0 ? std::min(options.stop_at, options.iterations) : options.iterations;
  for (int it = start.value(); it < end; ++it) {
    const double lr = LearningRate(options, it);
    for (auto& group : optimizer.param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    const Batch batch = MakeBatch(frames, options, it, &order, &order_epoch);
    LossTerms terms;
    const torch::Tensor loss = DetectionLoss(net->forward(batch.input), batch.heat,
                                             batch.regression, batch.weight, &terms);
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    for (int t = 0; t < LossTerms::kCount; ++t) window.terms[t] += terms.terms[t];
    window.total += terms.total;
    ++in_window;
    ++summary.iterations_run;
    const bool last = it + 1 == end;
    if (in_window == options.log_every || last) {
      for (double& v : window.terms) v /= in_window;
      window.total /= in_window;
      if (summary.iterations_run <= options.log_every) summary.first = window;
      summary.last = window;
      rows.emplace_back(it + 1, window);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - window_start).count();
      char line[512];
      std::snprintf(
          line, sizeof(line),
          "iteration %d/%d  loss %.4f  (objects %.3f keypoints %.3f lanes %.3f "
          "corners %.3f; size %.3f offsets %.3f %.3f %.3f %.3f %.3f)  lr %.2e  %.2f s/it\n",
          it + 1, options.iterations, window.total, window.terms[0], window.terms[1],
          window.terms[2], window.terms[3], window.terms[4], window.terms[5], window.terms[6],
          window.terms[7], window.terms[8], window.terms[9], lr, seconds / in_window);
      progress << line << std::flush;
      window = LossTerms{};
      in_window = 0;
      window_start = std::chrono::steady_clock::now();
    }
    if ((it + 1) % options.checkpoint_every == 0 || last) {
      if (Status s = SaveCheckpoint(net, optimizer, options, n, it + 1, checkpoint); !s.ok())
        return s.error();
      // The model as it stands, to evaluate while training goes on.
      net->eval();
      Status latest = SaveModel(net, ModelInfoOf(options, frames), options.out + ".latest");
      net->train();
      if (!latest.ok()) return latest.error();
      std::string csv = "iteration";
      for (int t = 0; t < LossTerms::kCount; ++t) csv += std::string(",") + LossTerms::Name(t);
      csv += ",total\n";
      for (const auto& [i, t] : rows) csv += CsvLine(i, t);
      if (Status s = WriteFileAtomic(csv_path, csv); !s.ok()) return s.error();
    }
  }
  if (end < options.iterations) return summary;  // stopped: the checkpoint goes on
  net->eval();
  if (Status s = SaveModel(net, ModelInfoOf(options, frames), options.out); !s.ok())
    return s.error();
  if (Status s = WritePng(DrawLossCurves(rows, options.iterations), options.out + ".loss.png");
      !s.ok())
    return s.error();
  return summary;
}

}  // namespace semroad::learned
