#include "sim/scenario/frame_maker.h"

#include "core/common/check.h"

namespace semroad::sim {

FrameMaker::FrameMaker(const Scenario& scenario, const World& world)
    : scenario_(scenario),
      world_(world),
      renderer_(world, scenario.rig.camera, scenario.render),
      ray_scene_(world, scenario.render.scene.threads) {}

void FrameMaker::StartDrive(const DriveOptions& drive,
                            const Trajectory& trajectory,
                            const std::vector<double>& frame_times_s) {
  drive_ = &drive;
  trajectory_ = &trajectory;
  appearance_ = MakeAppearance(drive.season, drive.time_of_day_h,
                               world_.options.origin.latitude_deg, drive.paint_wear);
  TrafficOptions traffic;
  traffic.density = drive.traffic_density;
  // The traffic's own stream of the drive's seed (1: IMU, 2: GNSS).
  traffic_ = std::make_unique<Traffic>(world_, trajectory, traffic, frame_times_s,
                                       Random(drive.seed).Fork(3));
}

std::vector<DynamicObject> FrameMaker::TrafficAt(double t_s) const {
  SEMROAD_CHECK(traffic_ != nullptr) << "StartDrive first";
  return traffic_->At(t_s);
}

RenderedFrame FrameMaker::Make(double t_s, int64_t t_ns, uint64_t frame_index) {
  SEMROAD_CHECK(trajectory_ != nullptr) << "StartDrive first";
  const SE3& T_body_cam = scenario_.rig.T_body_cam;
  const std::vector<DynamicObject> objects = traffic_->At(t_s);
  // Motion blur: poses spread over the exposure, which ends at the frame's timestamp.
  const CameraEffectOptions& effects = scenario_.render.effects;
  std::vector<SE3> exposure;
  for (int k = 0; k < effects.motion_blur_samples; ++k) {
    const double back = effects.motion_blur_samples == 1
                            ? 0.0
                            : effects.exposure_time_s * (effects.motion_blur_samples - 1 - k) /
                                  (effects.motion_blur_samples - 1);
    exposure.push_back(trajectory_->Pose(std::max(0.0, t_s - back)) * T_body_cam);
  }
  RenderedFrame frame;
  const uint64_t noise_seed = MixSeed(Random(drive_->seed).Fork(4).seed(), frame_index);
  frame.image = renderer_.Render(exposure, appearance_, objects, noise_seed);
  ray_scene_.SetDynamicObjects(objects);
  frame.labels = ComputeLabels(world_, ray_scene_, objects, scenario_.rig.camera, exposure.back(),
                               t_ns, scenario_.labels, &frame.instances);
  frame.labels.appearance = SeasonName(appearance_.season);
  return frame;
}

}  // namespace semroad::sim
