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

/// The most pixels an image file may claim when the caller does not say what size it expects:
/// a header is 24 bytes, its pixels may be gigabytes, so a claim is checked before allocating.
constexpr double kMaxImagePixels = 64e6;

/// Reads any PNG as 8-bit: grey (and grey+alpha) as CV_8UC1, colour as CV_8UC3 BGR (alpha and
/// palettes resolved, 16-bit reduced to the high byte). Empty Mat and `error` set on failure.
/// With `expected` (not empty), a header of any other size is refused before a pixel is
/// allocated ("100000x100000, expected 640x480"); without it, one above kMaxImagePixels is.
/// `header_size`, if given, gets the size the header claims (0x0 when no header was read).
cv::Mat read_png(const std::filesystem::path& file, std::string* error = nullptr,
                 cv::Size expected = {}, cv::Size* header_size = nullptr);

/// What is wrong with an image file's claimed size: "100000x100000, expected 640x480",
/// "100000x100000 is larger than 64 Mpx" (no expectation), or "" when it fits.
std::string image_size_problem(cv::Size claimed, cv::Size expected);

}  // namespace vireo::io
