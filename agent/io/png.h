/// @file
/// PNG files through libpng, for the datasets. Vireo does not use OpenCV's imgcodecs here: it pulls
/// in GDAL, DICOM, PDF and SVG libraries (about 45 MB of resident pages) that an onboard agent has
/// no use for. Lossless, deterministic for a given libpng/zlib.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core/mat.hpp>

namespace vireo::io {

struct PngOptions {
  int compression = 1;  ///< zlib level 0..9
  bool rle = true;      ///< zlib's Z_RLE strategy: faster and smaller for noisy camera images
};

/// Writes CV_8UC1 (grey), CV_8UC3 (BGR) or CV_8UC4 (BGRA). Returns the reason on failure.
std::string write_png(const std::filesystem::path& file, const cv::Mat& image,
                      const PngOptions& options = {});

/// Reads any PNG as 8-bit: grey (and grey+alpha) as CV_8UC1, colour as CV_8UC3 BGR (alpha and
/// palettes resolved, 16-bit reduced to the high byte). Empty Mat and `error` set on failure.
cv::Mat read_png(const std::filesystem::path& file, std::string* error = nullptr);

}  // namespace vireo::io
