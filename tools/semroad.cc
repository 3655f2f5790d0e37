// The semroad command line: each subcommand parses its options, calls the library, reports.

#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/assets/scene_assets.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/world_job.h"

namespace {

constexpr const char* kUsage = R"(semroad: road mapping and localization with sparse semantic features

usage:
  semroad world SCENARIO.yaml --out DIR   generate the world: DIR/world.glb, DIR/ground_truth/,
                                          DIR/topview.png
  semroad run SCENARIO.yaml --out DIR     the main job on a scenario (so far: the world)
  semroad scenes --out DIR                write the textures and the object catalog (scenes/)
  semroad help                            this text
)";

// Positional arguments and --key value options of a subcommand.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
};

std::optional<Args> ParseArgs(int argc, char** argv, int first, const std::vector<std::string>& known) {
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

int World(int argc, char** argv) {
  const auto args = ParseArgs(argc, argv, 2, {"out"});
  if (!args || args->positional.size() != 1 || !args->options.count("out")) {
    std::cerr << "usage: semroad " << argv[1] << " SCENARIO.yaml --out DIR\n";
    return 2;
  }
  const auto scenario = semroad::sim::LoadScenario(args->positional[0]);
  if (!scenario.ok()) {
    std::cerr << "semroad: " << scenario.error().message << "\n";
    return 1;
  }
  const std::string out = args->options.at("out");
  const auto summary = semroad::sim::RunWorldJob(scenario.value(), out, std::cerr);
  if (!summary.ok()) {
    std::cerr << "semroad: " << summary.error().message << "\n";
    return 1;
  }
  const auto& s = summary.value();
  std::printf("scenario %s: %.0f m of road, %d junctions, %d painted lines, %d entities\n",
              scenario->name.c_str(), s.road_length_m, s.junctions, s.lanes, s.entities);
  std::printf("%d drives: %.0f m in %.0f s\n", s.drives, s.drive_length_m, s.drive_duration_s);
  std::printf("wrote %s/world.glb, %s/ground_truth/, %s/topview.png\n", out.c_str(), out.c_str(), out.c_str());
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
    if (command == "world" || command == "run") return World(argc, argv);
    if (command == "scenes") return Scenes(argc, argv);
  } catch (const std::exception& e) {
    // A broken invariant: report it rather than abort without a word.
    std::cerr << "semroad: internal error: " << e.what() << "\n";
    return 3;
  }
  std::cerr << "semroad: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
