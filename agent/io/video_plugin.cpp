// libvireo_io_video.so: cv::VideoCapture for io::VideoSource (see video_plugin.h).
#include "io/video_plugin.h"

#include <opencv2/videoio.hpp>

namespace {

void* open_capture(const char* target, int device, int* width, int* height, double* fps) {
  auto* cap = new cv::VideoCapture();
  const bool ok = device ? cap->open(target, cv::CAP_V4L2) : cap->open(target);
  if (!ok || !cap->isOpened()) {
    delete cap;
    return nullptr;
  }
  *width = static_cast<int>(cap->get(cv::CAP_PROP_FRAME_WIDTH));
  *height = static_cast<int>(cap->get(cv::CAP_PROP_FRAME_HEIGHT));
  *fps = cap->get(cv::CAP_PROP_FPS);
  return cap;
}

int read_frame(void* capture, cv::Mat* out, double* pos_ms) {
  auto* cap = static_cast<cv::VideoCapture*>(capture);
  if (!cap->read(*out) || out->empty()) return 0;
  *pos_ms = cap->get(cv::CAP_PROP_POS_MSEC);
  return 1;
}

void close_capture(void* capture) {
  delete static_cast<cv::VideoCapture*>(capture);
}

const VireoVideoApi kApi{kVireoVideoApiVersion, open_capture, read_frame, close_capture};

}  // namespace

extern "C" const VireoVideoApi* vireo_video_api() {
  return &kApi;
}
