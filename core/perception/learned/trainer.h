#pragma once

// Training the learned detector on datasets the simulator wrote (their frames and labels):
// `semroad train-detector`. Deterministic for a seed and thread count, resumable from the
// checkpoint it writes beside the model.

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/perception/learned/model_file.h"
#include "core/perception/learned/training_sample.h"

namespace semroad::learned {

struct TrainOptions {
  std::vector<std::string> data;  // datasets, or folders of them
  // The model file; beside it OUT.checkpoint (to resume), OUT.latest (the model at the last
  // checkpoint), OUT.loss.csv and OUT.loss.png.
  std::string out;
  int iterations = 12000;
  int batch = 8;
  double learning_rate = 2e-3;  // Adam's, after a warm-up, cosine down to a twentieth
  int warmup = 300;
  double weight_decay = 1e-5;
  uint64_t seed = 1;
  int threads = 2;
  int checkpoint_every = 250;
  int log_every = 50;
  int frame_stride = 1;  // every Nth frame of each dataset
  // > 0: stop at this iteration with a checkpoint, as an interrupted run would (a rerun without
  // it goes on from there).
  int stop_at = 0;
  DetectionNetOptions net;
  AugmentOptions augment;
  TargetOptions targets;
  std::string Check() const;
};

/// The loss of each head group (objects, keypoints, lanes, corners: focal; then the L1
/// regressions of box sizes, centre offsets, keypoints from centres, keypoint offsets, lane
/// offsets, corner offsets), and their sum.
struct LossTerms {
  static constexpr int kCount = 10;
  static const char* Name(int i);
  std::array<double, kCount> terms{};
  double total = 0.0;
};

struct TrainSummary {
  int frames = 0;
  int iterations_run = 0;  // this call (after a resume, fewer than options.iterations)
  LossTerms first, last;   // averaged over the first and last log_every iterations run
};

/// Trains from `options.data` into `options.out`; resumes from OUT.checkpoint when it exists
/// and was written with the same options. Progress (loss per head) on `progress`.
Result<TrainSummary> TrainDetector(const TrainOptions& options, std::ostream& progress);

}  // namespace semroad::learned
