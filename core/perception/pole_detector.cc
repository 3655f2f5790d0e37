#include "core/perception/pole_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <tuple>
#include <vector>

#include "core/common/check.h"
#include "core/geometry/marking_shapes.h"
#include "core/perception/components.h"

namespace semroad {
namespace {

// The level view's axes in the body frame: x right (-y), y down (-z), z forward (x).
const Eigen::Matrix3d& RotationLevelBody() {
  static const Eigen::Matrix3d R = (Eigen::Matrix3d() << 0, -1, 0, 0, 0, -1, 1, 0, 0).finished();
  return R;
}

// A vertical edge of the level view: u = a + b v over rows v0 to v1, with the sums its line
// is fitted from (so that runs can be joined).
struct EdgeRun {
  int channel = 0;  // of the image it was found in (grey, saturation)
  int sign = 0;     // +1 where the value rises from left to right
  int v0 = 0, v1 = 0;
  double a = 0.0, b = 0.0;
  double sv = 0, su = 0, svv = 0, suv = 0, n = 0;
  double U(double v) const { return a + b * v; }
  int length() const { return v1 - v0 + 1; }
  double mean_u() const { return su / n; }
  bool Fit() {
    const double den = n * svv - sv * sv;
    if (den <= 0.0) return false;
    b = (n * suv - sv * su) / den;
    a = (su - b * sv) / n;
    return true;
  }
};

// Joins runs of one sign that continue each other (an edge breaks where its sub-pixel position
// crosses a column, or where the background is as grey as the pole): the same column within
// 1.2 px. Runs are looked up by column, so that this stays linear in their number.
std::vector<EdgeRun> JoinRuns(std::vector<EdgeRun> runs, int min_length) {
  // A total order, so that the joins do not depend on the order the runs were found in.
  std::sort(runs.begin(), runs.end(), [](const EdgeRun& x, const EdgeRun& y) {
    return std::tie(x.v0, x.v1, x.su, x.sign) < std::tie(y.v0, y.v1, y.su, y.sign);
  });
  std::map<int, std::vector<size_t>> by_column;  // each in order of v0
  for (size_t i = 0; i < runs.size(); ++i)
    by_column[static_cast<int>(std::lround(runs[i].mean_u()))].push_back(i);
  std::vector<bool> taken(runs.size(), false);
  std::vector<EdgeRun> joined;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (taken[i]) continue;
    taken[i] = true;
    EdgeRun run = runs[i];
    while (true) {
      // The nearest run below that continues this one. Long edges bridge longer gaps (a pole
      // passing in front of something as grey).
      const double max_gap = std::max(8.0, 0.6 * run.length());
      const int column = static_cast<int>(std::lround(run.U(run.v1)));
      size_t best = runs.size();
      for (int c = column - 2; c <= column + 2; ++c) {
        const auto it = by_column.find(c);
        if (it == by_column.end()) continue;
        for (size_t j : it->second) {
          const EdgeRun& next = runs[j];
          if (taken[j] || next.sign != run.sign || next.channel != run.channel ||
              next.v0 <= run.v1 - 2 || next.v0 - run.v1 > max_gap ||
              std::abs(next.mean_u() - run.U(next.v0)) > 1.2)
            continue;
          if (best == runs.size() || next.v0 < runs[best].v0) best = j;
        }
      }
      if (best == runs.size()) break;
      const EdgeRun& next = runs[best];
      run.v1 = next.v1;
      run.sv += next.sv;
      run.su += next.su;
      run.svv += next.svv;
      run.suv += next.suv;
      run.n += next.n;
      run.Fit();
      taken[best] = true;
    }
    if (run.length() >= min_length && std::abs(run.b) <= 0.1) joined.push_back(run);
  }
  return joined;
}

// `gx` is a signed response along rows (CV_16S): an edge's gradient or a thin line's ridge.
// Its row-wise maxima of each sign, 8-connected from row to row, are the runs' pixels. Two
// maxima of one row are never side by side (one of them is not a maximum), so a component joins
// rows only; the maxima are few, and are labelled by union-find over them rather than over the
// image (six labellings of the whole image took a fifth of a frame's perception).
std::vector<EdgeRun> UprightRuns(const cv::Mat& gx, int channel, int t, int min_length) {
  struct Maximum {
    int v, u, m;
    int parent;
  };
  std::vector<Maximum> maxima;
  const auto root = [&](int i) {
    while (maxima[i].parent != i) i = maxima[i].parent = maxima[maxima[i].parent].parent;
    return i;
  };
  // The maxima of the row above, by column and sign (index + 1, 0 for none).
  std::vector<int> above[2] = {std::vector<int>(gx.cols, 0), std::vector<int>(gx.cols, 0)};
  std::vector<int> current[2] = {std::vector<int>(gx.cols, 0), std::vector<int>(gx.cols, 0)};
  std::vector<int> current_columns, above_columns;
  for (int v = 0; v < gx.rows; ++v) {
    const int16_t* g = gx.ptr<int16_t>(v);
    for (int u = 1; u + 1 < gx.cols; ++u) {
      const int m = std::abs(g[u]);
      if (m < t || m < std::abs(g[u - 1]) || m <= std::abs(g[u + 1])) continue;
      const int s = g[u] > 0 ? 0 : 1;
      const int i = static_cast<int>(maxima.size());
      maxima.push_back({v, u, m, i});
      for (int du = -1; du <= 1; ++du) {
        const int j = above[s][u + du] - 1;
        if (j < 0) continue;
        const int a = root(i), b = root(j);
        if (a != b) maxima[std::max(a, b)].parent = std::min(a, b);
      }
      current[s][u] = i + 1;
      current_columns.push_back(u);
    }
    for (const int u : above_columns) above[0][u] = above[1][u] = 0;
    std::swap(above[0], current[0]);
    std::swap(above[1], current[1]);
    std::swap(above_columns, current_columns);
    current_columns.clear();
  }
  // Components in order of their first maximum, each with its maxima in raster order.
  std::vector<std::vector<int>> components;
  std::vector<int> component_of(maxima.size(), -1);
  for (size_t i = 0; i < maxima.size(); ++i) {
    const int r = root(static_cast<int>(i));
    if (component_of[r] < 0) {
      component_of[r] = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[component_of[r]].push_back(static_cast<int>(i));
  }
  std::vector<EdgeRun> runs;
  std::vector<Eigen::Vector2d> points;
  for (const std::vector<int>& component : components) {
    const Maximum& first = maxima[component.front()];
    int left = first.u, right = first.u;
    for (const int i : component) {
      left = std::min(left, maxima[i].u);
      right = std::max(right, maxima[i].u);
    }
    const int top = first.v, h = maxima[component.back()].v - top + 1, w = right - left + 1;
    if (h < 5 || w > 2 + h / 8) continue;
    // One sub-pixel position per row (the strongest, the leftmost of equals), then least
    // squares u = a + b v.
    EdgeRun run;
    run.channel = channel;
    run.sign = gx.at<int16_t>(first.v, first.u) > 0 ? 1 : -1;
    run.v0 = top;
    run.v1 = top + h - 1;
    points.clear();
    for (size_t k = 0; k < component.size();) {
      const int v = maxima[component[k]].v;
      int best = maxima[component[k]].u, best_m = maxima[component[k]].m;
      for (++k; k < component.size() && maxima[component[k]].v == v; ++k) {
        if (maxima[component[k]].m > best_m) {
          best_m = maxima[component[k]].m;
          best = maxima[component[k]].u;
        }
      }
      const int16_t* g = gx.ptr<int16_t>(v);
      const double l = std::abs(g[best - 1]), c = best_m, r = std::abs(g[best + 1]);
      const double den = l - 2 * c + r;
      const double u = best + (den != 0.0 ? 0.5 * (l - r) / den : 0.0);
      points.emplace_back(u, v);
      run.sv += v;
      run.su += u;
      run.svv += static_cast<double>(v) * v;
      run.suv += u * v;
      run.n += 1;
    }
    if (run.n < 4 || !run.Fit()) continue;
    double rms = 0.0;
    for (const Eigen::Vector2d& p : points) rms += std::pow(p.x() - run.U(p.y()), 2);
    if (std::sqrt(rms / run.n) > 0.7) continue;
    runs.push_back(run);
  }
  return JoinRuns(std::move(runs), min_length);
}

// Upright edges of an 8-bit image.
std::vector<EdgeRun> UprightEdges(const cv::Mat& image,
                                  int channel,
                                  double min_gradient,
                                  int min_length) {
  cv::Mat gx;
  cv::Sobel(image, gx, CV_16S, 1, 0, 3);
  // Sobel's 3x3 weights sum to 4 per side.
  return UprightRuns(gx, channel, static_cast<int>(min_gradient * 4), min_length);
}

// Upright thin lines (one or two pixels wide) of an 8-bit image: how much the line differs from
// both pixels two to its sides, in the same direction (a step between two surfaces differs
// from one side only); negative for dark lines.
std::vector<EdgeRun> UprightLines(const cv::Mat& image,
                                  int channel,
                                  double min_contrast,
                                  int min_length) {
  cv::Mat ridge(image.size(), CV_16S, cv::Scalar(0));
  for (int v = 0; v < image.rows; ++v) {
    const uint8_t* p = image.ptr<uint8_t>(v);
    int16_t* r = ridge.ptr<int16_t>(v);
    for (int u = 2; u + 2 < image.cols; ++u) {
      // Without branches (the compiler vectorizes it): at most one of the two terms is not 0.
      const int left = p[u] - p[u - 2], right = p[u] - p[u + 2];
      r[u] = static_cast<int16_t>(std::max(0, std::min(left, right)) +
                                  std::min(0, std::max(left, right)));
    }
  }
  return UprightRuns(ridge, channel, static_cast<int>(min_contrast), min_length);
}

// How much darker a box (centre u, v; half sizes in pixels) is than a ring around it, from an
// integral image of grey; nullopt where the ring leaves the view or holds pixels the camera
// does not see (`unseen`: the integral of a mask of them, which are black).
std::optional<double> DarkBoxContrast(const cv::Mat& integral,
                                      const cv::Mat& unseen,
                                      int u,
                                      int v,
                                      int half_w,
                                      int half_h,
                                      int ring) {
  const int u0 = u - half_w, u1 = u + half_w, v0 = v - half_h, v1 = v + half_h;
  if (u0 - ring < 0 || v0 - ring < 0 || u1 + ring >= integral.cols - 1 ||
      v1 + ring >= integral.rows - 1)
    return std::nullopt;
  const auto sum_of = [&](const cv::Mat& sums, int a0, int b0, int a1, int b1) {  // inclusive box
    return static_cast<double>(sums.at<int>(b1 + 1, a1 + 1) - sums.at<int>(b0, a1 + 1) -
                               sums.at<int>(b1 + 1, a0) + sums.at<int>(b0, a0));
  };
  if (sum_of(unseen, u0 - ring, v0 - ring, u1 + ring, v1 + ring) > 0) return std::nullopt;
  const auto sum = [&](int a0, int b0, int a1, int b1) { return sum_of(integral, a0, b0, a1, b1); };
  const double inside = sum(u0, v0, u1, v1);
  const double outer = sum(u0 - ring, v0 - ring, u1 + ring, v1 + ring);
  const double n_in = (u1 - u0 + 1.0) * (v1 - v0 + 1.0);
  const double n_out = (u1 - u0 + 1.0 + 2 * ring) * (v1 - v0 + 1.0 + 2 * ring) - n_in;
  return (outer - inside) / n_out - inside / n_in;
}

// Whether blob `k` of `labels` (its bounding box `box`) is narrow at its top and widest at its
// bottom, as a warning triangle: yellow signs are all triangles, while a round crown of yellow
// leaves (autumn) is widest in its middle.
bool PointsUp(const cv::Mat& labels, int k, const cv::Rect& box) {
  const int third = std::max(1, box.height / 3);
  int top_px = 0, bottom_px = 0;
  for (int i = 0; i < third; ++i) {
    for (int u = box.x; u < box.x + box.width; ++u) {
      top_px += labels.at<int>(box.y + i, u) == k ? 1 : 0;
      bottom_px += labels.at<int>(box.y + box.height - 1 - i, u) == k ? 1 : 0;
    }
  }
  return top_px <= 0.6 * bottom_px;
}

// A sign panel in the level view.
struct Panel {
  Eigen::Vector2d centre;
  std::array<Eigen::Vector2d, 4> box_corners;
  double saturation = 0.0;  // mean of its pixels (HSV, 0-255)
};

// The panel on top of a thin pole: the blob above the pole's top, about a panel wide, that
// stands out from the colour around it (sky, trees) and is not foliage.
std::optional<Panel> FindPanel(
    const cv::Mat& level_bgr, const cv::Mat& hsv, double u, double v_top, double panel_px) {
  if (panel_px < 3.0) return std::nullopt;
  const cv::Rect window =
      cv::Rect(static_cast<int>(u - panel_px), static_cast<int>(v_top - 1.5 * panel_px),
               static_cast<int>(2 * panel_px) + 1, static_cast<int>(1.5 * panel_px) + 2) &
      cv::Rect(0, 0, level_bgr.cols, level_bgr.rows);
  if (window.width < 5 || window.height < 5) return std::nullopt;
  const cv::Mat patch = level_bgr(window), patch_hsv = hsv(window);
  // The background: the median colour along the window's top and sides.
  std::array<std::vector<uint8_t>, 3> border;
  for (int r = 0; r < patch.rows; ++r) {
    for (int c = 0; c < patch.cols; ++c) {
      if (r != 0 && c != 0 && c != patch.cols - 1) continue;
      const cv::Vec3b p = patch.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) border[k].push_back(p[k]);
    }
  }
  cv::Vec3b background;
  for (int k = 0; k < 3; ++k) {
    std::nth_element(border[k].begin(), border[k].begin() + border[k].size() / 2, border[k].end());
    background[k] = border[k][border[k].size() / 2];
  }
  cv::Mat mask(patch.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < patch.rows; ++r) {
    for (int c = 0; c < patch.cols; ++c) {
      const cv::Vec3b p = patch.at<cv::Vec3b>(r, c), h = patch_hsv.at<cv::Vec3b>(r, c);
      const int distance = std::abs(p[0] - background[0]) + std::abs(p[1] - background[1]) +
                           std::abs(p[2] - background[2]);
      const bool foliage = h[0] >= 35 && h[0] <= 85 && h[1] > 60;
      if (distance > 45 && !foliage) mask.at<uint8_t>(r, c) = 255;
    }
  }
  // A row that differs from the background across the window is a band of what lies behind
  // (the far tree line at the horizon below a panel), not the panel, which it would join.
  for (int r = 0; r < patch.rows; ++r) {
    if (cv::countNonZero(mask.row(r)) >= 0.9 * patch.cols) mask.row(r).setTo(0);
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int k = 1; k < n; ++k) {
    const int left = stats.at<int>(k, cv::CC_STAT_LEFT), w = stats.at<int>(k, cv::CC_STAT_WIDTH);
    const int top = stats.at<int>(k, cv::CC_STAT_TOP), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const double column = u - window.x, bottom = v_top - window.y;
    if (column < left - 1 || column > left + w || std::abs(top + h - bottom) > 0.35 * panel_px + 1)
      continue;
    if (w < 0.5 * panel_px || w > 1.6 * panel_px || h < 0.4 * panel_px || h > 1.4 * panel_px)
      continue;
    if (stats.at<int>(k, cv::CC_STAT_AREA) > best_area) {
      best_area = stats.at<int>(k, cv::CC_STAT_AREA);
      best = k;
    }
  }
  if (best < 0) return std::nullopt;
  Panel panel;
  panel.centre = Eigen::Vector2d(centroids.at<double>(best, 0) + window.x,
                                 centroids.at<double>(best, 1) + window.y);
  const double x0 = stats.at<int>(best, cv::CC_STAT_LEFT) + window.x - 0.5,
               y0 = stats.at<int>(best, cv::CC_STAT_TOP) + window.y - 0.5;
  const double x1 = x0 + stats.at<int>(best, cv::CC_STAT_WIDTH),
               y1 = y0 + stats.at<int>(best, cv::CC_STAT_HEIGHT);
  panel.box_corners = {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0), Eigen::Vector2d(x1, y1),
                       Eigen::Vector2d(x0, y1)};
  panel.saturation = cv::mean(patch_hsv, labels == best)[1];
  return panel;
}

}  // namespace

std::string PoleDetectorOptions::Check() const {
  if (!(min_gradient > 0.0)) return "min_gradient: expected > 0";
  if (!(min_head_contrast > 0.0)) return "min_head_contrast: expected > 0";
  if (!(min_edge_px >= 4)) return "min_edge_px: expected at least 4";
  if (!(min_width_m > 0.0 && max_width_m > min_width_m)) return "widths: expected 0 < min < max";
  if (!(min_cut_lamp_width_m > 0.0 && max_cut_lamp_width_m > min_cut_lamp_width_m))
    return "cut lamp widths: expected 0 < min < max";
  if (!(max_sign_height_m < min_light_height_m && min_light_height_m < min_lamp_height_m &&
        min_lamp_height_m < max_height_m))
    return "heights: expected sign < light < lamp < max";
  return "";
}

PoleDetector::PoleDetector(const PinholeRadtanCamera& camera,
                           const SE3& T_body_cam,
                           const PoleDetectorOptions& options)
    : camera_(camera), T_body_cam_(T_body_cam), options_(options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  // The level view keeps the camera's focal length and grows to hold the whole frame (the
  // lens's barrel distortion squeezes more into the frame's sides than a pinhole holds).
  f_ = camera.fx;
  double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
  const auto extend = [&](double u, double v) {
    const Eigen::Vector3d ray =
        RotationLevelBody() * T_body_cam.linear() * camera.Unproject(Eigen::Vector2d(u, v));
    u_min = std::min(u_min, f_ * ray.x() / ray.z());
    u_max = std::max(u_max, f_ * ray.x() / ray.z());
    v_min = std::min(v_min, f_ * ray.y() / ray.z());
    v_max = std::max(v_max, f_ * ray.y() / ray.z());
  };
  for (int u = 0; u < camera.width; u += 8) {
    extend(u, 0);
    extend(u, camera.height - 1);
  }
  for (int v = 0; v < camera.height; v += 8) {
    extend(0, v);
    extend(camera.width - 1, v);
  }
  cx_ = -u_min;
  cy_ = -v_min;
  width_ = static_cast<int>(std::ceil(u_max - u_min)) + 1;
  // Rows below the bases of poles 4 m ahead hold only the road.
  const double lowest_base = cy_ + f_ * T_body_cam.translation().z() / 4.0;
  height_ = static_cast<int>(std::ceil(std::min(v_max - v_min, lowest_base))) + 1;
  map_x_.create(height_, width_, CV_32F);
  map_y_.create(height_, width_, CV_32F);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const auto p = ImagePixel(Eigen::Vector2d(u, v));
      const bool inside = p && camera_.InImage(*p);
      map_x_.at<float>(v, u) = inside ? static_cast<float>(p->x()) : -1.0f;
      map_y_.at<float>(v, u) = inside ? static_cast<float>(p->y()) : -1.0f;
    }
  }
  level_view_ = ImageResampler(map_x_, map_y_, cv::Size(camera.width, camera.height));
  // The view is black beyond the image (and dimmed along its border, where it blends with
  // that): a dark head is never looked for there.
  const cv::Mat seen =
      level_view_.Apply(cv::Mat(camera.height, camera.width, CV_8U, cv::Scalar(255)));
  cv::Mat unseen = seen < 255;
  cv::integral(unseen / 255, unseen_integral_, CV_32S);
}

std::optional<Eigen::Vector2d> PoleDetector::ImagePixel(const Eigen::Vector2d& level_px) const {
  const Eigen::Vector3d ray_level((level_px.x() - cx_) / f_, (level_px.y() - cy_) / f_, 1.0);
  const Eigen::Vector3d ray_cam =
      T_body_cam_.linear().transpose() * RotationLevelBody().transpose() * ray_level;
  return camera_.Project(ray_cam);
}

std::optional<Eigen::Vector2d> PoleDetector::LevelPixel(const Eigen::Vector3d& p_body) const {
  const Eigen::Vector3d p = RotationLevelBody() * (p_body - T_body_cam_.translation());
  if (p.z() < 0.1) return std::nullopt;
  return Eigen::Vector2d(f_ * p.x() / p.z() + cx_, f_ * p.y() / p.z() + cy_);
}

std::optional<std::array<double, 4>> PoleDetector::ImageBox(
    const std::vector<Eigen::Vector2d>& level) const {
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const Eigen::Vector2d& e : level) {
    const auto px = ImagePixel(e);
    if (!px) continue;
    u0 = std::min(u0, px->x());
    v0 = std::min(v0, px->y());
    u1 = std::max(u1, px->x());
    v1 = std::max(v1, px->y());
  }
  const std::array<double, 4> box = {std::max(0.0, u0), std::max(0.0, v0),
                                     std::min(camera_.width - 1.0, u1),
                                     std::min(camera_.height - 1.0, v1)};
  if (box[2] <= box[0] || box[3] <= box[1]) return std::nullopt;
  return box;
}

void PoleDetector::DetectSignFaces(const cv::Mat& hsv,
                                   const std::vector<Eigen::Vector3d>& upright_runs,
                                   std::vector<Eigen::Vector3d>* taken,
                                   FrameDetections* out) const {
  enum Colour : uint8_t { kNone = 0, kRed = 1, kYellow = 2, kBlue = 3 };
  cv::Mat colour(hsv.size(), CV_8U, cv::Scalar(kNone));
  const int horizon = static_cast<int>(cy_);
  for (int v = 0; v < std::min(horizon, hsv.rows); ++v) {  // panels hang above the camera
    for (int u = 0; u < hsv.cols; ++u) {
      const cv::Vec3b h = hsv.at<cv::Vec3b>(v, u);
      if (h[1] < options_.min_face_saturation || h[2] < 60) continue;
      uint8_t c = kNone;
      if (h[0] <= 10 || h[0] >= 165)
        c = kRed;
      else if (h[0] >= 15 && h[0] <= 35)
        c = kYellow;
      else if (h[0] >= 95 && h[0] <= 130)
        c = kBlue;
      colour.at<uint8_t>(v, u) = c;
    }
  }
  cv::Mat mask = colour > 0;
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  Components components = LabelComponents(mask);
  const cv::Mat& labels = components.labels;
  // Each face's colour: the most common one in its blob.
  std::vector<std::array<int, 4>> counts(components.count(), {0, 0, 0, 0});
  for (int v = 0; v < std::min(horizon + 1, hsv.rows); ++v) {
    for (int u = 0; u < hsv.cols; ++u) ++counts[labels.at<int>(v, u)][colour.at<uint8_t>(v, u)];
  }
  const auto main_colour = [&](int k) {
    return static_cast<int>(std::max_element(counts[k].begin() + 1, counts[k].end()) -
                            counts[k].begin());
  };
  // A blue face's white symbol (an arrow from its top edge to its bottom) may cut it in two:
  // blue blobs as tall, side by side over the same rows and less than one of them apart, are
  // one face (its box and colours; the labels are read again for yellow faces only).
  std::vector<cv::Rect>& boxes = components.boxes;
  for (int a = 1; a < components.count(); ++a) {
    if (boxes[a].empty() || main_colour(a) != kBlue) continue;
    for (int b = a + 1; b < components.count(); ++b) {
      if (boxes[b].empty() || main_colour(b) != kBlue) continue;
      const cv::Rect &p = boxes[a].x < boxes[b].x ? boxes[a] : boxes[b],
                     &q = boxes[a].x < boxes[b].x ? boxes[b] : boxes[a];
      const int gap = q.x - (p.x + p.width);
      const int rows = std::min(p.y + p.height, q.y + q.height) - std::max(p.y, q.y);
      const int low = std::min(p.height, q.height), high = std::max(p.height, q.height);
      if (gap < 0 || gap > std::max(p.width, q.width) || rows < 0.8 * low || high > 1.25 * low)
        continue;
      boxes[a] |= boxes[b];
      boxes[b] = cv::Rect();
      for (int c = 0; c < 4; ++c) counts[a][c] += counts[b][c];
    }
  }
  const double camera_height = T_body_cam_.translation().z();
  for (int k = 1; k < components.count(); ++k) {
    const cv::Rect& blob = boxes[k];
    const int x0 = blob.x, y0 = blob.y, w = blob.width, h = blob.height;
    if (w < 3 || h < 3 || w > 120 || h > 2 * w || w > 2 * h) continue;
    const int x1 = x0 + w - 1, y1 = y0 + h - 1;
    const int main = main_colour(k);
    if (main == kYellow && !PointsUp(labels, k, cv::Rect(x0, y0, w, h))) continue;
    // The pole below: the lowest edge under the face, within its columns, starting right under
    // it, or under its centre further down (a thin grey pole before a bright sky shows only
    // lower, before a fence or grass: summer_noon's, every fourth frame, half the faces 10-30 m
    // away). Where the pole's background changes (sky to grass) its edge may go on in another
    // channel (grey to saturation, in the haze of rain), past a few rows where it shows in
    // neither: a run in the same column that starts within half the pole's length so far below
    // the last one goes on.
    const double face_u = 0.5 * (x0 + x1);
    double base_v = -1.0, base_u = face_u;
    for (bool longer = true; longer;) {
      longer = false;
      for (const Eigen::Vector3d& run : upright_runs) {
        if (run.x() < x0 - 1 || run.x() > x1 + 1 || run.z() <= base_v) continue;
        const bool under_face = (run.y() <= y1 + 1.5 * h + 2 ||
                                 (std::abs(run.x() - face_u) <= std::max(2.0, 0.25 * w) &&
                                  run.y() <= y1 + 3.5 * h + 2)) &&
                                run.z() >= y1 + 0.5 * h;
        const bool goes_on = base_v > 0.0 && std::abs(run.x() - base_u) <= 1.5 &&
                             run.y() <= base_v + 3.0 + 0.5 * (base_v - y1);
        if (!under_face && !goes_on) continue;
        base_v = run.z() + 0.5;
        base_u = run.x();
        longer = true;
      }
    }
    if (base_v < cy_ + 1.0) continue;
    const double depth = camera_height * f_ / (base_v - cy_);
    const double face_m = w * depth / f_, bottom_m = (base_v - y1 - 0.5) * depth / f_;
    if (face_m < 0.5 || face_m > 1.3 || bottom_m < 1.5 || bottom_m > 3.2 ||
        depth > options_.max_distance_m)
      continue;
    // The shape: yellow warning triangles, blue guide rectangles, red rings (a white disc
    // within) or red octagons (red within).
    // The face's outline lies beyond the blob of its saturated pixels by its blurred rim: its
    // edges by the rim, a vertex of angle a by the rim / sin(a / 2) along its bisector (a
    // triangle's apex by twice the rim, its base corners by 1.7 rims sideways).
    const double rim = options_.face_rim_px;
    const double side_rim = main == kYellow ? std::sqrt(3.0) * rim : rim;
    const double left = x0 - 0.5 - side_rim, right = x1 + 0.5 + side_rim,
                 top = y0 - 0.5 - (main == kYellow ? 2.0 : 1.0) * rim, bottom = y1 + 0.5 + rim;
    const double cu = 0.5 * (left + right), cv_mid = 0.5 * (top + bottom);
    std::vector<Eigen::Vector2d> outline;
    Eigen::Vector2d centre(cu, cv_mid);
    if (main == kYellow) {
      outline = {{cu, top}, {right, bottom}, {left, bottom}};
      centre.y() = bottom - (bottom - top) / 3.0;
    } else if (main == kBlue) {
      outline = {{left, top}, {right, top}, {right, bottom}, {left, bottom}};
    } else {
      int red_inside = 0, inside = 0;
      for (int v = y0 + h / 4; v <= y1 - h / 4; ++v) {
        for (int u = x0 + w / 4; u <= x1 - w / 4; ++u, ++inside)
          red_inside += colour.at<uint8_t>(v, u) == kRed ? 1 : 0;
      }
      if (inside > 0 && red_inside < 0.25 * inside) {
        outline = {{cu, top}, {right, cv_mid}, {cu, bottom}, {left, cv_mid}};
      } else {
        const double a = 0.5 * (right - left), b = 0.5 * (bottom - top);
        for (int i = 0; i < 8; ++i) {
          const double angle = (112.5 - 45.0 * i) * M_PI / 180.0;
          const double r = 1.0 / std::cos(M_PI / 8);
          outline.emplace_back(cu + a * r * std::cos(angle), cv_mid - b * r * std::sin(angle));
        }
      }
    }
    ObjectDetection d;
    d.semantic_class = SemanticClass::kSignPole;
    std::vector<Eigen::Vector2d> extent = {{left, top}, {right, bottom}, {base_u, base_v}};
    const auto add = [&](int index, const Eigen::Vector2d& level_px) {
      const auto px = ImagePixel(level_px);
      if (px && camera_.InImage(*px)) d.keypoints.push_back({index, *px, options_.sign_sigma_px});
    };
    // The pole stands under the face's centre (base_u is one of its edges).
    add(0, {face_u, base_v});
    add(1, {face_u, top});
    add(2, centre);
    for (size_t i = 0; i < outline.size(); ++i) add(3 + static_cast<int>(i), outline[i]);
    const auto box = ImageBox(extent);
    if (!box) continue;
    d.box = *box;
    out->objects.push_back(std::move(d));
    taken->emplace_back(base_u, top, base_v);
  }
}

std::optional<Eigen::Vector3d> PoleDetector::FindSignalHead(const cv::Mat& integral,
                                                            const Eigen::Vector3d& head) const {
  const auto centre = LevelPixel(head);
  if (!centre) return std::nullopt;
  const double depth = (RotationLevelBody() * (head - T_body_cam_.translation())).z();
  const double scale = f_ / depth;  // px per metre at the head
  const int half_w = std::max(1, static_cast<int>(std::lround(0.18 * scale)));
  const int half_h = std::max(2, static_cast<int>(std::lround(0.5 * scale)));
  const int ring = std::max(2, static_cast<int>(std::lround(0.15 * scale)));
  const int reach_u = static_cast<int>(0.8 * scale) + 1,
            reach_v = static_cast<int>(0.4 * scale) + 1;
  double best = options_.min_head_contrast;
  std::optional<Eigen::Vector2i> best_offset;
  for (int dv = -reach_v; dv <= reach_v; ++dv) {
    for (int du = -reach_u; du <= reach_u; ++du) {
      const std::optional<double> contrast = DarkBoxContrast(
          integral, unseen_integral_, static_cast<int>(std::lround(centre->x())) + du,
          static_cast<int>(std::lround(centre->y())) + dv, half_w, half_h, ring);
      if (contrast && *contrast > best) {
        best = *contrast;
        best_offset = Eigen::Vector2i(du, dv);
      }
    }
  }
  if (!best_offset) return std::nullopt;
  // Level-view x is the body's -y, level-view y the body's -z.
  return Eigen::Vector3d(0.0, -best_offset->x() / scale, -best_offset->y() / scale);
}

std::optional<Eigen::Vector2d> PoleDetector::FindLampHead(const cv::Mat& integral,
                                                          const Eigen::Vector2d& top_px,
                                                          double pole_half_px,
                                                          double px_per_m) const {
  // The head is 0.8 m along its arm, 0.36 m across and 0.16 m tall: seen end-on it is 0.36 m
  // wide, the least it shows.
  const int half_w = std::max(1, static_cast<int>(std::lround(0.18 * px_per_m)));
  const int half_h = std::max(0, static_cast<int>(std::lround(0.08 * px_per_m - 0.5)));
  const int ring = std::max(2, static_cast<int>(std::lround(0.15 * px_per_m)));
  const int near = static_cast<int>(std::ceil(pole_half_px)) + half_w + ring;
  const int far = static_cast<int>(std::lround(2.8 * px_per_m)) + 1;
  const int above = static_cast<int>(std::lround(0.8 * px_per_m)) + 1;
  const int below = static_cast<int>(std::lround(0.3 * px_per_m)) + 1;
  double best = options_.min_head_contrast;
  std::optional<Eigen::Vector2d> best_centre;
  const int tu = static_cast<int>(std::lround(top_px.x())),
            tv = static_cast<int>(std::lround(top_px.y()));
  for (int dv = -above; dv <= below; ++dv) {
    for (int du = -far; du <= far; ++du) {
      if (std::abs(du) < near) continue;
      const std::optional<double> contrast =
          DarkBoxContrast(integral, unseen_integral_, tu + du, tv + dv, half_w, half_h, ring);
      if (contrast && *contrast > best) {
        best = *contrast;
        best_centre = Eigen::Vector2d(tu + du, tv + dv);
      }
    }
  }
  if (!best_centre) return std::nullopt;
  // The arm is dark too, and far away as thick as the head: the head ends where what stands
  // out along the best box's row on its side ends. A box there lies on the head's far end,
  // whose centre is half the head's length (0.4 m) from that end.
  const int side = best_centre->x() > tu ? 1 : -1;
  const int row = static_cast<int>(best_centre->y());
  for (int du = side * far; du != static_cast<int>(best_centre->x()) - tu; du -= side) {
    const std::optional<double> contrast =
        DarkBoxContrast(integral, unseen_integral_, tu + du, row, half_w, half_h, ring);
    if (contrast && *contrast >= 0.7 * best)
      return Eigen::Vector2d(tu + du - side * (0.4 * px_per_m - half_w), row);
  }
  return best_centre;
}

std::optional<PoleDetector::Arm> PoleDetector::TraceArm(const cv::Mat& gray,
                                                        const Eigen::Vector2d& top_px,
                                                        const Eigen::Vector3d& top_body,
                                                        double pole_half_px,
                                                        double px_per_m) const {
  // How far the arm's grey differs from the grey an arm's thickness above and below it.
  const int offset = std::max(3, static_cast<int>(std::lround(0.25 * px_per_m)));
  const auto contrast = [&](int u, int v) {
    if (u < 0 || u >= gray.cols || v - offset < 0 || v + offset >= gray.rows) return -1;
    const int here = gray.at<uint8_t>(v, u);
    return std::abs(2 * here - gray.at<uint8_t>(v - offset, u) - gray.at<uint8_t>(v + offset, u)) /
           2;
  };
  const int threshold = static_cast<int>(options_.min_gradient);
  const int start = static_cast<int>(std::ceil(pole_half_px)) + 1;
  const int probe = std::max(6, static_cast<int>(std::lround(0.6 * px_per_m)));
  const int max_gap = std::max(3, static_cast<int>(std::lround(0.8 * px_per_m)));
  std::optional<Arm> best;
  int best_support = 0;
  for (const int side : {-1, 1}) {
    // The line's start and slope: the one that stands out over most of the first `probe`
    // columns, from rows around the top (whose edges end a pixel or two off).
    int best_hits = 0;
    double v0 = 0.0, slope = 0.0;
    for (int dv = -3; dv <= 3; ++dv) {
      for (double k = -1.2; k <= 1.2 + 1e-9; k += 0.04) {
        int hits = 0;
        for (int i = start; i < start + probe; ++i) {
          const int u = static_cast<int>(std::lround(top_px.x())) + side * i;
          const int v = static_cast<int>(std::lround(top_px.y() + dv + k * i));
          hits += contrast(u, v) >= threshold ? 1 : 0;
        }
        if (hits > best_hits) {
          best_hits = hits;
          v0 = top_px.y() + dv;
          slope = k;
        }
      }
    }
    if (best_hits < 0.7 * probe) continue;
    // Traced column by column within a pixel of the line fitted so far.
    double si = 0, sv = 0, sii = 0, siv = 0, n = 0;
    int gap = 0;
    Eigen::Vector2d end_px = top_px;
    for (int i = start;; ++i) {
      const int u = static_cast<int>(std::lround(top_px.x())) + side * i;
      const double predicted = v0 + slope * i;
      int best_c = -1, best_v = 0;
      for (int dv = -1; dv <= 1; ++dv) {
        const int v = static_cast<int>(std::lround(predicted)) + dv;
        const int c = contrast(u, v);
        if (c > best_c) {
          best_c = c;
          best_v = v;
        }
      }
      if (best_c < 0) break;  // the view's border
      if (best_c < threshold) {
        if (++gap > max_gap) break;
        continue;
      }
      gap = 0;
      end_px = Eigen::Vector2d(u, best_v);
      si += i;
      sv += best_v;
      sii += static_cast<double>(i) * i;
      siv += i * static_cast<double>(best_v);
      n += 1;
      const double den = n * sii - si * si;
      if (n >= 6 && den > 0.0) {
        slope = (n * siv - si * sv) / den;
        v0 = (sv - slope * si) / n;
      }
    }
    const int support = static_cast<int>(n);
    if (support <= best_support) continue;
    // The end on the level plane through the top: the arm is level (a lamp's rises 0.3 m).
    const Eigen::Vector3d ray =
        RotationLevelBody().transpose() *
        Eigen::Vector3d((end_px.x() - cx_) / f_, (end_px.y() - cy_) / f_, 1.0);
    const Eigen::Vector3d& camera = T_body_cam_.translation();
    if (ray.z() < 1e-3 || top_body.z() <= camera.z()) continue;
    const Eigen::Vector3d end = camera + (top_body.z() - camera.z()) / ray.z() * ray;
    Arm arm;
    arm.end_px = end_px;
    arm.end_body = end;
    arm.length_m = (end - top_body).head<2>().norm();
    best = arm;
    best_support = support;
  }
  return best;
}

cv::Mat PoleDetector::LevelView(const cv::Mat& image) const { return level_view_.Apply(image); }

void PoleDetector::Detect(const cv::Mat& image_bgr, FrameDetections* out) const {
  SEMROAD_CHECK(image_bgr.type() == CV_8UC3 && image_bgr.cols == camera_.width &&
                image_bgr.rows == camera_.height)
      << "expected a " << camera_.width << "x" << camera_.height << " BGR frame";
  const cv::Mat level = LevelView(image_bgr);
  cv::Mat gray, hsv, integral;
  cv::cvtColor(level, gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(level, hsv, cv::COLOR_BGR2HSV);
  cv::integral(gray, integral, CV_32S);
  // Edges of grey and of saturation: a grey pole before grass differs from it in colour more
  // than in brightness.
  std::vector<EdgeRun> runs = UprightEdges(gray, 0, options_.min_gradient, options_.min_edge_px);
  cv::Mat saturation;
  cv::extractChannel(hsv, saturation, 1);
  for (const EdgeRun& run :
       UprightEdges(saturation, 1, options_.min_saturation_gradient, options_.min_edge_px))
    runs.push_back(run);
  std::sort(runs.begin(), runs.end(),
            [](const EdgeRun& x, const EdgeRun& y) { return x.mean_u() < y.mean_u(); });
  // A pole: a left and a right edge of opposite signs, side by side over most of their length.
  struct Pair {
    size_t left, right;
    int v0, v1;
    double score;
    std::vector<size_t> above;  // the runs of the pieces above joined to it
  };
  std::vector<Pair> pairs;
  constexpr double kMaxGapPx = 30.0;
  for (size_t i = 0; i < runs.size(); ++i) {
    for (size_t j = i + 1; j < runs.size() && runs[j].mean_u() - runs[i].mean_u() < kMaxGapPx + 5;
         ++j) {
      const EdgeRun &l = runs[i], &r = runs[j];
      if (l.sign == r.sign || l.channel != r.channel) continue;
      // Side by side over part of their length; the pole spans both (where the background
      // is as grey as the pole on one side, only the other edge continues).
      const int overlap = std::min(l.v1, r.v1) - std::max(l.v0, r.v0) + 1;
      const int v0 = std::min(l.v0, r.v0), v1 = std::max(l.v1, r.v1);
      if (overlap < options_.min_edge_px || overlap < 0.4 * (v1 - v0 + 1)) continue;
      const double mid = 0.5 * (std::max(l.v0, r.v0) + std::min(l.v1, r.v1));
      const double gap = r.U(mid) - l.U(mid);
      if (gap < 1.0 || gap > kMaxGapPx || std::abs(l.b - r.b) > 0.06) continue;
      pairs.push_back({i, j, v0, v1, overlap - 2.0 * gap, {}});
    }
  }
  // A pole before changing backgrounds (sky, a facade, a tree, grass) shows as pieces in one
  // column, each where it differs from what lies behind: pieces above a pair, on its line and
  // as wide, join it (it gives the base, they the top), nearest first. Only a pole passed close
  // by, its top cut by the image, is taken so (below): taken everywhere, the joins added twice
  // as many false poles as true ones (every fourth frame of summer_noon and hills: 178 and 80).
  {
    const auto centre = [&](const Pair& p, double v) {
      return 0.5 * (runs[p.left].U(v) + runs[p.right].U(v));
    };
    const auto width = [&](const Pair& p, double v) {
      return runs[p.right].U(v) - runs[p.left].U(v);
    };
    const size_t n = pairs.size();
    for (size_t i = 0; i < n; ++i) {
      Pair joined = pairs[i];
      const double w = width(pairs[i], pairs[i].v1);
      const double tolerance = std::max(1.5, 0.25 * w);
      for (;;) {
        const Pair* next = nullptr;
        for (size_t j = 0; j < n; ++j) {
          const Pair& q = pairs[j];
          const double v = 0.5 * (q.v0 + q.v1);
          if (q.v1 >= joined.v0 || (next && q.v1 <= next->v1) ||
              std::abs(centre(q, v) - centre(pairs[i], v)) > tolerance ||
              std::abs(width(q, v) - w) > tolerance)
            continue;
          next = &q;
        }
        if (!next) break;
        joined.v0 = next->v0;
        joined.score += next->score;
        joined.above.push_back(next->left);
        joined.above.push_back(next->right);
      }
      if (!joined.above.empty()) pairs.push_back(std::move(joined));
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& x, const Pair& y) { return x.score > y.score; });
  // Far poles are thin lines, one edge pair within a pixel or two: each long line is a pole of
  // unknown width, tried after the pairs.
  const size_t first_line = runs.size();
  {
    std::vector<EdgeRun> lines =
        UprightLines(gray, 2, options_.min_line_contrast, 2 * options_.min_edge_px);
    std::sort(lines.begin(), lines.end(),
              [](const EdgeRun& x, const EdgeRun& y) { return x.length() > y.length(); });
    for (const EdgeRun& line : lines) {
      pairs.push_back({runs.size(), runs.size(), line.v0, line.v1, 0.0, {}});
      runs.push_back(line);
    }
  }
  std::vector<bool> used(runs.size(), false);
  // Poles already reported (column, top and bottom rows): the channels see one more than once.
  std::vector<Eigen::Vector3d> found;
  {
    std::vector<Eigen::Vector3d> upright;
    for (const EdgeRun& run : runs) upright.emplace_back(run.mean_u(), run.v0, run.v1);
    DetectSignFaces(hsv, upright, &found, out);
  }
  const double camera_height = T_body_cam_.translation().z();

  for (const Pair& pair : pairs) {
    if (used[pair.left] || used[pair.right] ||
        std::any_of(pair.above.begin(), pair.above.end(), [&](size_t i) { return used[i]; }))
      continue;
    const EdgeRun &l = runs[pair.left], &r = runs[pair.right];
    const auto centre_u = [&](double v) { return 0.5 * (l.U(v) + r.U(v)); };
    const bool thin = pair.left >= first_line;
    // Where the pole's background changes (a facade or a tree above grass) its edges may stop
    // and go on a few rows lower, in another run of either edge: a run on one of its edge lines
    // that starts within a quarter of the pole's length so far below carries the base on. Not
    // under what already reads as a sign pole (thin, short, on the ground), and a pole followed
    // down is no sign pole: otherwise panels are sought at the wrong size (every fourth frame
    // of winter, rain and night: sign precision 95.8 -> 90.0 %).
    // The distance of a base at row v on the flat road (none near the horizon).
    const auto road_depth = [&](double v) {
      return v >= cy_ + 3.0 ? camera_height * f_ / (v - cy_)
                            : std::numeric_limits<double>::infinity();
    };
    const auto sign_like = [&] {
      const double v = pair.v1 + 0.5;
      const double depth = road_depth(v);
      return depth <= options_.max_distance_m &&
             (r.U(v) - l.U(v)) * depth / f_ <= options_.max_sign_width_m &&
             (v - pair.v0 + 0.5) * depth / f_ <= options_.max_sign_height_m;
    };
    double v_low = pair.v1;
    for (bool longer = !thin && !sign_like(); longer;) {
      longer = false;
      const auto begin =
          std::lower_bound(runs.begin(), runs.begin() + first_line, l.U(v_low) - 2.0,
                           [](const EdgeRun& run, double u) { return run.mean_u() < u; });
      for (auto run = begin; run != runs.begin() + first_line && run->mean_u() <= r.U(v_low) + 2.0;
           ++run) {
        if (run->v1 <= v_low || run->v0 > v_low + 3.0 + 0.25 * (v_low - pair.v0)) continue;
        const double u = run->U(run->v0);
        if (std::abs(u - l.U(run->v0)) > 1.5 && std::abs(u - r.U(run->v0)) > 1.5) continue;
        v_low = run->v1;
        longer = true;
      }
    }
    const double v_base = v_low + 0.5, v_top = pair.v0 - 0.5;
    const double width_px = r.U(0.5 * (pair.v0 + pair.v1)) - l.U(0.5 * (pair.v0 + pair.v1));
    // The base on the flat road gives the distance ahead, then the pole's size in metres. A
    // hidden base (behind a vehicle or a wall, or lost in fog) ends the edges too high, and the
    // pole comes out too far, wide and tall: its width then gives the distance, at a stout
    // pole's, and it reaches down to the ground there.
    double depth = road_depth(v_base);
    double width_m = width_px * depth / f_, height_m = (v_base - v_top) * depth / f_;
    bool base_seen = true;
    if (depth > options_.max_distance_m || height_m > options_.max_height_m ||
        (!thin && width_m > options_.max_width_m)) {
      if (thin) continue;
      base_seen = false;
      depth = options_.stout_pole_width_m * f_ / width_px;
      width_m = options_.stout_pole_width_m;
      if (depth > options_.max_distance_m) continue;
    }
    // A top cut by the frame's border is not the pole's: its head and arm are out of view, and
    // only a stout pole on the ground, by its width, tells what it is.
    // A round pole's outline subtends its width over its range, not its depth: beside the
    // view's axis it shows wider, by 1 / cos of its bearing (a 0.22 m lamp post 3.5 m ahead and
    // 3 m aside read 0.26 m, and was lost). Only this narrow test of widths corrects for it:
    // everywhere, tree trunks aside read thin enough for sign poles under a yellow crown (summer
    // and autumn drives: sign precision 92.8 -> 90.6 %).
    const auto top_px = ImagePixel({centre_u(v_top), v_top});
    const bool top_cut = !top_px || top_px->y() < 2.0;
    const double tan_bearing = (centre_u(0.5 * (pair.v0 + pair.v1)) - cx_) / f_;
    const double cut_width_m = width_m / std::sqrt(1.0 + tan_bearing * tan_bearing);
    if (top_cut && (thin || !base_seen || cut_width_m < options_.min_cut_lamp_width_m ||
                    cut_width_m > options_.max_cut_lamp_width_m))
      continue;
    if (!pair.above.empty() && !top_cut) continue;
    // A hidden base stands where the ground lies at the pole's distance.
    const double v_bottom = base_seen ? v_base : std::max(v_base, cy_ + camera_height * f_ / depth);
    height_m = (v_bottom - v_top) * depth / f_;
    if ((!thin && width_m < options_.min_width_m) || height_m > options_.max_height_m) continue;
    if (height_m < 1.5) continue;
    // Metal poles are grey; tree trunks are brown. A thin line is sampled along itself (a
    // column beside it is its background).
    if (thin) {
      double saturation = 0.0;
      for (int v = pair.v0; v <= pair.v1; ++v) {
        const int u = std::clamp(static_cast<int>(std::lround(l.U(v))), 0, width_ - 1);
        saturation += hsv.at<cv::Vec3b>(v, u)[1];
      }
      if (saturation / (pair.v1 - pair.v0 + 1) > options_.max_pole_saturation) continue;
    } else {
      const cv::Rect inside(static_cast<int>(std::ceil(l.U(0.5 * (pair.v0 + pair.v1)))), pair.v0,
                            std::max(1, static_cast<int>(r.U(0.5 * (pair.v0 + pair.v1)) -
                                                         l.U(0.5 * (pair.v0 + pair.v1)) - 1)),
                            pair.v1 - pair.v0 + 1);
      if ((inside & cv::Rect(0, 0, width_, height_)) != inside) continue;
      if (cv::mean(hsv(inside))[1] > options_.max_pole_saturation) continue;
    }

    // The pole's top in the body frame.
    const Eigen::Vector3d top =
        T_body_cam_.translation() +
        depth * RotationLevelBody().transpose() *
            Eigen::Vector3d((centre_u(v_top) - cx_) / f_, (v_top - cy_) / f_, 1.0);
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    // What the pole carries tells its class: a long level arm with a signal head at its end
    // (traffic light), a short arm on a tall pole (lamp), a panel on a thin short pole (sign).
    // Arms point across the road the pole stands at, which need not be ours.
    SemanticClass cls;
    std::optional<Arm> arm;
    std::optional<Eigen::Vector2d> lamp_head;
    Eigen::Vector3d signal_head = Eigen::Vector3d::Zero();
    std::optional<Panel> panel;
    if (top_cut) {
      cls = SemanticClass::kStreetLamp;
    } else if (base_seen && height_m <= options_.max_sign_height_m &&
               width_m <= options_.max_sign_width_m) {
      // A pole that reads as a sign pole only with its base followed down is none.
      if (v_low > pair.v1) continue;
      const double panel_px = 0.85 * f_ / depth;
      panel = FindPanel(level, hsv, centre_u(v_top), v_top, panel_px);
      if (!panel) continue;
      // A thin line (a far sign's pole, a pixel or two wide) carries much that is no sign: a
      // tree's crown on its trunk, a window on its frame, a bare tree's trunk going on up
      // among its branches. There only a sign's back is taken: a grey panel centred on the
      // line, as wide as it is tall at least (panels are; seen obliquely, a little less), on
      // a line that is not the shading inside a wider pole (a trunk).
      const auto inside_wider_pole = [&] {
        for (const Pair& q : pairs) {
          if (q.left >= first_line) break;  // the lines follow the pairs
          const int v0 = std::max(q.v0, pair.v0), v1 = std::min(q.v1, pair.v1);
          const double v = 0.5 * (v0 + v1);
          if (v1 - v0 >= 0.5 * (pair.v1 - pair.v0) && runs[q.left].U(v) + 1.0 < l.U(v) &&
              l.U(v) < runs[q.right].U(v) - 1.0)
            return true;
        }
        return false;
      };
      if (thin && (panel->saturation > options_.max_back_saturation ||
                   std::abs(panel->centre.x() - centre_u(v_top)) > 0.2 * panel_px ||
                   panel->box_corners[1].x() - panel->box_corners[0].x() <
                       0.85 * (panel->box_corners[2].y() - panel->box_corners[1].y()) ||
                   inside_wider_pole()))
        continue;
      cls = SemanticClass::kSignPole;
    } else if (height_m >= options_.min_light_height_m) {
      // Without its arm an object's extent (and its head) is unknown, and the pole alone is
      // not reported.
      const double half_px = 0.5 * (r.U(v_top) - l.U(v_top));
      arm = TraceArm(gray, {centre_u(v_top), v_top}, top, half_px, f_ / depth);
      std::optional<Eigen::Vector3d> head_shift;
      if (arm && arm->length_m >= 2.0)
        head_shift = FindSignalHead(integral, arm->end_body - 0.65 * up);
      // Without its base a lamp must show most of itself: a distance from the width is too
      // rough to tell a lamp from a traffic light by height alone.
      const double seen_m = (v_base - v_top) * depth / f_;
      const bool lamp_tall = height_m >= options_.min_lamp_height_m &&
                             (base_seen || seen_m >= options_.min_light_height_m);
      // A traffic light's base must be seen: without it, facades and trees' edges carry arms
      // and dark boxes too often.
      if (base_seen && head_shift && (arm->length_m >= 3.5 || !lamp_tall)) {
        cls = SemanticClass::kTrafficLight;
        signal_head = arm->end_body - 0.65 * up + *head_shift;
      } else if (lamp_tall && (lamp_head = FindLampHead(integral, {centre_u(v_top), v_top}, half_px,
                                                        f_ / depth))) {
        cls = SemanticClass::kStreetLamp;
      } else {
        continue;
      }
    } else {
      continue;
    }
    used[pair.left] = used[pair.right] = true;
    for (const size_t i : pair.above) used[i] = true;
    const double u_mid = centre_u(0.5 * (pair.v0 + pair.v1));
    if (std::any_of(found.begin(), found.end(), [&](const Eigen::Vector3d& f) {
          return std::abs(f.x() - u_mid) < 4.0 &&
                 std::min<double>(f.z(), pair.v1) > std::max<double>(f.y(), pair.v0);
        }))
      continue;
    found.emplace_back(u_mid, pair.v0, pair.v1);

    ObjectDetection d;
    d.semantic_class = cls;
    const double sigma =
        cls == SemanticClass::kSignPole ? options_.sign_sigma_px : options_.pole_sigma_px;
    std::vector<Eigen::Vector2d> extent = {{l.U(v_top), v_top},
                                           {r.U(v_top), v_top},
                                           {l.U(v_bottom), v_bottom},
                                           {r.U(v_bottom), v_bottom}};
    const auto add = [&](int index, const Eigen::Vector2d& level_px) {
      const auto px = ImagePixel(level_px);
      if (px && camera_.InImage(*px)) d.keypoints.push_back({index, *px, sigma});
      extent.push_back(level_px);
    };
    if (base_seen) add(0, {centre_u(v_base), v_base});

    // The top keypoint is the arm's axis, which leaves the pole below its top (a lamp's by
    // 0.05 m, a traffic light's by 0.1 m).
    const auto below_top = [&](double m) { return v_top + m * f_ / depth; };
    if (cls == SemanticClass::kStreetLamp) {
      if (!top_cut) {
        add(1, {centre_u(below_top(0.05)), below_top(0.05)});
        // The keypoint is the head's underside.
        add(2, *lamp_head + Eigen::Vector2d(0.0, 0.08 * f_ / depth));
      }
    } else if (cls == SemanticClass::kTrafficLight) {
      add(1, {centre_u(below_top(0.1)), below_top(0.1)});
      {
        // The head faces the traffic of the road its arm reaches over, which drives on the
        // right: the arm points to the drivers' left.
        const Eigen::Vector3d& head = signal_head;
        const Eigen::Vector3d to_road = (arm->end_body - top).normalized();
        const Eigen::Vector3d travel(to_road.y(), -to_road.x(), 0.0);
        const Eigen::Vector3d right(travel.y(), -travel.x(), 0.0);
        const Eigen::Vector3d face = head - 0.15 * travel;
        if (const auto px = LevelPixel(head)) add(2, *px);
        const Eigen::Vector3d corners[4] = {
            face - 0.18 * right + 0.5 * up, face + 0.18 * right + 0.5 * up,
            face + 0.18 * right - 0.5 * up, face - 0.18 * right - 0.5 * up};
        for (int i = 0; i < 4; ++i) {
          if (const auto px = LevelPixel(corners[i])) add(3 + i, *px);
        }
      }
    } else {
      add(2, panel->centre);
      for (const Eigen::Vector2d& corner : panel->box_corners) extent.push_back(corner);
    }
    const auto box = ImageBox(extent);
    if (!box) continue;
    d.box = *box;
    out->objects.push_back(std::move(d));
  }
}

}  // namespace semroad
