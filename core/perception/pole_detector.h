#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/perception/detection.h"
#include "core/perception/image_resampler.h"

namespace semroad {

struct PoleDetectorOptions {
  double min_gradient = 24.0;             // |Sobel x| of an edge, 8-bit grey
  double min_saturation_gradient = 30.0;  // the same in HSV saturation
  double min_line_contrast = 9.0;         // a thin line's grey against two pixels beside it
  double min_head_contrast = 12.0;  // grey, a signal or lamp head darker than a ring around it
  int min_edge_px = 12;             // shortest edge run of a pole
  double min_width_m = 0.05, max_width_m = 0.45;
  double max_distance_m = 60.0;
  // Heights above the ground: sign poles end below, lamps above, traffic lights between.
  double max_sign_height_m = 4.2, min_light_height_m = 5.2, min_lamp_height_m = 7.4;
  double max_height_m = 14.0;
  // A pole whose base is hidden: its distance from its width, at a lamp's or traffic light's.
  double stout_pole_width_m = 0.24;
  double max_sign_width_m = 0.16;  // sign poles are thin, lamps and traffic lights stout
  // A pole the image's top cuts (passed close by: its top, arm and head are above the view)
  // standing on the ground is reported as a lamp, by its base alone, when this wide: lamp posts
  // are 0.22 m, traffic light posts 0.26 m. A dark post before a dark background (winter,
  // night) reads 0.15-0.18 m.
  double min_cut_lamp_width_m = 0.15, max_cut_lamp_width_m = 0.24;
  double max_pole_saturation = 70;   // HSV (0-255): metal is grey, tree trunks brown
  double min_face_saturation = 110;  // sign faces are saturated red, yellow or blue
  double max_back_saturation = 40;   // the backs of sign panels are grey
  // A face's outline lies beyond the blob of its saturated pixels by its blurred rim (the
  // blob's box fell 1.2-1.7 px short on each side: summer_noon, every fourth frame).
  double face_rim_px = 1.5;
  double pole_sigma_px = 1.952;  // reported per keypoint (the paper's medians, Table I)
  double sign_sigma_px = 1.405;
  std::string Check() const;
};

/// Pole objects (street lamps, traffic lights, sign poles) from pixels alone (Sec. II-C). The
/// frame is resampled into a level view (the camera turned to the body's pitch and roll of
/// zero, distortion removed), where upright poles are image columns. Poles are pairs of
/// opposite vertical edges standing on the ground: the base's row gives the distance over the
/// flat road, from which the width and height in metres follow (a pole whose base is hidden is
/// placed by its width instead). The height and what the top carries tell lamps (a dark head
/// beside the top) from traffic lights (a long arm, to either side at any angle, with a signal
/// head hanging from its end) from sign poles (a coloured panel on top). Keypoints are found in
/// the level view and mapped back to the image.
class PoleDetector {
 public:
  PoleDetector(const PinholeRadtanCamera& camera,
               const SE3& T_body_cam,
               const PoleDetectorOptions& options = {});

  /// Appends the pole objects of one 8-bit BGR frame.
  void Detect(const cv::Mat& image_bgr, FrameDetections* out) const;

  /// The level view of a frame (for people and tests).
  cv::Mat LevelView(const cv::Mat& image) const;

 private:
  /// Sign faces (saturated red, yellow, blue blobs on a thin pole), appended to `out`; each
  /// one's pole (level-view column, top and bottom rows) goes to `taken`. `upright_runs` are
  /// the edges (column, top row, bottom row) a pole below a face may show.
  void DetectSignFaces(const cv::Mat& hsv,
                       const std::vector<Eigen::Vector3d>& upright_runs,
                       std::vector<Eigen::Vector3d>* taken,
                       FrameDetections* out) const;
  /// The offset (body frame) from a predicted signal head to the dark box of a head's size
  /// nearest it in the level view (integral image of its grey), if one stands out.
  std::optional<Eigen::Vector3d> FindSignalHead(const cv::Mat& integral,
                                                const Eigen::Vector3d& head) const;
  /// An arm leaving a pole's top sideways: where it ends, in the level view and in the body
  /// frame (on the level plane through the top).
  struct Arm {
    Eigen::Vector2d end_px;
    Eigen::Vector3d end_body;
    double length_m = 0.0;
  };
  /// The longest arm that leaves `top_px` (the pole's top in the level view, at `top_body`) to
  /// either side, at any slope the view shows it with: a thin line that stands out from what
  /// lies above and below it, traced column by column. `pole_half_px` is where the arm starts
  /// beside the pole's axis, `px_per_m` the scale at the pole.
  std::optional<Arm> TraceArm(const cv::Mat& gray,
                              const Eigen::Vector2d& top_px,
                              const Eigen::Vector3d& top_body,
                              double pole_half_px,
                              double px_per_m) const;
  /// A street lamp's head beside the pole's top (`top_px` in the level view): the dark box of a
  /// head's size, 0.3 to 2.8 m to either side, whose ring stands out most from it. Its centre
  /// in the level view, if one stands out. Lamp arms are too thin to follow far away; their
  /// heads are not.
  std::optional<Eigen::Vector2d> FindLampHead(const cv::Mat& integral,
                                              const Eigen::Vector2d& top_px,
                                              double pole_half_px,
                                              double px_per_m) const;
  /// An object's box in the image around level-view points, clipped to the image.
  std::optional<std::array<double, 4>> ImageBox(const std::vector<Eigen::Vector2d>& level) const;
  /// The image pixel of a level-view pixel.
  std::optional<Eigen::Vector2d> ImagePixel(const Eigen::Vector2d& level_px) const;
  /// The level-view pixel of a point in the body frame.
  std::optional<Eigen::Vector2d> LevelPixel(const Eigen::Vector3d& p_body) const;

  PinholeRadtanCamera camera_;
  SE3 T_body_cam_;
  PoleDetectorOptions options_;
  double f_ = 0.0, cx_ = 0.0, cy_ = 0.0;  // the level view's pinhole
  int width_ = 0, height_ = 0;
  cv::Mat map_x_, map_y_;  // image pixel of each level-view pixel
  ImageResampler level_view_;
  cv::Mat unseen_integral_;  // of the level-view pixels not wholly within the image
};

}  // namespace semroad
