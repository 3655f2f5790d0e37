// The learned detector (libtorch): the shipped model on rendered frames, training on a simulated
// dataset, and the model file's errors. Built only with SEMROAD_WITH_TORCH.

#include "core/perception/learned/learned_detector.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/file_io.h"
#include "core/eval/perception_eval.h"
#include "core/perception/learned/detection_net.h"
#include "core/perception/learned/trainer.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("semroad_learned_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::unique_ptr<learned::LearnedDetector> ShippedDetector() {
  auto d = learned::LearnedDetector::Create(learned::DefaultModelPath());
  EXPECT_TRUE(d.ok()) << d.error().message;
  return d.ok() ? std::move(d.value()) : nullptr;
}

// The committed model on frames of a world it never trained on (town_loop; the training worlds'
// seeds are no scenario's), within the evaluation's 40 m.
TEST(LearnedDetectorTest, TheShippedModelDetectsOnAWorldItNeverSaw) {
  auto detector = ShippedDetector();
  ASSERT_TRUE(detector);
  const Scenario scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive("loc_summer");
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  std::vector<double> times;
  for (double t = 4.0; t < 64.0; t += 6.0) times.push_back(t);
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times);
  PerceptionEvaluator evaluator;
  for (double t : times) {
    const RenderedFrame frame = maker.Make(t, kDriveEpochNs, 0);
    const Result<FrameDetections> d = detector->Detect(frame.labels.t_ns, frame.image);
    ASSERT_TRUE(d.ok()) << d.error().message;
    evaluator.Add(frame.labels, d.value());
  }
  for (int g = 0; g < kPerceptionGroups; ++g) {
    const GroupStats& s = evaluator.overall()[g];
    std::printf("%s: precision %.3f recall %.3f within 40 m %.3f median %.3f px\n",
                PerceptionGroupName(static_cast<PerceptionGroup>(g)), s.precision(), s.recall(),
                static_cast<double>(s.found_by_distance[0] + s.found_by_distance[1] +
                                    s.found_by_distance[2] + s.found_by_distance[3]) /
                    std::max<int64_t>(1, s.asked_by_distance[0] + s.asked_by_distance[1] +
                                             s.asked_by_distance[2] + s.asked_by_distance[3]),
                s.median_error_px());
  }
  // Floors under what the shipped model measured on these frames (poles 89 % precision, 52 %
  // recall; ground signs 75 % and 33 %, of a handful; lane samples 88 % and 76 %, 0.17 px;
  // corners 85 % and 49 %; signs 14 % recall: docs/learned_detector.md), so that a model that
  // stopped working, a broken decoder or a changed head layout shows. Not the targets,
  // which this model misses.
  const auto& all = evaluator.overall();
  const auto& poles = all[static_cast<int>(PerceptionGroup::kPoles)];
  const auto& ground = all[static_cast<int>(PerceptionGroup::kGround)];
  const auto& lanes = all[static_cast<int>(PerceptionGroup::kLaneSamples)];
  const auto& corners = all[static_cast<int>(PerceptionGroup::kLaneCorners)];
  EXPECT_GT(poles.recall(), 0.35);
  EXPECT_GT(poles.precision(), 0.7);
  EXPECT_GT(ground.recall(), 0.15);
  EXPECT_GT(lanes.recall(), 0.6);
  EXPECT_GT(lanes.precision(), 0.8);
  EXPECT_LT(lanes.median_error_px(), 0.4);
  EXPECT_GT(corners.recall(), 0.35);
  EXPECT_GT(corners.precision(), 0.7);
}

// A few iterations on a simulated dataset lower the loss, and a run stopped and resumed from its
// checkpoint ends where an uninterrupted one does, to the bit.
TEST(LearnedDetectorTest, TrainingLowersTheLossAndResumesExactly) {
  const std::string dir = TempDir("train");
  const Scenario scenario = LoadScenario(testing::SourcePath("scenarios/ci_short.yaml")).value();
  const World world = GenerateWorld(scenario.world);
  SimulateOptions simulate;
  simulate.max_duration_s = 2.0;
  simulate.drives = {"map_short"};
  std::ostringstream log;
  ASSERT_TRUE(RunSimulateJob(scenario, world, dir + "/data", simulate, log).ok()) << log.str();

  learned::TrainOptions options;
  options.data = {dir + "/data"};
  options.iterations = 24;
  options.batch = 2;
  options.warmup = 2;
  options.log_every = 8;
  options.checkpoint_every = 8;
  options.threads = 1;
  options.out = dir + "/straight.pt";
  const auto straight = learned::TrainDetector(options, log);
  ASSERT_TRUE(straight.ok()) << straight.error().message;
  std::printf("loss %.3f -> %.3f\n", straight->first.total, straight->last.total);
  // The heatmaps start at a prior of 0.1 everywhere and the background is most of every map:
  // the loss falls within a few dozen steps (measured: the last 8 iterations' mean is 0.62 of the
  // first 8's).
  EXPECT_LT(straight->last.total, 0.8 * straight->first.total);

  // The same run stopped at 16 iterations (between checkpoints of the straight run's), then
  // run again: it goes on from its checkpoint.
  options.out = dir + "/resumed.pt";
  options.stop_at = 16;
  const auto stopped = learned::TrainDetector(options, log);
  ASSERT_TRUE(stopped.ok()) << stopped.error().message;
  EXPECT_FALSE(fs::exists(options.out));  // no model until the run is whole
  options.stop_at = 0;
  const auto resumed = learned::TrainDetector(options, log);
  ASSERT_TRUE(resumed.ok()) << resumed.error().message;
  EXPECT_EQ(resumed->iterations_run, 8);
  // The weights and batch-norm statistics to the bit (the files differ: a torch archive names its
  // records after the file).
  auto a = learned::LoadModel(dir + "/straight.pt");
  auto b = learned::LoadModel(options.out);
  ASSERT_TRUE(a.ok() && b.ok());
  const auto pa = a->first->named_parameters(), pb = b->first->named_parameters();
  const auto ba = a->first->named_buffers(), bb = b->first->named_buffers();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
  for (const auto& p : ba) EXPECT_TRUE(torch::equal(p.value(), bb[p.key()])) << p.key();
}

TEST(LearnedDetectorTest, AMissingOrCorruptModelIsRefusedByName) {
  const std::string dir = TempDir("corrupt");
  const auto missing = learned::LoadModel(dir + "/none.pt");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find(dir + "/none.pt: no model file"), std::string::npos)
      << missing.error().message;

  const std::string garbage = dir + "/garbage.pt";
  std::ofstream(garbage) << "not a model at all";
  const auto g = learned::LoadModel(garbage);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().message.find(garbage + ": not a readable model"), std::string::npos)
      << g.error().message;

  // The shipped model cut in half: an archive whose records end early.
  const std::string bytes = ReadFile(learned::DefaultModelPath()).value();
  const std::string truncated = dir + "/truncated.pt";
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const auto t = learned::LoadModel(truncated);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message.rfind(truncated + ": ", 0), 0u) << t.error().message;

  // A torch archive that is not a semroad model.
  const std::string other = dir + "/other.pt";
  torch::serialize::OutputArchive archive;
  archive.write("weights", torch::ones({3}));
  archive.save_to(other);
  const auto o = learned::LoadModel(other);
  ASSERT_FALSE(o.ok());
  EXPECT_NE(o.error().message.find("semroad.format"), std::string::npos) << o.error().message;
}

}  // namespace
}  // namespace semroad::sim
