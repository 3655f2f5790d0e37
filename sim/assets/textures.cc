#include "sim/assets/textures.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"

namespace semroad::sim {
namespace {

constexpr int kSignSize = 256;
const cv::Scalar kWhite(245, 245, 245), kBlack(20, 20, 20), kRed(30, 30, 200),
    kYellow(20, 200, 240), kBlue(160, 70, 20), kGrey(150, 150, 150);

void CenteredText(cv::Mat& image,
                  const std::string& text,
                  double scale,
                  int thickness,
                  const cv::Scalar& color,
                  cv::Point center) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, scale, thickness, &baseline);
  cv::putText(image, text, center + cv::Point(-size.width / 2, size.height / 2),
              cv::FONT_HERSHEY_DUPLEX, scale, color, thickness, cv::LINE_AA);
}

std::vector<cv::Point> RegularPolygon(int sides,
                                      double radius,
                                      double first_angle_deg,
                                      cv::Point2d center) {
  std::vector<cv::Point> points;
  for (int i = 0; i < sides; ++i) {
    const double a = (first_angle_deg + 360.0 * i / sides) * M_PI / 180.0;
    points.emplace_back(static_cast<int>(std::lround(center.x + radius * std::cos(a))),
                        static_cast<int>(std::lround(center.y - radius * std::sin(a))));
  }
  return points;
}

cv::Mat SignFace(const std::string& shape) {
  cv::Mat image(kSignSize, kSignSize, CV_8UC3, kGrey);
  const cv::Point2d c(kSignSize / 2.0, kSignSize / 2.0);
  const int s = kSignSize;
  if (shape == "circle") {
    cv::circle(image, c, s / 2, kRed, cv::FILLED, cv::LINE_AA);
    cv::circle(image, c, s / 2 - 28, kWhite, cv::FILLED, cv::LINE_AA);
    CenteredText(image, "40", 3.2, 9, kBlack, c);
  } else if (shape == "triangle") {
    // The panel's bounding box: apex at the top middle, base along the bottom edge.
    const std::vector<cv::Point> outer = {{s / 2, 0}, {s - 1, s - 1}, {0, s - 1}};
    const std::vector<cv::Point> inner = {{s / 2, 40}, {s - 30, s - 16}, {30, s - 16}};
    cv::fillConvexPoly(image, outer, kBlack, cv::LINE_AA);
    cv::fillConvexPoly(image, inner, kYellow, cv::LINE_AA);
    CenteredText(image, "!", 4.0, 14, kBlack, {s / 2, s * 5 / 8});
  } else if (shape == "rectangle") {
    image.setTo(kWhite);
    cv::rectangle(image, cv::Rect(10, 10, s - 20, s - 20), kBlue, cv::FILLED);
    cv::arrowedLine(image, {s / 2, s - 40}, {s / 2, 40}, kWhite, 26, cv::LINE_AA, 0, 0.35);
  } else if (shape == "octagon") {
    cv::fillConvexPoly(image, RegularPolygon(8, s / 2 / std::cos(M_PI / 8), 112.5, c), kWhite,
                       cv::LINE_AA);
    cv::fillConvexPoly(image, RegularPolygon(8, (s / 2 - 12) / std::cos(M_PI / 8), 112.5, c), kRed,
                       cv::LINE_AA);
    CenteredText(image, "STOP", 1.9, 7, kWhite, c);
  } else {
    SEMROAD_CHECK(false) << "unknown sign shape '" << shape << "'";
  }
  return image;
}

cv::Mat Facade(bool office) {
  // 12 m x 9 m at 16 px/m; three floors of four windows, or glass bands for offices.
  constexpr int kPxPerM = 16;
  cv::Mat image(static_cast<int>(kFacadeTileHeightM * kPxPerM),
                static_cast<int>(kFacadeTileWidthM * kPxPerM), CV_8UC3,
                office ? cv::Scalar(120, 115, 110) : cv::Scalar(150, 185, 205));
  for (int floor = 0; floor < 3; ++floor) {
    const int y0 = floor * 3 * kPxPerM;
    if (office) {
      cv::rectangle(image, cv::Rect(0, y0 + 8, image.cols, 2 * kPxPerM), cv::Scalar(95, 75, 55),
                    cv::FILLED);
      for (int x = 0; x < image.cols; x += 2 * kPxPerM) {
        cv::line(image, {x, y0 + 8}, {x, y0 + 8 + 2 * kPxPerM}, cv::Scalar(60, 60, 60), 2);
      }
    } else {
      for (int w = 0; w < 4; ++w) {
        const cv::Rect window(w * 3 * kPxPerM + 12, y0 + 10, 24, 26);
        cv::rectangle(image, window, cv::Scalar(80, 60, 50), cv::FILLED);
        cv::rectangle(image, window, cv::Scalar(235, 235, 235), 2);
        cv::line(image, {window.x + 12, window.y}, {window.x + 12, window.y + 26},
                 cv::Scalar(235, 235, 235), 1);
      }
    }
  }
  return image;
}

}  // namespace

std::vector<std::string> TextureNames() {
  return {"sign_circle",  "sign_triangle",      "sign_rectangle",
          "sign_octagon", "facade_residential", "facade_office"};
}

std::string SignTextureName(const std::string& shape) { return "sign_" + shape; }

cv::Mat MakeTexture(const std::string& name) {
  if (name.rfind("sign_", 0) == 0) return SignFace(name.substr(5));
  if (name == "facade_residential") return Facade(false);
  if (name == "facade_office") return Facade(true);
  SEMROAD_CHECK(false) << "unknown texture '" << name << "'";
  return {};
}

std::string EncodePng(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 9});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace semroad::sim
