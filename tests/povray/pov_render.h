/// @file
/// Running POV-Ray: the world's texture files, animations rendered by parallel povray processes,
/// and a small child-process helper the tests share. Files and processes live here, the scene
/// text in pov_scene.h.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "povray/pov_scene.h"

namespace vireo::povray {

namespace fs = std::filesystem;

/// Runs argv[0] (looked up in PATH) in `cwd` with stdout and stderr appended to `log_file`;
/// returns the exit code (128 + signal when killed), or nullopt when it could not start.
std::optional<int> run_process(const std::vector<std::string>& argv, const fs::path& cwd,
                               const fs::path& log_file);

/// The povray executable in PATH, or nullopt.
std::optional<fs::path> find_povray();

/// Copies Debian opencv-doc's aerial photographs aero1.jpg and aero3.jpg (plain or .jpg.gz) from
/// `photo_dir` into `dir` as the PNGs `WorldAssets` names, cropped to their lower 640 x 360 (the
/// tops are oblique haze and water, not ground seen from above). Returns the reason on failure.
std::optional<std::string> write_world_assets(const fs::path& photo_dir, const fs::path& dir,
                                              const WorldAssets& assets);

struct RenderOptions {
  int jobs = 2;         ///< povray processes at once, one thread each
  int quality = 9;      ///< +Q
  int supersample = 1;  ///< render S x S times the pixels and average blocks (a sensor's area)
  double antialias_threshold = 0;  ///< > 0: POV-Ray's adaptive anti-aliasing (+A, +AM2, +R2)
};

/// Renders `scene` (an animation_pov text, frames 0..frames-1) at (width, height) times the
/// supersampling into `work_dir`; `name` prefixes its files. On success `files` lists each
/// frame's PNG in frame order; otherwise `error` has the reason and the tail of povray's log.
struct RenderResult {
  std::vector<fs::path> files;
  std::string error;
};
RenderResult render_animation(const std::string& scene, int frames, int width, int height,
                              const fs::path& work_dir, const std::string& name,
                              const RenderOptions& options);

/// A rendered frame as the camera's BGR image: S x S blocks averaged (empty on failure, `error`
/// says why).
cv::Mat load_frame(const fs::path& file, int supersample, std::string* error);

}  // namespace vireo::povray
