#include "io/jpeg.h"

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <jpeglib.h>

#include "io/png.h"

namespace vireo::io {
namespace {

// libjpeg reports errors by calling error_exit, which must not return: jump back out instead.
struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_error(j_common_ptr info) {
  auto* e = reinterpret_cast<ErrorManager*>(info->err);
  (*info->err->format_message)(info, e->message);
  std::longjmp(e->jump, 1);
}

}  // namespace

std::string encode_jpeg(const cv::Mat& image, int quality, std::vector<std::uint8_t>& out) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return "jpeg: needs an 8-bit grey or BGR image";
  }
  jpeg_compress_struct c{};
  ErrorManager err{};
  c.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  // Everything setjmp can return to is plain data or freed below (no C++ objects in between).
  if (setjmp(err.jump)) {
    jpeg_destroy_compress(&c);
    std::free(buffer);
    return std::string("jpeg: ") + err.message;
  }
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, &buffer, &size);
  c.image_width = static_cast<JDIMENSION>(image.cols);
  c.image_height = static_cast<JDIMENSION>(image.rows);
  c.input_components = image.channels();
  c.in_color_space = image.channels() == 3 ? JCS_EXT_BGR : JCS_GRAYSCALE;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr<std::uint8_t>(static_cast<int>(c.next_scanline)));
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  out.assign(buffer, buffer + size);
  std::free(buffer);
  return {};
}

namespace {

/// One pass of the decoder: reads the header into `h`, and with `data` also decodes the image
/// into it (rows `step` bytes apart, in the layout `h` gave). It runs twice: for the header,
/// then -- once the caller has checked the size and allocated the cv::Mat between the two --
/// for the pixels. Between setjmp and a longjmp from libjpeg only plain data is touched (a C++
/// object changed there would be left indeterminate).
struct Header {
  int width = 0, height = 0, channels = 0;
};

std::string run_decoder(const std::vector<unsigned char>& bytes, Header* h, unsigned char* data,
                        std::size_t step) {
  jpeg_decompress_struct d{};
  ErrorManager err{};
  d.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&d);
    return std::string("jpeg: ") + err.message;
  }
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&d, TRUE);
  if (data == nullptr) {
    h->width = static_cast<int>(d.image_width);
    h->height = static_cast<int>(d.image_height);
    h->channels = d.num_components == 1 ? 1 : 3;
  } else {
    d.out_color_space = h->channels == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
    jpeg_start_decompress(&d);
    while (d.output_scanline < d.output_height) {
      JSAMPROW row = data + step * d.output_scanline;
      jpeg_read_scanlines(&d, &row, 1);
    }
    jpeg_finish_decompress(&d);
  }
  jpeg_destroy_decompress(&d);
  return {};
}

}  // namespace

cv::Mat read_jpeg(const std::filesystem::path& file, std::string* error, cv::Size expected,
                  cv::Size* header_size) {
  if (header_size) *header_size = {};
  auto fail = [error](std::string why) {
    if (error) *error = std::move(why);
    return cv::Mat();
  };
  std::ifstream in(file, std::ios::binary);
  if (!in) return fail("cannot open");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (bytes.empty()) return fail("empty file");
  Header h;
  if (std::string why = run_decoder(bytes, &h, nullptr, 0); !why.empty()) return fail(why);
  // A header may claim up to 65500 x 65500: refuse a size other than the camera's (or, with
  // none given, what no camera of ours gives) before allocating it.
  const cv::Size claimed(h.width, h.height);
  if (header_size) *header_size = claimed;
  if (std::string problem = image_size_problem(claimed, expected); !problem.empty()) {
    return fail("jpeg: " + problem);
  }
  cv::Mat image(h.height, h.width, h.channels == 1 ? CV_8UC1 : CV_8UC3);
  if (std::string why = run_decoder(bytes, &h, image.data, image.step); !why.empty()) {
    return fail(why);
  }
  return image;
}

}  // namespace vireo::io
