#pragma once

// Consecutive frames of a drive rendered with their labels, at the frame times of the drive's
// simulated streams: for the tests that drive core through rendered frames.

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/dataset.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"

namespace semroad::testing {

struct RenderedFrames {
  std::vector<int64_t> times_ns;
  std::vector<sim::RenderedFrame> frames;
};

/// Frames first .. first + count - 1 of `streams` (the drive's dataset), rendered.
inline RenderedFrames RenderFrames(const sim::Scenario& scenario,
                                   const sim::World& world,
                                   const std::string& drive_name,
                                   const Dataset& streams,
                                   size_t first,
                                   size_t count) {
  RenderedFrames out;
  const sim::DriveOptions& drive = *scenario.FindDrive(drive_name);
  std::vector<double> times_s;
  for (size_t k = first; k < first + count; ++k) {
    out.times_ns.push_back(streams.frames[k].t_ns);
    times_s.push_back(SecondsFromNs(out.times_ns.back() - sim::kDriveEpochNs));
  }
  const sim::Trajectory trajectory = sim::DriveTrajectory(scenario, world, drive).value();
  sim::FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times_s);
  for (size_t k = 0; k < count; ++k)
    out.frames.push_back(maker.Make(times_s[k], out.times_ns[k], first + k));
  return out;
}

}  // namespace semroad::testing
