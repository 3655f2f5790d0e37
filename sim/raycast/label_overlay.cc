#include "sim/raycast/label_overlay.h"

#include <opencv2/imgproc.hpp>
#include <string>

#include "core/geometry/random.h"

namespace semroad::sim {
namespace {

cv::Scalar ClassColor(SemanticClass c) {
  switch (c) {
    case SemanticClass::kStreetLamp:
      return {0, 200, 255};
    case SemanticClass::kSignPole:
      return {0, 0, 255};
    case SemanticClass::kTrafficLight:
      return {255, 0, 200};
    default:
      return {255, 128, 0};  // ground signs
  }
}

cv::Point Px(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
}

}  // namespace

cv::Mat DrawLabels(const cv::Mat& image_bgr, const FrameLabels& labels) {
  cv::Mat out = image_bgr.clone();
  for (const ObjectLabel& o : labels.others) {
    cv::rectangle(out, {o.box[0], o.box[1]}, {o.box[2], o.box[3]}, {120, 120, 120}, 1);
  }
  for (const LaneLabel& l : labels.lanes) {
    const cv::Scalar color = l.left ? cv::Scalar(0, 255, 255) : cv::Scalar(0, 160, 255);
    for (const KeypointLabel& s : l.samples) {
      if (s.visible) cv::circle(out, Px(s.pixel), 1, color, cv::FILLED);
    }
  }
  for (const CornerLabel& c : labels.corners) {
    if (c.point.visible)
      cv::drawMarker(out, Px(c.point.pixel), {255, 255, 0}, cv::MARKER_CROSS, 7, 1);
  }
  for (const ObjectLabel& o : labels.objects) {
    const cv::Scalar color = ClassColor(o.semantic_class);
    cv::rectangle(out, {o.box[0], o.box[1]}, {o.box[2], o.box[3]}, color, 1);
    cv::putText(out, SemanticClassName(o.semantic_class), {o.box[0], std::max(8, o.box[1] - 3)},
                cv::FONT_HERSHEY_PLAIN, 0.7, color, 1);
    for (const KeypointLabel& k : o.keypoints) {
      cv::circle(out, Px(k.pixel), 3, color, k.visible ? cv::FILLED : 1);
    }
  }
  return out;
}

cv::Mat ColorizeInstances(const cv::Mat& instances) {
  cv::Mat out(instances.size(), CV_8UC3, cv::Scalar::all(0));
  for (int v = 0; v < instances.rows; ++v) {
    for (int u = 0; u < instances.cols; ++u) {
      const uint16_t id = instances.at<uint16_t>(v, u);
      if (id == 0) continue;
      const uint64_t h = MixSeed(0xc01, id);
      out.at<cv::Vec3b>(v, u) = {static_cast<uint8_t>(64 + (h & 191)),
                                 static_cast<uint8_t>(64 + ((h >> 8) & 191)),
                                 static_cast<uint8_t>(64 + ((h >> 16) & 191))};
    }
  }
  return out;
}

}  // namespace semroad::sim
