#include "io/png.h"

#include <png.h>
#include <zlib.h>

#include <cstdio>
#include <vector>

namespace vireo::io {

namespace {

struct File {
  std::FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};

void on_error(png_structp png, png_const_charp message) {
  auto* reason = static_cast<std::string*>(png_get_error_ptr(png));
  if (reason) *reason = message;
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// The setjmp frames below hold only trivial locals; everything with a destructor belongs to the
// callers and is reached through references (libpng reports errors by longjmp).
bool encode(std::FILE* f, const cv::Mat& image, int color, const PngOptions& o,
            std::vector<png_bytep>& rows, std::string& reason) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &reason, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_compression_level(png, o.compression);
  if (o.rle) png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), 8, color, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (image.channels() >= 3) png_set_bgr(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool decode(std::FILE* f, cv::Mat& image, std::vector<png_bytep>& rows, std::string& reason,
            cv::Size expected, cv::Size* header_size) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &reason, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  // libpng's own limit is 1,000,000 a side, so these fit an int; the pixels are not yet
  // allocated, and are not if the claim is wrong.
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const cv::Size claimed(static_cast<int>(w), static_cast<int>(h));
  if (header_size) *header_size = claimed;
  reason = image_size_problem(claimed, expected);  // no local string in this setjmp frame
  if (!reason.empty()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (depth == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  png_set_strip_alpha(png);
  const bool grey = color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA;
  if (!grey) png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  if (channels != 1 && channels != 3) {
    reason = "unsupported PNG layout";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  image.create(static_cast<int>(h), static_cast<int>(w), channels == 1 ? CV_8UC1 : CV_8UC3);
  rows.resize(h);
  for (png_uint_32 r = 0; r < h; ++r) rows[r] = image.ptr<png_byte>(static_cast<int>(r));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

std::string image_size_problem(cv::Size claimed, cv::Size expected) {
  const auto text = [](cv::Size s) {
    return std::to_string(s.width) + "x" + std::to_string(s.height);
  };
  if (!expected.empty()) {
    return claimed == expected ? std::string() : text(claimed) + ", expected " + text(expected);
  }
  if (static_cast<double>(claimed.width) * claimed.height > kMaxImagePixels) {
    return text(claimed) + " is larger than 64 Mpx";
  }
  return {};
}

std::string write_png(const std::filesystem::path& file, const cv::Mat& image,
                      const PngOptions& options) {
  int color = 0;
  switch (image.type()) {
    case CV_8UC1:
      color = PNG_COLOR_TYPE_GRAY;
      break;
    case CV_8UC3:
      color = PNG_COLOR_TYPE_RGB;
      break;
    case CV_8UC4:
      color = PNG_COLOR_TYPE_RGB_ALPHA;
      break;
    default:
      return "unsupported image type for PNG (8-bit grey, BGR or BGRA only)";
  }
  File out;
  out.f = std::fopen(file.c_str(), "wb");
  if (!out.f) return "cannot create the file";
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) rows[r] = const_cast<png_bytep>(image.ptr<png_byte>(r));
  std::string reason = "libpng failed";
  if (!encode(out.f, image, color, options, rows, reason)) return reason;
  if (std::fflush(out.f) != 0) return "write failed";
  return {};
}

cv::Mat read_png(const std::filesystem::path& file, std::string* error, cv::Size expected,
                 cv::Size* header_size) {
  if (header_size) *header_size = {};
  File in;
  in.f = std::fopen(file.c_str(), "rb");
  std::string reason;
  png_byte sig[8];
  if (!in.f) {
    reason = "cannot open";
  } else if (std::fread(sig, 1, 8, in.f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    reason = "not a PNG file";
  } else {
    cv::Mat image;
    std::vector<png_bytep> rows;
    reason = "libpng failed";
    if (decode(in.f, image, rows, reason, expected, header_size)) return image;
  }
  if (error) *error = reason;
  return {};
}

}  // namespace vireo::io
