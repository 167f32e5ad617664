/// @file
/// The interface of the video-capture plugin (libvireo_io_video.so): cv::VideoCapture behind a
/// small C table, loaded with dlopen only when a V4L2 device or a video file is opened. OpenCV's
/// videoio drags in imgcodecs, FFmpeg, GStreamer and GDAL (about 45 MB of resident pages); an agent
/// flying the simulator or replaying a dataset does not pay for them.
#pragma once

#include <opencv2/core/mat.hpp>

extern "C" {

struct VireoVideoApi {
  int version;  ///< kVireoVideoApiVersion
  /// Opens a device (`device` != 0, V4L2) or a file; nullptr on failure.
  void* (*open)(const char* target, int device, int* width, int* height, double* fps);
  /// The next frame into `out`; its position in ms (files) into `pos_ms`. 0 at the end.
  int (*read)(void* capture, cv::Mat* out, double* pos_ms);
  void (*close)(void* capture);
};

/// The plugin's one exported symbol.
const VireoVideoApi* vireo_video_api();
}

inline constexpr int kVireoVideoApiVersion = 1;
