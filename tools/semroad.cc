// The semroad command line: each subcommand parses its options, calls the library, reports.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/io/dataset.h"
#include "sim/assets/scene_assets.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"

namespace {

constexpr const char* kUsage =
    R"(semroad: road mapping and localization with sparse semantic features

usage:
  semroad world SCENARIO.yaml --out DIR   generate the world: DIR/world.glb, DIR/ground_truth/,
                                          DIR/topview.png
  semroad simulate SCENARIO.yaml --out DIR
                                          simulate every drive's sensors: DIR/<drive>/ in the
                                          EuRoC layout (IMU, GNSS, camera frames, ground truth)
  semroad run SCENARIO.yaml --out DIR     the main job (so far: world into DIR/world, datasets
                                          into DIR/datasets)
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
  std::string out;
};
std::optional<ScenarioArgs> ReadScenarioArgs(int argc, char** argv, int* exit_code) {
  const auto args = ParseArgs(argc, argv, 2, {"out"});
  if (!args || args->positional.size() != 1 || !args->options.count("out")) {
    std::cerr << "usage: semroad " << argv[1] << " SCENARIO.yaml --out DIR\n";
    *exit_code = 2;
    return std::nullopt;
  }
  auto scenario = semroad::sim::LoadScenario(args->positional[0]);
  if (!scenario.ok()) {
    std::cerr << "semroad: " << scenario.error().message << "\n";
    *exit_code = 1;
    return std::nullopt;
  }
  return ScenarioArgs{std::move(scenario).value(), args->options.at("out")};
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

int SimulateJob(const semroad::sim::Scenario& scenario,
                const semroad::sim::World& world,
                const std::string& out) {
  const auto summary = semroad::sim::RunSimulateJob(scenario, world, out, std::cerr);
  if (!summary.ok()) {
    std::cerr << "semroad: " << summary.error().message << "\n";
    return 1;
  }
  const auto& s = summary.value();
  std::printf(
      "%d datasets in %s: %.0f s of driving, %zu IMU samples, %zu GNSS fixes, %zu camera frames\n",
      s.drives, out.c_str(), s.duration_s, s.imu_samples, s.gnss_fixes, s.frames);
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "world" || command == "simulate" || command == "run") {
      int code = 0;
      const auto a = ReadScenarioArgs(argc, argv, &code);
      if (!a) return code;
      // One world for every stage of the job.
      const auto start = std::chrono::steady_clock::now();
      std::cerr << "generating world ... " << std::flush;
      const semroad::sim::World world = semroad::sim::GenerateWorld(a->scenario.world);
      std::fprintf(stderr, "%.2f s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      if (command == "world") return WorldJob(a->scenario, world, a->out);
      if (command == "simulate") return SimulateJob(a->scenario, world, a->out);
      if (int c = WorldJob(a->scenario, world, a->out + "/world"); c != 0) return c;
      return SimulateJob(a->scenario, world, a->out + "/datasets");
    }
    if (command == "scenes") return Scenes(argc, argv);
    if (command == "dataset-info") return DatasetInfo(argc, argv);
  } catch (const std::exception& e) {
    // A broken invariant: report it rather than abort without a word.
    std::cerr << "semroad: internal error: " << e.what() << "\n";
    return 3;
  }
  std::cerr << "semroad: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
