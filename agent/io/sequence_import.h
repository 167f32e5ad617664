/// @file
/// An image sequence as an ASL dataset (design.md §3.2) with one camera, so that benchmark video
/// (UAV123, OTB: a folder of numbered JPEG frames) replays through `vireo-agent --source
/// dataset:DIR` like any recording. The frames are linked, not copied (a symbolic link to each
/// file; a copy where the file system has no links), and stamped at the given rate from 0.
///
/// The camera's sensor.yaml: a pinhole of the frames' size. Such sequences publish no
/// calibration, so the intrinsics are nominal (fu = fv = the width, the centre in the middle),
/// the comment says so, and there is no pan-tilt mount: the agent tracks without servoing.
#pragma once

#include <filesystem>
#include <string>

#include "base/result.h"

namespace vireo::io {

struct SequenceImport {
  std::filesystem::path frames_dir;  ///< the frames, in name order (.jpg, .jpeg, .png)
  std::filesystem::path out_dir;     ///< must not hold a mav0 folder yet
  std::string camera = "cam_track";
  double rate_hz = 10;  ///< UAV123@10fps
};

/// Writes the dataset; returns the number of frames, or what went wrong (names the file).
base::Result<int, std::string> import_sequence(const SequenceImport& import);

}  // namespace vireo::io
