#include "core/eval/map_error_view.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/plot/top_view_canvas.h"

namespace semroad {
namespace {

// Error bands (upper bounds, m) and their colours (BGR): green, yellow, orange, red.
constexpr std::array<double, 3> kBandM = {0.05, 0.10, 0.20};
const std::array<cv::Scalar, 4> kBandColor = {cv::Scalar(60, 170, 40), cv::Scalar(0, 200, 230),
                                              cv::Scalar(0, 120, 255), cv::Scalar(30, 30, 220)};
const cv::Scalar kDrive(150, 150, 150);

int BandOf(double error_m) {
  return static_cast<int>(std::upper_bound(kBandM.begin(), kBandM.end(), error_m) - kBandM.begin());
}

}  // namespace

cv::Mat DrawMapErrors(const MapErrors& errors,
                      const std::vector<Eigen::Vector2d>& drive,
                      const MapViewOptions& options) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : drive) box.extend(p);
  for (const MapErrors::PointError& p : errors.lane_points) box.extend(p.xy);
  for (const MapErrors::PointError& p : errors.landmark_points) box.extend(p.xy);
  TopViewCanvas canvas =
      TopViewCanvas::Around(box, options.margin_m, options.pixels_per_m, options.max_side_px);

  canvas.Polyline(drive, kDrive, 1);
  std::array<int, 4> lanes{}, landmarks{};
  for (int band = 0; band < 4; ++band) {
    for (const MapErrors::PointError& p : errors.lane_points) {
      if (BandOf(p.error_m) != band) continue;
      canvas.Dot(p.xy, 1.5, kBandColor[band]);
      ++lanes[band];
    }
    for (const MapErrors::PointError& p : errors.landmark_points) {
      if (BandOf(p.error_m) != band) continue;
      canvas.Dot(p.xy, 3.0, kBandColor[band]);
      ++landmarks[band];
    }
  }
  std::vector<LegendItem> legend;
  const char* names[4] = {"<= 5 cm", "5-10 cm", "10-20 cm", "> 20 cm"};
  for (int band = 0; band < 4; ++band) {
    char label[96];
    std::snprintf(label, sizeof(label), "%s: %d lane points, %d landmarks", names[band],
                  lanes[band], landmarks[band]);
    legend.push_back({label, kBandColor[band]});
  }
  legend.push_back({"the drive", kDrive});
  DrawLegend(canvas.image(), legend, canvas.scale());
  return canvas.image();
}

}  // namespace semroad
