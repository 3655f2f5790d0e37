// The semroad command line: each subcommand parses its options, calls the library, reports.

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "core/common/file_io.h"
#include "core/eval/bounds.h"
#include "core/eval/localization_eval.h"
#include "core/eval/perception_eval.h"
#include "core/eval/run_report.h"
#include "core/io/dataset.h"
#include "core/map/map_codec.h"
#include "core/map/map_gltf.h"
#include "core/map/map_view.h"
#include "core/mapping/mapping_pipeline.h"
#include "core/mapping/plane_eval.h"
#include "core/mapping/reidentification_eval.h"
#include "core/perception/image_detector.h"
#ifdef SEMROAD_WITH_TORCH
#include "core/perception/learned/learned_detector.h"
#include "core/perception/learned/trainer.h"
#endif
#include "core/perception/point_features.h"
#include "core/pointmap/point_map_builder.h"
#include "sim/assets/scene_assets.h"
#include "sim/oracle/oracle_detector.h"
#include "sim/scenario/render_job.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"

namespace {

constexpr const char* kUsage =
    R"(semroad: road mapping and localization with sparse semantic features

usage:
  semroad world SCENARIO.yaml --out DIR   generate the world: DIR/world.glb, DIR/ground_truth/,
                                          DIR/topview.png
  semroad simulate SCENARIO.yaml --out DIR [--drives A,B] [--max-seconds S] [--frames png|none]
                                          simulate every drive's sensors: DIR/<drive>/ in the
                                          EuRoC layout (IMU, GNSS, rendered camera frames with
                                          labels, ground truth)
  semroad render SCENARIO.yaml --drive NAME --time T --out FRAME.png [--contact-sheet yes]
                                          render one frame at T s into a drive, with its labels
                                          (FRAME_labels.png, FRAME.json); the contact sheet shows
                                          the place under every appearance preset
  semroad run SCENARIO.yaml --out DIR [--point-maps K,...|none] [--keep-frames yes|no]
              [--expect BOUNDS.yaml] [--threads N]
                                          the main job: the world (DIR/world), every drive's
                                          dataset (DIR/datasets), the map of the mapping drive
                                          (DIR/map.smap, DIR/mapping/), the conventional point
                                          maps of it (DIR/pointmaps/), every localization drive
                                          localized on each (DIR/localization/<drive>/,
                                          DIR/baseline/<map>/<drive>/), and DIR/report.md (with
                                          Table II), DIR/results.json; a rerun reuses the world
                                          and datasets of the same scenario; --expect exits 1
                                          when a figure of results.json is out of its bound
                                          (DIR/junit.xml: a test case per bound); N localizations
                                          at a time (2)
  semroad eval-perception DATASET_DIR [--detector image|learned|oracle|oracle-exact]
                          [--model MODEL.pt] --out DIR
                                          perception quality against the labels (the paper's
                                          Table I, per appearance preset, error histograms,
                                          results.json); DATASET_DIR is a dataset or a folder of
                                          them
  semroad map DATASET_DIR --out MAP.smap [--report DIR]
              [--detector image|learned|oracle|oracle-exact] [--model MODEL.pt]
              [--truth WORLD_DIR/ground_truth] [--threads N]
              [--ground-init extrinsics|observations]
              [--float-fixes correlated|independent|ignore]
                                          offline semantic mapping of a dataset (tracking, the
                                          GNSS-inertial trajectory, landmarks and lane splines
                                          adjusted in one batch, re-identification) into a map
                                          file; the report: DIR/trajectory.tum, landmarks.csv,
                                          report.json, summary.md; with --truth, the map's
                                          landmark and lane errors against the world; N threads
                                          (default 2) give the same map; the ground planes start
                                          from the extrinsics (default) or, as in the paper, from
                                          the ground signs and road corners each keyframe sees;
                                          RTK float fixes are weighed as one wandering error per
                                          episode (default), each alone, or left out
  semroad point-map DATASET_DIR --trajectory TUM --out DIR
                    [--keep 10,25,50,100,200,all,all:binary] [--threads N]
                                          the conventional baseline: GFTT corners with BRISK
                                          descriptors (projected to 10 floats, or with K:binary
                                          their 512 bits) tracked over the keyframes of a
                                          mapping trajectory (a map report's trajectory.tum),
                                          triangulated, and sparsified by set cover to K points
                                          a keyframe: DIR/points_k<K>.pmap, points_all.pmap,
                                          points_all_binary.pmap, summary.md, report.json
  semroad localize DATASET_DIR --map MAP.smap --out DIR
                   [--detector image|learned|oracle|oracle-exact] [--model MODEL.pt]
                   [--restart-at S] [--truth WORLD_DIR/ground_truth]
                                          online localization of a drive on a map (Sec. II-I),
                                          semantic (.smap) or conventional (.pmap, with its
                                          point features as the detector):
                                          DIR/trajectory.tum (the IMU pose per frame, world ENU),
                                          states.csv, stats.json, summary.md; with ground truth in
                                          the dataset, the absolute error per state, timeline.png
                                          and errors.png; with the world's, the share of map point
                                          associations of the right landmark per state;
                                          --restart-at forgets every state S s in
  semroad train-detector --data DIR[,DIR...] --out MODEL.pt [--iterations N] [--batch N]
                         [--seed N] [--threads N] [--frame-stride N] [--learning-rate X]
                                          train the learned detector on simulated datasets
                                          (their frames and labels; models/training/README.md);
                                          MODEL.pt.checkpoint resumes an interrupted run,
                                          MODEL.pt.latest is the model at the last checkpoint,
                                          MODEL.pt.loss.csv and .loss.png the loss per head; the
                                          learned detector (--detector learned) uses --model or
                                          models/detector.pt
  semroad view MAP.smap --out DIR         the map for people: DIR/topview.png (observers, lane
                                          splines, landmarks coloured by class)
  semroad dataset-info DIR                read a dataset (the folder holding mav0/) and summarize it
  semroad scenes --out DIR                write the textures and the object catalog (scenes/)
  semroad help                            this text
)";

// Positional arguments and --key value options of a subcommand.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
};

std::optional<Args> ParseArgs(int argc,
                              char** argv,
                              int first,
                              const std::vector<std::string>& known) {
  Args args;
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) == 0) {
      const std::string key = a.substr(2);
      bool is_known = false;
      for (const auto& k : known) is_known |= (k == key);
      if (!is_known) {
        std::cerr << "semroad: unknown option '" << a << "'\n";
        return std::nullopt;
      }
      if (i + 1 >= argc) {
        std::cerr << "semroad: option '" << a << "' needs a value\n";
        return std::nullopt;
      }
      args.options[key] = argv[++i];
    } else {
      args.positional.push_back(a);
    }
  }
  return args;
}

// SCENARIO.yaml --out DIR: the scenario and the output folder, or a message and exit code 2/1.
struct ScenarioArgs {
  semroad::sim::Scenario scenario;
  std::string path;  // the scenario file
  std::string out;
  std::map<std::string, std::string> options;
};
std::optional<ScenarioArgs> ReadScenarioArgs(int argc,
                                             char** argv,
                                             const std::vector<std::string>& known,
                                             const char* usage,
                                             int* exit_code) {
  std::vector<std::string> keys = known;
  keys.push_back("out");
  const auto args = ParseArgs(argc, argv, 2, keys);
  if (!args || args->positional.size() != 1 || !args->options.count("out")) {
    std::cerr << "usage: semroad " << argv[1] << " SCENARIO.yaml --out " << usage << "\n";
    *exit_code = 2;
    return std::nullopt;
  }
  auto scenario = semroad::sim::LoadScenario(args->positional[0]);
  if (!scenario.ok()) {
    std::cerr << "semroad: " << scenario.error().message << "\n";
    *exit_code = 1;
    return std::nullopt;
  }
  return ScenarioArgs{std::move(scenario).value(), args->positional[0], args->options.at("out"),
                      args->options};
}

int WorldJob(const semroad::sim::Scenario& scenario,
             const semroad::sim::World& world,
             const std::string& out) {
  const auto summary = semroad::sim::RunWorldJob(scenario, world, out, std::cerr);
  if (!summary.ok()) {
    std::cerr << "semroad: " << summary.error().message << "\n";
    return 1;
  }
  const auto& s = summary.value();
  std::printf("scenario %s: %.0f m of road, %d junctions, %d painted lines, %d entities\n",
              scenario.name.c_str(), s.road_length_m, s.junctions, s.lanes, s.entities);
  std::printf("%d drives: %.0f m in %.0f s\n", s.drives, s.drive_length_m, s.drive_duration_s);
  std::printf("wrote %s/world.glb, %s/ground_truth/, %s/topview.png\n", out.c_str(), out.c_str(),
              out.c_str());
  return 0;
}

// --key value as a number, or a message.
std::optional<double> NumberOption(const std::map<std::string, std::string>& options,
                                   const std::string& key,
                                   double fallback) {
  const auto it = options.find(key);
  if (it == options.end()) return fallback;
  try {
    size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used == it->second.size()) return v;
  } catch (const std::exception&) {
  }
  std::cerr << "semroad: --" << key << ": expected a number, got '" << it->second << "'\n";
  return std::nullopt;
}

std::optional<semroad::sim::SimulateOptions> ReadSimulateOptions(
    const std::map<std::string, std::string>& options) {
  semroad::sim::SimulateOptions o;
  const auto seconds = NumberOption(options, "max-seconds", 0.0);
  if (!seconds || *seconds < 0.0) {
    if (seconds) std::cerr << "semroad: --max-seconds: expected a positive number\n";
    return std::nullopt;
  }
  o.max_duration_s = *seconds;
  if (options.count("frames")) {
    const std::string f = options.at("frames");
    if (f != "png" && f != "none") {
      std::cerr << "semroad: --frames: expected png or none, got '" << f << "'\n";
      return std::nullopt;
    }
    o.render_frames = f == "png";
  }
  if (options.count("drives")) {
    std::string list = options.at("drives");
    for (size_t start = 0; start <= list.size();) {
      const size_t comma = std::min(list.find(',', start), list.size());
      if (comma > start) o.drives.push_back(list.substr(start, comma - start));
      start = comma + 1;
    }
  }
  return o;
}

int SimulateJob(const semroad::sim::Scenario& scenario,
                const semroad::sim::World& world,
                const std::string& out,
                const semroad::sim::SimulateOptions& options) {
  const auto summary = semroad::sim::RunSimulateJob(scenario, world, out, options, std::cerr);
  if (!summary.ok()) {
    std::cerr << "semroad: " << summary.error().message << "\n";
    return 1;
  }
  const auto& s = summary.value();
  std::printf(
      "%d datasets in %s: %.0f s of driving, %zu IMU samples, %zu GNSS fixes, %zu camera frames\n",
      s.drives, out.c_str(), s.duration_s, s.imu_samples, s.gnss_fixes, s.frames);
  if (s.rendered > 0) {
    std::printf("rendered and labelled %zu frames in %.1f s (%.1f frames/s)\n", s.rendered,
                s.render_seconds, s.rendered / s.render_seconds);
  }
  return 0;
}

int DatasetInfo(int argc, char** argv) {
  const auto args = ParseArgs(argc, argv, 2, {});
  if (!args || args->positional.size() != 1) {
    std::cerr << "usage: semroad dataset-info DIR\n";
    return 2;
  }
  const auto dataset = semroad::ReadDataset(args->positional[0]);
  if (!dataset.ok()) {
    std::cerr << "semroad: " << dataset.error().message << "\n";
    return 1;
  }
  const semroad::Dataset& d = dataset.value();
  const auto span = [](int64_t a, int64_t b) { return semroad::SecondsFromNs(b - a); };
  std::printf("dataset %s (origin %.6f, %.6f, %.1f m)\n", d.dir.c_str(), d.origin.latitude_deg,
              d.origin.longitude_deg, d.origin.altitude_m);
  if (!d.imu.empty()) {
    std::printf("  imu0:  %zu samples over %.1f s (%.0f Hz)\n", d.imu.size(),
                span(d.imu.front().t_ns, d.imu.back().t_ns), d.imu_calibration.rate_hz);
  }
  std::printf("  cam0:  %zu frames, %dx%d, %.0f Hz\n", d.frames.size(),
              d.camera_calibration.camera.width, d.camera_calibration.camera.height,
              d.camera_calibration.rate_hz);
  int counts[4] = {0, 0, 0, 0};
  for (const auto& g : d.gnss) ++counts[static_cast<int>(g.fix)];
  std::printf("  gnss0: %zu fixes (%s): %d fixed, %d float, %d single, %d none\n", d.gnss.size(),
              d.gnss_calibration.receiver.c_str(), counts[3], counts[2], counts[1], counts[0]);
  std::printf("  ground truth: %zu states\n", d.ground_truth.size());
  return 0;
}

// The learned detector's model: --model, or the one semroad ships.
std::string ModelPath(const Args& args) {
#ifdef SEMROAD_WITH_TORCH
  return args.options.count("model") ? args.options.at("model")
                                     : semroad::learned::DefaultModelPath();
#else
  return args.options.count("model") ? args.options.at("model") : "";
#endif
}

// A detector by name, with the learned detector's model file.
struct DetectorChoice {
  std::string name;
  std::string model;
};

// The detector a subcommand asked for, or empty after reporting a bad --detector (or a model
// the learned detector cannot load).
std::optional<DetectorChoice> ChosenDetector(const Args& args) {
  const std::string detector =
      args.options.count("detector") ? args.options.at("detector") : "image";
  if (detector != "oracle" && detector != "oracle-exact" && detector != "image" &&
      detector != "learned") {
    std::cerr << "semroad: --detector: expected learned, image, oracle or oracle-exact, got '"
              << detector << "'\n";
    return std::nullopt;
  }
  if (detector == "learned") {
#ifdef SEMROAD_WITH_TORCH
    const auto model = semroad::learned::CheckModel(ModelPath(args));
    if (!model.ok()) {
      std::cerr << "semroad: --detector learned: " << model.error().message << "\n";
      return std::nullopt;
    }
#else
    std::cerr << "semroad: --detector learned: this semroad was built without libtorch "
                 "(SEMROAD_WITH_TORCH=OFF); the learned detector is absent\n";
    return std::nullopt;
#endif
  }
  return DetectorChoice{detector, ModelPath(args)};
}

// ChosenDetector checked that the learned detector's model loads.
std::unique_ptr<semroad::Detector> MakeDetector(const DetectorChoice& choice,
                                                const semroad::Dataset& dataset) {
  const std::string& name = choice.name;
  if (name == "oracle") {
    return std::make_unique<semroad::sim::OracleDetector>(dataset.dir,
                                                          semroad::sim::OracleOptions{});
  }
  if (name == "oracle-exact") {
    return std::make_unique<semroad::sim::OracleDetector>(dataset.dir,
                                                          semroad::sim::NearlyExactOracleOptions());
  }
#ifdef SEMROAD_WITH_TORCH
  if (name == "learned") {
    auto learned = semroad::learned::LearnedDetector::Create(choice.model);
    SEMROAD_CHECK(learned.ok()) << learned.error().message;
    return std::move(learned.value());
  }
#endif
  return std::make_unique<semroad::ImageDetector>(dataset.camera_calibration);
}

#ifdef SEMROAD_WITH_TORCH
int TrainDetector(int argc, char** argv) {
  const auto args = ParseArgs(
      argc, argv, 2,
      {"data", "out", "iterations", "batch", "seed", "threads", "frame-stride", "learning-rate"});
  if (!args || !args->positional.empty() || !args->options.count("data") ||
      !args->options.count("out")) {
    std::cerr << "usage: semroad train-detector --data DIR[,DIR...] --out MODEL.pt "
                 "[--iterations N] [--batch N] [--seed N] [--threads N] [--frame-stride N] "
                 "[--learning-rate X]\n";
    return 2;
  }
  semroad::learned::TrainOptions options;
  std::stringstream dirs(args->options.at("data"));
  for (std::string d; std::getline(dirs, d, ',');)
    if (!d.empty()) options.data.push_back(d);
  options.out = args->options.at("out");
  const std::pair<const char*, int*> integers[] = {{"iterations", &options.iterations},
                                                   {"batch", &options.batch},
                                                   {"threads", &options.threads},
                                                   {"frame-stride", &options.frame_stride}};
  for (const auto& [key, value] : integers) {
    const auto v = NumberOption(args->options, key, *value);
    if (!v || *v < 1 || *v != std::floor(*v) || *v > 1e7) {
      if (v) std::cerr << "semroad: --" << key << ": expected a whole number from 1 to 10^7\n";
      return 2;
    }
    *value = static_cast<int>(*v);
  }
  const auto seed = NumberOption(args->options, "seed", 1);
  const auto rate = NumberOption(args->options, "learning-rate", options.learning_rate);
  if (!seed || *seed < 0 || *seed != std::floor(*seed) || !rate) {
    if (seed && rate) std::cerr << "semroad: --seed: expected a whole number >= 0\n";
    return 2;
  }
  options.seed = static_cast<uint64_t>(*seed);
  options.learning_rate = *rate;
  const auto summary = semroad::learned::TrainDetector(options, std::cout);
  if (!summary.ok()) {
    std::cerr << "semroad: " << summary.error().message << "\n";
    return 1;
  }
  std::printf("wrote %s (%s.loss.csv, %s.loss.png); loss %.4f -> %.4f over %d iterations\n",
              options.out.c_str(), options.out.c_str(), options.out.c_str(), summary->first.total,
              summary->last.total, summary->iterations_run);
  return 0;
}
#endif

// What the main job reports of a map.
struct MapFigures {
  size_t bytes = 0, landmarks = 0, splines = 0;
  double distance_m = 0.0;
  std::optional<semroad::MapErrors> errors;
  std::vector<semroad::MappingTrajectoryError> trajectories;  // against ground truth
};

// A keyframe trajectory's error against the dataset's ground truth, if it has one.
std::optional<semroad::MappingTrajectoryError> TrajectoryRow(
    const std::string& mapping,
    const semroad::Dataset& dataset,
    const std::vector<semroad::KeyframeState>& keyframes) {
  const nlohmann::json e = semroad::TrajectoryErrors(dataset, keyframes);
  if (e.is_null()) return std::nullopt;
  return semroad::MappingTrajectoryError{mapping, e["rmse_m"].get<double>(),
                                         e["max_m"].get<double>(), e["keyframes"].get<int>()};
}

// The world's truth from `dir`, when one is given; false after reporting an unreadable one.
bool ReadTruth(const std::string& dir, std::optional<semroad::WorldTruth>* truth) {
  if (dir.empty()) return true;
  auto t = semroad::ReadWorldTruth(dir);
  if (!t.ok()) {
    std::cerr << "semroad: " << t.error().message << "\n";
    return false;
  }
  *truth = std::move(t.value());
  return true;
}

// `semroad map` after its options: the map file, and with `report` its report (judged against
// the world's ground truth in `truth_dir`, if given).
int MapJob(const std::string& dataset_dir,
           const DetectorChoice& detector,
           const semroad::MappingOptions& options,
           const std::string& out,
           const std::string& report,
           const std::string& truth_dir,
           MapFigures* figures) {
  std::optional<semroad::WorldTruth> truth;
  if (!ReadTruth(truth_dir, &truth)) return 1;
  const auto dataset = semroad::ReadDataset(dataset_dir);
  if (!dataset.ok()) {
    std::cerr << "semroad: " << dataset.error().message << "\n";
    return 1;
  }
  std::unique_ptr<semroad::Detector> d = MakeDetector(detector, dataset.value());
  std::cerr << "mapping " << dataset->dir << " with the " << detector.name << " detector\n";
  const auto result = semroad::RunMapping(dataset.value(), d.get(), options, std::cerr);
  if (!result.ok()) {
    std::cerr << "semroad: " << result.error().message << "\n";
    return 1;
  }
  const semroad::SemanticMap map =
      semroad::BuildSemanticMap(dataset.value(), result.value(), options.observer_spacing_m);
  semroad::MapSizes sizes;
  if (const auto s = semroad::WriteSemanticMap(map, out, &sizes); !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  std::printf(
      "wrote %s: %zu observers, %zu landmarks, %zu lane splines, %zu bytes (%.1f KB per km of %.0f "
      "m)\n",
      out.c_str(), map.observers.size(), map.landmarks.size(), map.splines.size(), sizes.total,
      sizes.total / 1024.0 / (std::max(result->distance_m, 1.0) / 1000.0), result->distance_m);
  if (figures != nullptr) {
    figures->bytes = sizes.total;
    figures->landmarks = map.landmarks.size();
    figures->splines = map.splines.size();
    figures->distance_m = result->distance_m;
    if (const auto row = TrajectoryRow("semantic", dataset.value(), result->keyframes))
      figures->trajectories.push_back(*row);
  }
  if (report.empty()) return 0;
  std::optional<semroad::MapErrors> errors;
  std::optional<semroad::PlaneErrors> plane_errors;
  std::optional<semroad::ReidentificationErrors> reidentification_errors;
  if (truth) {
    // What the file holds is judged, at its stored precision.
    const auto stored = semroad::ReadSemanticMap(out);
    if (!stored.ok()) {
      std::cerr << "semroad: " << stored.error().message << "\n";
      return 1;
    }
    errors = semroad::EvaluateMap(stored.value(), *truth);
    plane_errors = semroad::EvaluatePlanes(dataset.value(), result.value(), *truth);
    auto merges = semroad::EvaluateReidentification(dataset.value(), result.value());
    if (!merges.ok()) {
      std::cerr << "semroad: " << merges.error().message << "\n";
      return 1;
    }
    reidentification_errors = merges.value();
  }
  if (figures != nullptr) figures->errors = errors;
  if (const auto s = semroad::WriteMappingReport(
          dataset.value(), result.value(), report, &sizes, errors ? &*errors : nullptr,
          plane_errors ? &*plane_errors : nullptr,
          reidentification_errors ? &*reidentification_errors : nullptr);
      !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  const auto summary = semroad::ReadFile(report + "/summary.md");
  if (summary.ok()) std::cout << summary.value();
  std::printf("wrote %s/trajectory.tum, landmarks.csv, report.json, summary.md%s\n", report.c_str(),
              errors ? ", errors.png" : "");
  return 0;
}

int Map(int argc, char** argv) {
  const auto args = ParseArgs(
      argc, argv, 2,
      {"detector", "model", "report", "out", "truth", "threads", "ground-init", "float-fixes"});
  if (!args || args->positional.size() != 1 || !args->options.count("out")) {
    std::cerr << "usage: semroad map DATASET_DIR --out MAP.smap [--report DIR] "
                 "[--detector image|learned|oracle|oracle-exact] [--model MODEL.pt] "
                 "[--truth WORLD_DIR/ground_truth] [--threads N] "
                 "[--ground-init extrinsics|observations] "
                 "[--float-fixes correlated|independent|ignore]\n";
    return 2;
  }
  semroad::MappingOptions options;
  if (args->options.count("ground-init")) {
    const std::string& start = args->options.at("ground-init");
    if (start != "extrinsics" && start != "observations") {
      std::cerr << "semroad: --ground-init: expected extrinsics or observations, got '" << start
                << "'\n";
      return 2;
    }
    options.ground_init.from_ground_signs = options.ground_init.from_road_corners =
        start == "observations";
  }
  if (args->options.count("float-fixes")) {
    const std::string& weigh = args->options.at("float-fixes");
    if (weigh != "correlated" && weigh != "independent" && weigh != "ignore") {
      std::cerr << "semroad: --float-fixes: expected correlated, independent or ignore, got '"
                << weigh << "'\n";
      return 2;
    }
    if (weigh == "independent") options.gnss_inertial.float_correlation_s = 0.0;
    options.gnss_inertial.use_float_fixes = weigh != "ignore";
  }
  const auto threads = NumberOption(args->options, "threads", options.threads);
  if (!threads || *threads < 1 || *threads != std::floor(*threads) || *threads > 64) {
    if (threads) std::cerr << "semroad: --threads: expected a whole number from 1 to 64\n";
    return 2;
  }
  options.threads = static_cast<int>(*threads);
  const std::optional<DetectorChoice> detector = ChosenDetector(*args);
  if (!detector) return 2;
  return MapJob(args->positional[0], *detector, options, args->options.at("out"),
                args->options.count("report") ? args->options.at("report") : "",
                args->options.count("truth") ? args->options.at("truth") : "", nullptr);
}

// What the main job reports of a localization drive.
struct LocalizeFigures {
  semroad::LocalizationRun run;
  std::optional<semroad::LocalizationErrors> errors;
};

// `semroad localize` after its options; with `truth` (the world's), a semantic map's
// associations are judged. With `recorded`, the detections of the dataset's frames come from
// there; with `log`, the progress, the summary and any error go there (a job of many running
// together), else to the terminal.
int LocalizeJob(const std::string& dataset_dir,
                const std::string& map_path,
                const DetectorChoice& detector,
                const semroad::LocalizationRunOptions& options,
                const std::string& out,
                const semroad::WorldTruth* truth,
                LocalizeFigures* figures,
                const semroad::RecordedDetections* recorded = nullptr,
                std::ostream* log = nullptr) {
  std::ostream& progress = log ? *log : std::cerr;
  std::ostream& summary_out = log ? *log : std::cout;
  const auto fail = [&](const std::string& message) {
    progress << "semroad: " << message << "\n";
    return 1;
  };
  const auto bytes = semroad::ReadFile(map_path);
  if (!bytes.ok()) return fail(bytes.error().message);
  const bool point_map = semroad::IsPointMapFile(bytes.value());
  const auto dataset = semroad::ReadDataset(dataset_dir);
  if (!dataset.ok()) return fail(dataset.error().message);
  const semroad::MatcherOptions& matcher = options.localizer.matcher;
  std::optional<semroad::SemanticMap> semantic;
  std::unique_ptr<semroad::LocalizationMap> map;
  if (point_map) {
    auto m = semroad::DecodePointMap(bytes.value(), map_path);
    if (!m.ok()) return fail(m.error().message);
    map = semroad::MapForDataset(dataset.value(), m.value(), matcher);
  } else {
    auto m = semroad::DecodeSemanticMap(bytes.value(), map_path);
    if (!m.ok()) return fail(m.error().message);
    semantic = std::move(m.value());
    map = semroad::MapForDataset(dataset.value(), *semantic, matcher);
  }
  const std::vector<semroad::MapObserver> observers = map->observers();  // the mapped roads
  std::unique_ptr<semroad::Detector> d;
  if (!recorded) {
    d = point_map ? std::make_unique<semroad::PointFeatureDetector>()
                  : MakeDetector(detector, dataset.value());
  }
  progress << "localizing " << dataset->dir << " on " << map_path << " with the "
           << (point_map ? "point-feature" : detector.name) << " detector\n";
  auto run =
      recorded
          ? semroad::RunLocalization(dataset.value(), std::move(map), *recorded, options, progress)
          : semroad::RunLocalization(dataset.value(), std::move(map), d.get(), options, progress);
  if (!run.ok()) return fail(run.error().message);
  std::optional<semroad::LocalizationErrors> errors;
  if (!dataset->ground_truth.empty()) {
    auto e = semroad::EvaluateLocalization(dataset.value(), run.value(), &observers);
    if (!e.ok()) return fail(e.error().message);
    errors = std::move(e.value());
    // A point map's corners have no counterpart in the world to judge them by.
    if (truth && semantic)
      semroad::JudgeAssociations(dataset.value(), run.value(), *semantic, *truth, &*errors);
  }
  if (const auto s = semroad::WriteLocalizationReport(dataset.value(), run.value(),
                                                      errors ? &*errors : nullptr, out);
      !s.ok())
    return fail(s.error().message);
  const auto summary = semroad::ReadFile(out + "/summary.md");
  if (summary.ok()) summary_out << summary.value();
  summary_out << "wrote " << out << "/trajectory.tum, states.csv, stats.json, summary.md"
              << (errors ? ", timeline.png, errors.png" : "") << "\n";
  if (figures != nullptr) {
    figures->run = std::move(run.value());
    figures->errors = std::move(errors);
  }
  return 0;
}

int Localize(int argc, char** argv) {
  const auto args =
      ParseArgs(argc, argv, 2, {"map", "out", "detector", "model", "restart-at", "truth"});
  if (!args || args->positional.size() != 1 || !args->options.count("map") ||
      !args->options.count("out")) {
    std::cerr << "usage: semroad localize DATASET_DIR --map MAP.smap --out DIR "
                 "[--detector image|learned|oracle|oracle-exact] [--model MODEL.pt] "
                 "[--restart-at S] "
                 "[--truth WORLD_DIR/ground_truth]\n";
    return 2;
  }
  semroad::LocalizationRunOptions options;
  if (args->options.count("restart-at")) {
    const auto at = NumberOption(args->options, "restart-at", 0.0);
    if (!at || !(*at >= 0.0)) {
      if (at) std::cerr << "semroad: --restart-at: expected seconds >= 0\n";
      return 2;
    }
    options.restart_at_s = *at;
  }
  const std::optional<DetectorChoice> detector = ChosenDetector(*args);
  if (!detector) return 2;
  std::optional<semroad::WorldTruth> truth;
  if (!ReadTruth(args->options.count("truth") ? args->options.at("truth") : "", &truth)) return 1;
  return LocalizeJob(args->positional[0], args->options.at("map"), *detector, options,
                     args->options.at("out"), truth ? &*truth : nullptr, nullptr);
}

// `--keep 10,25,all,all:binary`: the set cover's K per map (0 for all), a ":binary" map keeping
// BRISK's bits instead of the projection; empty after reporting a bad list.
std::optional<std::vector<semroad::PointMapVariant>> KeepList(const std::string& text) {
  std::vector<semroad::PointMapVariant> keeps;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    semroad::PointMapVariant v;
    std::string k_text = item;
    if (const size_t colon = item.find(':'); colon != std::string::npos) {
      if (item.substr(colon + 1) != "binary") {
        std::cerr << "semroad: --keep: '" << item
                  << "': expected ':binary' after K, or K alone for projected descriptors\n";
        return std::nullopt;
      }
      v.descriptors = semroad::PointDescriptorKind::kBinary;
      k_text = item.substr(0, colon);
    }
    char* end = nullptr;
    const long k = std::strtol(k_text.c_str(), &end, 10);
    if (k_text == "all") {
      v.keep_per_keyframe = 0;
    } else if (!k_text.empty() && *end == '\0' && k >= 1 && k <= 100000) {
      v.keep_per_keyframe = static_cast<int>(k);
    } else {
      std::cerr << "semroad: --keep: expected whole numbers from 1 to 100000 or 'all' (each "
                   "optionally followed by ':binary'), got '"
                << item << "'\n";
      return std::nullopt;
    }
    keeps.push_back(v);
  }
  if (keeps.empty()) {
    std::cerr << "semroad: --keep: expected at least one K\n";
    return std::nullopt;
  }
  return keeps;
}

const char* const kDefaultKeeps = "10,25,50,100,200,all,all:binary";

// `semroad point-map` after its options: the maps in `out`, their sizes in `written`.
int PointMapJob(const std::string& dataset_dir,
                const std::string& trajectory,
                const std::vector<semroad::PointMapVariant>& keeps,
                const semroad::PointMapOptions& options,
                const std::string& out,
                std::vector<semroad::WrittenPointMap>* written,
                std::vector<semroad::MappingTrajectoryError>* trajectories) {
  const auto dataset = semroad::ReadDataset(dataset_dir);
  if (!dataset.ok()) {
    std::cerr << "semroad: " << dataset.error().message << "\n";
    return 1;
  }
  const auto keyframes = semroad::ReadKeyframeTrajectory(trajectory, dataset.value());
  if (!keyframes.ok()) {
    std::cerr << "semroad: " << keyframes.error().message << "\n";
    return 1;
  }
  std::cerr << "point map of " << dataset->dir << " on " << keyframes->size() << " keyframes of "
            << trajectory << "\n";
  const auto build = semroad::BuildPointMap(dataset.value(), keyframes.value(), options, std::cerr);
  if (!build.ok()) {
    std::cerr << "semroad: " << build.error().message << "\n";
    return 1;
  }
  auto maps = semroad::WritePointMaps(dataset.value(), build.value(), keeps, out);
  if (!maps.ok()) {
    std::cerr << "semroad: " << maps.error().message << "\n";
    return 1;
  }
  const auto summary = semroad::ReadFile(out + "/summary.md");
  if (summary.ok()) std::cout << summary.value();
  std::printf("wrote %zu point maps, summary.md and report.json in %s\n", maps->size(),
              out.c_str());
  if (written != nullptr) *written = std::move(maps.value());
  if (trajectories != nullptr) {
    if (const auto row = TrajectoryRow("GNSS-inertial", dataset.value(), build->gnss_inertial);
        row && !build->gnss_inertial.empty())
      trajectories->push_back(*row);
    if (const auto row = TrajectoryRow("conventional", dataset.value(), build->keyframe_states))
      trajectories->push_back(*row);
  }
  return 0;
}

int PointMap(int argc, char** argv) {
  const auto args = ParseArgs(argc, argv, 2, {"trajectory", "out", "keep", "threads"});
  if (!args || args->positional.size() != 1 || !args->options.count("trajectory") ||
      !args->options.count("out")) {
    std::cerr << "usage: semroad point-map DATASET_DIR --trajectory TUM --out DIR "
                 "[--keep 10,25,50,100,200,all,all:binary] [--threads N]\n";
    return 2;
  }
  const auto keeps =
      KeepList(args->options.count("keep") ? args->options.at("keep") : kDefaultKeeps);
  if (!keeps) return 2;
  semroad::PointMapOptions options;
  const auto threads = NumberOption(args->options, "threads", options.threads);
  if (!threads || *threads < 1 || *threads != std::floor(*threads) || *threads > 64) {
    if (threads) std::cerr << "semroad: --threads: expected a whole number from 1 to 64\n";
    return 2;
  }
  options.threads = static_cast<int>(*threads);
  return PointMapJob(args->positional[0], args->options.at("trajectory"), *keeps, options,
                     args->options.at("out"), nullptr, nullptr);
}

int View(int argc, char** argv) {
  const auto args = ParseArgs(argc, argv, 2, {"out"});
  if (!args || args->positional.size() != 1 || !args->options.count("out")) {
    std::cerr << "usage: semroad view MAP.smap --out DIR\n";
    return 2;
  }
  const auto map = semroad::ReadSemanticMap(args->positional[0]);
  if (!map.ok()) {
    std::cerr << "semroad: " << map.error().message << "\n";
    return 1;
  }
  const std::string dir = args->options.at("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "semroad: " << dir << ": cannot create folder: " << ec.message() << "\n";
    return 1;
  }
  std::vector<unsigned char> png;
  cv::imencode(".png", semroad::DrawMapTopView(map.value()), png);
  const std::string path = dir + "/topview.png";
  if (const auto s = semroad::WriteFileAtomic(path, std::string(png.begin(), png.end())); !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  const std::string glb = dir + "/map.glb";
  if (const auto s = semroad::WriteMapGlb(map.value(), glb); !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  std::printf("wrote %s and %s: %zu observers, %zu landmarks, %zu lane splines\n", path.c_str(),
              glb.c_str(), map->observers.size(), map->landmarks.size(), map->splines.size());
  return 0;
}

int EvalPerception(int argc, char** argv) {
  const auto args = ParseArgs(argc, argv, 2, {"detector", "model", "out"});
  if (!args || args->positional.size() != 1 || !args->options.count("out")) {
    std::cerr << "usage: semroad eval-perception DATASET_DIR [--detector "
                 "image|learned|oracle|oracle-exact] [--model MODEL.pt] --out DIR\n";
    return 2;
  }
  const std::optional<DetectorChoice> detector = ChosenDetector(*args);
  if (!detector) return 2;
  const auto make = [&](const semroad::Dataset& dataset) {
    return MakeDetector(*detector, dataset);
  };
  const std::string out = args->options.at("out");
  const auto summary =
      semroad::RunPerceptionEval(args->positional[0], detector->name, make, {}, out, std::cerr);
  if (!summary.ok()) {
    std::cerr << "semroad: " << summary.error().message << "\n";
    return 1;
  }
  const auto table = semroad::ReadFile(out + "/table.md");
  if (table.ok()) std::cout << table.value();
  std::printf("%d datasets, %d frames: wrote %s/results.json, table.md, error_histogram_*.png\n",
              summary->datasets, summary->frames, out.c_str());
  return 0;
}

int Scenes(int argc, char** argv) {
  const auto args = ParseArgs(argc, argv, 2, {"out"});
  if (!args || !args->positional.empty() || !args->options.count("out")) {
    std::cerr << "usage: semroad scenes --out DIR\n";
    return 2;
  }
  if (const auto s = semroad::sim::WriteSceneAssets(args->options.at("out")); !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  std::printf("wrote %s/textures/*.png and %s/catalog.glb\n", args->options.at("out").c_str(),
              args->options.at("out").c_str());
  return 0;
}

// The wall time since `start` and the process's peak memory, as a stage of the run report.
semroad::RunStages::Stage StageSince(const std::string& name,
                                     std::chrono::steady_clock::time_point start) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return {name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          usage.ru_maxrss / 1024.0};  // kilobytes on Linux
}

// How much of a localization drive the localizer tracked, for the progress line.
std::string TrackedLine(const semroad::LocalizationRun& run) {
  size_t tracked = 0;
  for (const semroad::LocalizedFrame& f : run.frames) tracked += semroad::IsTracking(f.state);
  char line[96];
  std::snprintf(line, sizeof(line), "%.1f %% of %zu frames tracked (%.0f s)",
                run.frames.empty() ? 0.0 : 100.0 * tracked / run.frames.size(), run.frames.size(),
                run.seconds);
  return line;
}

// Runs `jobs` on `threads` threads, each job writing its log; prints each job's last line as it
// ends ("[what k/n] ..."), and the whole log of one that fails. Returns the first failure's code.
int RunJobs(const std::string& what,
            const std::vector<std::function<int(std::ostream&)>>& jobs,
            int threads) {
  std::atomic<size_t> next{0};
  std::mutex print;
  size_t done = 0;
  std::vector<int> codes(jobs.size(), 0);
  const auto work = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++) {
      std::ostringstream log;
      codes[j] = jobs[j](log);
      std::string text = log.str();
      while (!text.empty() && text.back() == '\n') text.pop_back();
      const std::lock_guard<std::mutex> lock(print);
      ++done;
      std::cerr << "[" << what << " " << done << "/" << jobs.size() << "] "
                << (codes[j] != 0 ? text : text.substr(text.find_last_of("\r\n") + 1)) << "\n";
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (int c : codes)
    if (c != 0) return c;
  return 0;
}

// The rest of `semroad run` once the world and the datasets are written: the scenario's first
// mapping drive mapped (OUT/map.smap, OUT/mapping/), its box objects alone (OUT/map_objects.smap)
// and, on its trajectory, the conventional point maps over the set cover's K (OUT/pointmaps/);
// every localization drive localized on each (OUT/localization/<drive>/,
// OUT/localization_objects/<drive>/, OUT/baseline/<map>/<drive>/), and the report of them all
// (OUT/report.md, results.json).
int MapAndLocalize(const semroad::sim::Scenario& scenario,
                   const std::string& out,
                   const std::vector<semroad::PointMapVariant>& keeps,
                   int threads,
                   semroad::RunStages stages) {
  const auto mapping =
      std::find_if(scenario.drives.begin(), scenario.drives.end(),
                   [](const auto& d) { return d.role == semroad::sim::DriveRole::kMapping; });
  if (mapping == scenario.drives.end()) {
    std::cerr << "semroad: scenario " << scenario.name << " has no mapping drive to map\n";
    return 1;
  }
  const std::string map_path = out + "/map.smap";
  std::cerr << "[map] " << mapping->name << "\n";
  MapFigures map;
  auto stage_start = std::chrono::steady_clock::now();
  if (int c = MapJob(out + "/datasets/" + mapping->name, {"image", ""}, semroad::MappingOptions{},
                     map_path, out + "/mapping", out + "/world/ground_truth", &map);
      c != 0)
    return c;
  stages.stages.push_back(StageSince("semantic map of " + mapping->name, stage_start));
  // The paper's ablation: the same map of box objects alone (no lane splines, no dash corners).
  const std::string objects_path = out + "/map_objects.smap";
  semroad::RunMapRow objects_row{semroad::RunMapRow::Kind::kSemanticObjects, 0, false, 0, 0, {}};
  {
    auto full = semroad::ReadSemanticMap(map_path);
    if (!full.ok()) {
      std::cerr << "semroad: " << full.error().message << "\n";
      return 1;
    }
    const semroad::SemanticMap objects = semroad::BoxObjectsOnly(full.value());
    semroad::MapSizes sizes;
    if (const auto s = semroad::WriteSemanticMap(objects, objects_path, &sizes); !s.ok()) {
      std::cerr << "semroad: " << s.error().message << "\n";
      return 1;
    }
    objects_row.bytes = sizes.total;
    objects_row.points = objects.landmarks.size();
  }
  stage_start = std::chrono::steady_clock::now();
  std::vector<semroad::WrittenPointMap> written;
  if (!keeps.empty()) {
    std::cerr << "[point maps] " << mapping->name << "\n";
    if (int c = PointMapJob(out + "/datasets/" + mapping->name, out + "/mapping/trajectory.tum",
                            keeps, semroad::PointMapOptions{}, out + "/pointmaps", &written,
                            &map.trajectories);
        c != 0)
      return c;
    stages.stages.push_back(StageSince("point maps of " + mapping->name, stage_start));
  }

  // Each drive's frames detected once per kind of map (the image detector for the semantic
  // maps, point features for the point maps), then every drive on every map, `threads` at a
  // time: each run is alone in its thread, so what it finds does not depend on the others.
  std::vector<std::string> drive_names;
  for (const auto& d : scenario.drives)
    if (d.role == semroad::sim::DriveRole::kLocalization) drive_names.push_back(d.name);
  const size_t n_drives = drive_names.size();
  std::vector<semroad::RecordedDetections> semantic_detections(n_drives);
  std::vector<semroad::RecordedDetections> point_detections(keeps.empty() ? 0 : n_drives);
  std::vector<std::function<int(std::ostream&)>> recordings;
  for (size_t i = 0; i < n_drives; ++i) {
    const std::string dir = out + "/datasets/" + drive_names[i];
    const auto record = [dir](bool points, semroad::RecordedDetections* into) {
      return [dir, points, into](std::ostream& log) {
        const auto dataset = semroad::ReadDataset(dir);
        if (!dataset.ok()) {
          log << "semroad: " << dataset.error().message << "\n";
          return 1;
        }
        const std::unique_ptr<semroad::Detector> detector =
            points ? std::make_unique<semroad::PointFeatureDetector>()
                   : MakeDetector({"image", ""}, dataset.value());
        auto r = semroad::RecordDetections(dataset.value(), detector.get(), log);
        if (!r.ok()) {
          log << "semroad: " << r.error().message << "\n";
          return 1;
        }
        *into = std::move(r.value());
        log << dataset->frames.size() << " frames of " << dir << " with the "
            << (points ? "point-feature" : "image") << " detector";
        return 0;
      };
    };
    recordings.push_back(record(false, &semantic_detections[i]));
    if (!keeps.empty()) recordings.push_back(record(true, &point_detections[i]));
  }
  stage_start = std::chrono::steady_clock::now();
  if (int c = RunJobs("detect", recordings, threads); c != 0) return c;
  stages.stages.push_back(StageSince("detection on the localization drives", stage_start));

  struct MapToLocalize {
    std::string path, name, reports;  // reports: DIR/<drive>/ per drive
    bool points;
    std::vector<semroad::RunDriveEntry> drives;
    int same_as = -1;  // the index of a later map with the same bytes, whose runs it shares
  };
  std::vector<MapToLocalize> maps;
  std::optional<semroad::WorldTruth> world_truth;  // read once for every run on a semantic map
  if (!ReadTruth(out + "/world/ground_truth", &world_truth)) return 1;
  maps.push_back({map_path, "map", out + "/localization", false, {}});
  maps.push_back({objects_path, "map_objects", out + "/localization_objects", false, {}});
  // A K that keeps every point it could (town_loop's 200) writes the map of a larger one: the
  // same bytes, the same runs (the localizer is deterministic), localized once, as the larger.
  std::vector<std::string> point_map_bytes;
  for (const semroad::WrittenPointMap& w : written) {
    const std::string name = std::filesystem::path(w.path).stem().string();
    maps.push_back({w.path, name, out + "/baseline/" + name, true, {}});
    auto bytes = semroad::ReadFile(w.path);
    if (!bytes.ok()) {
      std::cerr << "semroad: " << bytes.error().message << "\n";
      return 1;
    }
    point_map_bytes.push_back(std::move(bytes.value()));
  }
  int distinct_maps = static_cast<int>(maps.size());
  for (size_t j = 0; j < written.size(); ++j) {
    for (size_t i = written.size() - 1; i > j; --i) {
      if (point_map_bytes[i] != point_map_bytes[j]) continue;
      MapToLocalize& m = maps[2 + j];
      m.same_as = static_cast<int>(2 + i);
      --distinct_maps;
      std::error_code ignored;  // an earlier run's reports of it would be stale
      std::filesystem::remove_all(m.reports, ignored);
      std::cerr << "[localize] " << m.name << " holds the same points as " << maps[2 + i].name
                << ": its runs are that map's (" << maps[2 + i].reports << ")\n";
      break;
    }
  }
  std::vector<std::function<int(std::ostream&)>> runs;
  for (MapToLocalize& m : maps) {
    if (m.same_as >= 0) continue;
    m.drives.resize(n_drives);
    for (size_t i = 0; i < n_drives; ++i) {
      const semroad::RecordedDetections* detections =
          m.points ? &point_detections[i] : &semantic_detections[i];
      const std::string dataset = out + "/datasets/" + drive_names[i];
      const std::string report = m.reports + "/" + drive_names[i];
      const semroad::WorldTruth* truth = m.points ? nullptr : &*world_truth;
      semroad::RunDriveEntry* entry = &m.drives[i];
      entry->drive = drive_names[i];
      runs.push_back([=, &m](std::ostream& log) {
        LocalizeFigures figures;
        if (int c = LocalizeJob(dataset, m.path, {"image", ""}, semroad::LocalizationRunOptions{},
                                report, truth, &figures, detections, &log);
            c != 0)
          return c;
        entry->run = std::move(figures.run);
        entry->errors = std::move(figures.errors);
        log << entry->drive << " on " << m.name << ": " << TrackedLine(entry->run);
        return 0;
      });
    }
  }
  stage_start = std::chrono::steady_clock::now();
  if (int c = RunJobs("localize", runs, threads); c != 0) return c;
  stages.stages.push_back(StageSince("localization: " + std::to_string(n_drives) + " drives on " +
                                         std::to_string(distinct_maps) + " maps, " +
                                         std::to_string(threads) + " at a time",
                                     stage_start));
  for (MapToLocalize& m : maps)
    if (m.same_as >= 0) m.drives = maps[m.same_as].drives;
  std::vector<semroad::RunDriveEntry> drives = std::move(maps[0].drives);
  std::vector<semroad::RunMapRow> other_maps;
  objects_row.drives = std::move(maps[1].drives);
  other_maps.push_back(std::move(objects_row));
  for (size_t j = 0; j < written.size(); ++j) {
    const semroad::WrittenPointMap& w = written[j];
    other_maps.push_back({semroad::RunMapRow::Kind::kConventional, w.variant.keep_per_keyframe,
                          w.variant.descriptors == semroad::PointDescriptorKind::kBinary,
                          w.sizes.total, w.points, std::move(maps[2 + j].drives)});
  }
  const semroad::RunMapEntry entry{mapping->name,  map.bytes,  map.landmarks,   map.splines,
                                   map.distance_m, map.errors, map.trajectories};
  if (const auto s = semroad::WriteRunReport(scenario.name, entry, drives, other_maps, stages, out);
      !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  const auto report = semroad::ReadFile(out + "/report.md");
  if (report.ok()) std::cout << report.value();
  std::printf("wrote %s/report.md and results.json\n", out.c_str());
  return 0;
}

// Bytes of the regular files under `dir`, and of those in a cam0/data folder (the frames).
std::pair<size_t, size_t> DatasetBytes(const std::string& dir) {
  size_t all = 0, frames = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const size_t size = it->file_size();
    all += size;
    if (it->path().parent_path().filename() == "data" &&
        it->path().parent_path().parent_path().filename() == "cam0")
      frames += size;
  }
  return {all, frames};
}

// `semroad run`: the world and datasets (or those an earlier run of the same scenario file and
// options left in OUT), then the maps, the localizations and the report.
int Run(const ScenarioArgs& a, const semroad::sim::SimulateOptions& simulate) {
  const std::string keep = a.options.count("keep-frames") ? a.options.at("keep-frames") : "yes";
  if (keep != "yes" && keep != "no") {
    std::cerr << "semroad: --keep-frames: expected yes or no, got '" << keep << "'\n";
    return 2;
  }
  const std::string point_maps =
      a.options.count("point-maps") ? a.options.at("point-maps") : kDefaultKeeps;
  std::vector<semroad::PointMapVariant> keeps;
  if (point_maps != "none") {
    const auto k = KeepList(point_maps);
    if (!k) return 2;
    keeps = *k;
  }
  const auto threads = NumberOption(a.options, "threads", 2);
  if (!threads || *threads < 1 || *threads != std::floor(*threads) || *threads > 64) {
    if (threads) std::cerr << "semroad: --threads: expected a whole number from 1 to 64\n";
    return 2;
  }
  // The bounds are read first: a bad file is named before an hour of work, not after.
  std::optional<std::vector<semroad::Bound>> bounds;
  if (a.options.count("expect")) {
    auto b = semroad::ReadBounds(a.options.at("expect"));
    if (!b.ok()) {
      std::cerr << "semroad: " << b.error().message << "\n";
      return 2;
    }
    bounds = std::move(b.value());
  }
  const auto scenario_text = semroad::ReadFile(a.path);
  if (!scenario_text.ok()) {
    std::cerr << "semroad: " << scenario_text.error().message << "\n";
    return 1;
  }
  // What the datasets were simulated from: written last, so only a whole simulation has it.
  // The files by name and content, not path: the same scenario reached another way is reused.
  const auto name_of = [](const std::string& path) {
    return std::filesystem::path(path).filename().string();
  };
  std::string inputs = "scenario file " + name_of(a.path) + "\n" + scenario_text.value();
  for (const std::string& shared : a.scenario.shared_from) {
    const auto text = semroad::ReadFile(shared);
    inputs += "\nsections from " + name_of(shared) + "\n" + (text.ok() ? text.value() : "");
  }
  inputs += "\noptions";
  for (const auto& [key, value] : a.options)
    if (key == "drives" || key == "max-seconds" || key == "frames")
      inputs += " --" + key + " " + value;
  inputs += "\n";
  const std::string inputs_path = a.out + "/datasets/simulated_from.txt";
  const auto previous = semroad::ReadFile(inputs_path);
  semroad::RunStages stages;
  stages.frames_kept = keep == "yes";
  if (previous.ok() && previous.value() == inputs) {
    std::cerr << "reusing " << a.out << "/world and " << a.out
              << "/datasets: simulated from this scenario file with these options before (delete "
              << a.out << "/datasets to simulate again)\n";
    stages.reused_datasets = true;
  } else {
    const auto start = std::chrono::steady_clock::now();
    std::cerr << "generating world ... " << std::flush;
    const semroad::sim::World world = semroad::sim::GenerateWorld(a.scenario.world);
    std::fprintf(stderr, "%.2f s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::filesystem::remove(inputs_path);
    if (int c = WorldJob(a.scenario, world, a.out + "/world"); c != 0) return c;
    if (int c = SimulateJob(a.scenario, world, a.out + "/datasets", simulate); c != 0) return c;
    if (const auto s = semroad::WriteFileAtomic(inputs_path, inputs); !s.ok()) {
      std::cerr << "semroad: " << s.error().message << "\n";
      return 1;
    }
    stages.stages.push_back(StageSince("world and datasets", start));
  }
  std::tie(stages.dataset_bytes, stages.frame_bytes) = DatasetBytes(a.out + "/datasets");
  if (int c = MapAndLocalize(a.scenario, a.out, keeps, static_cast<int>(*threads), stages); c != 0)
    return c;
  if (keep == "no") {
    // The datasets without their frames are no longer what a rerun could reuse.
    std::filesystem::remove(inputs_path);
    for (const auto& d : a.scenario.drives)
      std::filesystem::remove_all(a.out + "/datasets/" + d.name + "/mav0/cam0/data");
    std::printf("deleted the rendered frames (--keep-frames no)\n");
  }
  if (!bounds) return 0;
  const auto results = semroad::ReadFile(a.out + "/results.json");
  if (!results.ok()) {
    std::cerr << "semroad: " << results.error().message << "\n";
    return 1;
  }
  const std::vector<semroad::BoundCheck> checks =
      semroad::CheckBounds(nlohmann::json::parse(results.value()), *bounds);
  int failed = 0;
  for (const semroad::BoundCheck& c : checks) {
    if (c.passed) continue;
    ++failed;
    std::cerr << "semroad: out of bounds: " << c.message << "\n";
  }
  if (const auto s = semroad::WriteFileAtomic(a.out + "/junit.xml",
                                              semroad::JunitXml(a.scenario.name, checks));
      !s.ok()) {
    std::cerr << "semroad: " << s.error().message << "\n";
    return 1;
  }
  std::printf("%zu of %zu bounds of %s met; wrote %s/junit.xml\n", checks.size() - failed,
              checks.size(), a.options.at("expect").c_str(), a.out.c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "world" || command == "simulate" || command == "run" || command == "render") {
      int code = 0;
      const bool simulates = command == "simulate" || command == "run";
      const auto a =
          command == "render"
              ? ReadScenarioArgs(argc, argv, {"drive", "time", "contact-sheet"},
                                 "FRAME.png --drive NAME --time T [--contact-sheet yes]", &code)
          : simulates
              ? command == "run"
                    ? ReadScenarioArgs(argc, argv,
                                       {"drives", "max-seconds", "frames", "keep-frames",
                                        "point-maps", "expect", "threads"},
                                       "DIR [--drives A,B] [--max-seconds S] [--frames png|none] "
                                       "[--keep-frames yes|no] [--point-maps K,...|none] "
                                       "[--expect BOUNDS.yaml] [--threads N]",
                                       &code)
                    : ReadScenarioArgs(argc, argv, {"drives", "max-seconds", "frames"},
                                       "DIR [--drives A,B] [--max-seconds S] [--frames png|none]",
                                       &code)
              : ReadScenarioArgs(argc, argv, {}, "DIR", &code);
      if (!a) return code;
      std::optional<semroad::sim::SimulateOptions> simulate;
      if (simulates && !(simulate = ReadSimulateOptions(a->options))) return 2;
      semroad::sim::RenderStillOptions still;
      if (command == "render") {
        const auto time = NumberOption(a->options, "time", 0.0);
        if (!time || !a->options.count("drive")) {
          if (time) std::cerr << "semroad: render needs --drive NAME\n";
          return 2;
        }
        still.drive = a->options.at("drive");
        still.time_s = *time;
        const std::string sheet =
            a->options.count("contact-sheet") ? a->options.at("contact-sheet") : "no";
        if (sheet != "yes" && sheet != "no") {
          std::cerr << "semroad: --contact-sheet: expected yes or no\n";
          return 2;
        }
        still.contact_sheet = sheet == "yes";
      }
      if (command == "run") return Run(*a, *simulate);
      // One world for every stage of the job.
      const auto start = std::chrono::steady_clock::now();
      std::cerr << "generating world ... " << std::flush;
      const semroad::sim::World world = semroad::sim::GenerateWorld(a->scenario.world);
      std::fprintf(stderr, "%.2f s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      if (command == "world") return WorldJob(a->scenario, world, a->out);
      if (command == "simulate") return SimulateJob(a->scenario, world, a->out, *simulate);
      if (command == "render") {
        if (const auto s = semroad::sim::RunRenderJob(a->scenario, world, still, a->out, std::cerr);
            !s.ok()) {
          std::cerr << "semroad: " << s.error().message << "\n";
          return 1;
        }
        std::printf("wrote %s with its labels%s\n", a->out.c_str(),
                    still.contact_sheet ? " and the contact sheet" : "");
        return 0;
      }
    }
    if (command == "scenes") return Scenes(argc, argv);
    if (command == "dataset-info") return DatasetInfo(argc, argv);
    if (command == "eval-perception") return EvalPerception(argc, argv);
    if (command == "train-detector") {
#ifdef SEMROAD_WITH_TORCH
      return TrainDetector(argc, argv);
#else
      std::cerr << "semroad: train-detector: this semroad was built without libtorch "
                   "(SEMROAD_WITH_TORCH=OFF)\n";
      return 1;
#endif
    }
    if (command == "map") return Map(argc, argv);
    if (command == "localize") return Localize(argc, argv);
    if (command == "point-map") return PointMap(argc, argv);
    if (command == "view") return View(argc, argv);
  } catch (const std::exception& e) {
    // A broken invariant: report it rather than abort without a word.
    std::cerr << "semroad: internal error: " << e.what() << "\n";
    return 3;
  }
  std::cerr << "semroad: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
