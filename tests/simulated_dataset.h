#pragma once

// A drive's sensor streams (no frames rendered) written and read back as the core reads them:
// for sim tests of core code that takes a Dataset.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/io/dataset.h"
#include "sensors/dataset_writer.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::testing {

struct SimulatedDataset {
  sensors::DatasetContent content;
  Dataset dataset;
};

inline SimulatedDataset SimulateStreams(const sim::Scenario& scenario,
                                        const std::string& drive_name) {
  const sim::World world = sim::GenerateWorld(scenario.world);
  const sim::DriveOptions& drive = *scenario.FindDrive(drive_name);
  SimulatedDataset s;
  s.content = sim::SimulateDrive(scenario, world, drive,
                                 sim::DriveTrajectory(scenario, world, drive).value());
  // One folder per process: ctest runs test processes side by side.
  const std::string dir =
      ::testing::TempDir() + "/semroad_streams_" + drive_name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  SEMROAD_CHECK(sensors::WriteDataset(s.content, dir).ok());
  s.dataset = ReadDataset(dir).value();
  std::filesystem::remove_all(dir);  // everything is in memory now (no frames were rendered)
  return s;
}

inline SimulatedDataset SimulateStreams(const std::string& scenario_file,
                                        const std::string& drive_name) {
  return SimulateStreams(sim::LoadScenario(SourcePath(scenario_file)).value(), drive_name);
}

}  // namespace semroad::testing
