/// @file
/// JPEG encoding through libjpeg(-turbo), for thumbnails. Not OpenCV's imgcodecs, for the reason
/// png.h gives (45 MB of libraries an onboard agent has no use for).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace vireo::io {

/// Encodes CV_8UC1 (grey) or CV_8UC3 (BGR) at `quality` (1..100) into `out` (replaced).
/// Returns "" or the reason it failed.
std::string encode_jpeg(const cv::Mat& image, int quality, std::vector<std::uint8_t>& out);

}  // namespace vireo::io
