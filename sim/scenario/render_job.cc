#include "sim/scenario/render_job.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/file_io.h"
#include "sim/assets/textures.h"
#include "sim/raycast/label_overlay.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"

namespace semroad::sim {
namespace {

cv::Mat Captioned(const cv::Mat& image, const std::string& caption) {
  cv::Mat out = image.clone();
  const double scale = image.cols / 640.0;
  cv::rectangle(out, {0, 0}, {static_cast<int>(230 * scale), static_cast<int>(26 * scale)},
                cv::Scalar::all(0), cv::FILLED);
  cv::putText(out, caption, {static_cast<int>(6 * scale), static_cast<int>(19 * scale)},
              cv::FONT_HERSHEY_SIMPLEX, 0.55 * scale, cv::Scalar::all(255), 1, cv::LINE_AA);
  return out;
}

std::string Stem(const std::string& png) {
  return png.size() > 4 && png.substr(png.size() - 4) == ".png" ? png.substr(0, png.size() - 4)
                                                                : png;
}

}  // namespace

Status RunRenderJob(const Scenario& scenario,
                    const World& world,
                    const RenderStillOptions& options,
                    const std::string& out_png,
                    std::ostream& progress) {
  const DriveOptions* drive = scenario.FindDrive(options.drive);
  if (!drive) return Error{scenario.source + ": no drive named '" + options.drive + "'"};
  Result<Trajectory> trajectory = DriveTrajectory(scenario, world, *drive);
  if (!trajectory.ok()) return trajectory.error();
  if (options.time_s < 0.0 || options.time_s > trajectory->duration_s()) {
    return Error{"--time: expected 0 to " + std::to_string(trajectory->duration_s()) +
                 " s (drive '" + drive->name + "'), got " + std::to_string(options.time_s)};
  }
  if (const auto parent = std::filesystem::path(out_png).parent_path(); !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) return Error{parent.string() + ": cannot create folder: " + ec.message()};
  }
  progress << "uploading the world ... " << std::flush;
  FrameMaker maker(scenario, world);
  progress << "rendering" << std::endl;
  const double rate = scenario.rig.camera_rate_hz;
  // The frame of the drive's own stream that is nearest to the time asked for.
  const uint64_t index = static_cast<uint64_t>(std::llround(options.time_s * rate));
  const double t = index / rate;
  const int64_t t_ns = kDriveEpochNs + static_cast<int64_t>(std::llround(t * 1e9));
  maker.StartDrive(*drive, trajectory.value(), {t});
  const RenderedFrame frame = maker.Make(t, t_ns, index);
  const std::string stem = Stem(out_png);
  if (Status s = WriteFileAtomic(out_png, EncodePng(frame.image)); !s.ok()) return s;
  if (Status s =
          WriteFileAtomic(stem + "_labels.png", EncodePng(DrawLabels(frame.image, frame.labels)));
      !s.ok())
    return s;
  if (Status s = WriteFileAtomic(stem + ".json", LabelsToJson(frame.labels)); !s.ok()) return s;
  if (!options.contact_sheet) return OkStatus();

  struct Preset {
    Season season;
    double hour;
    const char* caption;
  };
  const Preset presets[] = {{Season::kSummer, 12.0, "summer noon"},
                            {Season::kAutumn, 17.6, "autumn dusk"},
                            {Season::kWinter, 11.0, "winter"},
                            {Season::kRain, 13.0, "rain"},
                            {Season::kNight, 23.0, "night"}};
  std::vector<cv::Mat> tiles;
  for (const Preset& p : presets) {
    maker.SetAppearance(
        MakeAppearance(p.season, p.hour, world.options.origin.latitude_deg, drive->paint_wear));
    tiles.push_back(Captioned(maker.Make(t, t_ns, index).image, p.caption));
  }
  tiles.push_back(Captioned(ColorizeInstances(frame.instances), "instances (Embree)"));
  cv::Mat top, bottom, sheet;
  cv::hconcat(std::vector<cv::Mat>(tiles.begin(), tiles.begin() + 3), top);
  cv::hconcat(std::vector<cv::Mat>(tiles.begin() + 3, tiles.end()), bottom);
  cv::vconcat(top, bottom, sheet);
  return WriteFileAtomic(stem + "_contact_sheet.png", EncodePng(sheet));
}

}  // namespace semroad::sim
