/// @file
/// JPEG encoding and decoding through libjpeg(-turbo): thumbnails, and datasets whose frames are
/// JPEG files (real cameras' recordings, benchmarks such as UAV123). Not OpenCV's imgcodecs, for
/// the reason png.h gives (45 MB of libraries an onboard agent has no use for).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace vireo::io {

/// Encodes CV_8UC1 (grey) or CV_8UC3 (BGR) at `quality` (1..100) into `out` (replaced).
/// Returns "" or the reason it failed.
std::string encode_jpeg(const cv::Mat& image, int quality, std::vector<std::uint8_t>& out);

/// Decodes a JPEG file: grey as CV_8UC1, colour as CV_8UC3 BGR. Empty Mat and `error` set on
/// failure (unreadable file, not a JPEG, corrupt data, a size as read_png refuses it).
/// `expected` and `header_size` as for read_png.
cv::Mat read_jpeg(const std::filesystem::path& file, std::string* error = nullptr,
                  cv::Size expected = {}, cv::Size* header_size = nullptr);

}  // namespace vireo::io
