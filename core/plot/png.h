#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/common/result.h"

namespace semroad {

/// Writes an image as PNG, whole or not at all (WriteFileAtomic).
Status WritePng(const cv::Mat& image, const std::string& path);

}  // namespace semroad
