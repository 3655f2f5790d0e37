#include "sim/scenario/world_job.h"

#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "core/common/file_io.h"
#include "sim/world/gltf_export.h"
#include "sim/world/ground_truth_io.h"
#include "sim/world/topview.h"

namespace semroad::sim {
namespace {

constexpr double kTumRateHz = 20.0;

class Stage {
 public:
  Stage(std::ostream& out, int index, int count, const std::string& what)
      : out_(out), start_(std::chrono::steady_clock::now()) {
    out_ << "[" << index << "/" << count << "] " << what << " ... " << std::flush;
  }
  ~Stage() {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f s", s);
    out_ << text << std::endl;
  }

 private:
  std::ostream& out_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

Result<Trajectory> DriveTrajectory(const Scenario& scenario,
                                   const World& world,
                                   const DriveOptions& drive) {
  const RouteOptions* route = scenario.FindRoute(drive.route);
  if (!route)
    return Error{scenario.source + ": drive '" + drive.name + "': no route '" + drive.route + "'"};
  Result<RoutePath> path = LayRoute(world, *route);
  if (!path.ok()) return Error{scenario.source + ": " + path.error().message};
  return Trajectory(path.value(), drive.speed);
}

Result<WorldJobSummary> RunWorldJob(const Scenario& scenario,
                                    const World& world,
                                    const std::string& out_dir,
                                    std::ostream& progress) {
  constexpr int kStages = 3;
  WorldJobSummary summary;
  summary.road_length_m = world.TotalRoadLength();
  summary.entities = static_cast<int>(world.entities.size());
  summary.lanes = static_cast<int>(world.lanes.size());
  summary.junctions = static_cast<int>(world.junctions.size());

  std::vector<TopViewPath> paths;
  {
    Stage stage(progress, 1, kStages,
                "laying " + std::to_string(scenario.drives.size()) + " drives");
    for (const DriveOptions& drive : scenario.drives) {
      Result<Trajectory> trajectory = DriveTrajectory(scenario, world, drive);
      if (!trajectory.ok()) return trajectory.error();
      const Trajectory& t = trajectory.value();
      if (Status s =
              WriteTumTrajectory(t, kTumRateHz, out_dir + "/ground_truth/" + drive.name + ".tum");
          !s.ok()) {
        return s.error();
      }
      TopViewPath path{drive.name + " (" + drive.route + ")", {}};
      for (double time = 0.0; time < t.duration_s(); time += 0.5)
        path.points_m.push_back(t.Pose(time).translation().head<2>());
      paths.push_back(std::move(path));
      summary.drives += 1;
      summary.drive_length_m += t.length_m();
      summary.drive_duration_s += t.duration_s();
    }
  }
  {
    Stage stage(progress, 2, kStages, "writing world.glb and ground truth");
    if (Status s = WriteWorldGlb(world, out_dir + "/world.glb"); !s.ok()) return s.error();
    if (Status s = WriteWorldGroundTruth(world, out_dir + "/ground_truth"); !s.ok())
      return s.error();
  }
  {
    Stage stage(progress, 3, kStages, "drawing topview.png");
    std::vector<unsigned char> png;
    cv::imencode(".png", RenderTopView(world, paths), png);
    if (Status s = WriteFileAtomic(out_dir + "/topview.png", std::string(png.begin(), png.end()));
        !s.ok()) {
      return s.error();
    }
  }
  return summary;
}

}  // namespace semroad::sim
