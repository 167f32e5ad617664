// vireo-povray-dataset: re-renders a dataset's cameras with POV-Ray 3.7 (a third-party ray
// tracer) at the dataset's truth poses. The flight, the IMU/EKF state and every other stream are
// copied unchanged; only cam_omni (a physical parabolic mirror, xi = 1) and cam_left/cam_right
// (two perspective cameras) are new. See docs/other-renderer.md.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "io/dataset.h"
#include "io/png.h"
#include "povray/pov_render.h"
#include "povray/pov_scene.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;

struct Options {
  fs::path in, out, photos = "/usr/share/doc/opencv-doc/examples/data";
  std::string cameras = "omni,stereo";
  int max_frames = 0;     // per camera; 0 = all
  double duration_s = 0;  // from the camera's first frame; 0 = all
  bool keep_work = false;
  povray::RenderOptions omni, stereo;
  double stereo_hfov_deg = 62;
};

struct CameraJob {
  std::string name;              // output folder
  const sensor::CameraInfo* in;  // the recorded camera whose stamps and mount are used
  int in_index;
};

// The stamps of the frames to render: the recorded camera's, limited by the options.
std::vector<std::int64_t> stamps_of(const io::DatasetReader& data, int index, const Options& o) {
  std::vector<std::int64_t> stamps;
  const auto& frames = data.frames(index);
  for (const io::FrameRecord& r : frames) {
    if (o.max_frames > 0 && static_cast<int>(stamps.size()) >= o.max_frames) break;
    if (o.duration_s > 0 && r.stamp_ns - frames.front().stamp_ns >= o.duration_s * 1e9) break;
    stamps.push_back(r.stamp_ns);
  }
  return stamps;
}

std::optional<std::string> write_camera(const fs::path& mav0, const sensor::CameraInfo& info,
                                        const std::vector<std::int64_t>& stamps,
                                        const povray::RenderResult& rendered, int supersample) {
  const fs::path folder = mav0 / info.name;
  fs::create_directories(folder / "data");
  {
    std::ofstream yaml(folder / "sensor.yaml");
    yaml << io::sensor_yaml(info);
    if (!yaml) return (folder / "sensor.yaml").string() + ": cannot write";
  }
  if (!info.mask.empty()) {
    const std::string failed = io::write_png(folder / "mask.png", info.mask);
    if (!failed.empty()) return (folder / "mask.png").string() + ": " + failed;
  }
  std::ofstream csv(folder / "data.csv");
  csv << io::kCameraCsvHeader << "\n";
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    std::string error;
    const cv::Mat image = povray::load_frame(rendered.files[k], supersample, &error);
    if (image.empty()) return rendered.files[k].string() + ": " + error;
    const std::string file = std::to_string(stamps[k]) + ".png";
    const std::string failed = io::write_png(folder / "data" / file, image);
    if (!failed.empty()) return (folder / "data" / file).string() + ": " + failed;
    csv << stamps[k] << "," << file << "\n";
    fs::remove(rendered.files[k]);
  }
  if (!csv) return (folder / "data.csv").string() + ": cannot write";
  return std::nullopt;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "vireo-povray-dataset: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "vireo-povray-dataset: re-render a dataset's omni and stereo cameras with POV-Ray 3.7 at "
      "its truth poses (docs/other-renderer.md)");
  app.set_version_flag("--version", std::string("vireo-povray-dataset ") + VIREO_VERSION);
  Options o;
  app.add_option("--in", o.in, "the recorded dataset (ASL/EuRoC layout, with truth)")->required();
  app.add_option("--out", o.out, "the new dataset (must not hold a mav0 folder)")->required();
  app.add_option("--cameras", o.cameras, "omni, stereo or omni,stereo")
      ->check(CLI::IsMember({"omni", "stereo", "omni,stereo", "stereo,omni"}));
  app.add_option("--max-frames", o.max_frames, "render at most N frames per camera (0 = all)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o.duration_s, "render the first S seconds of each camera")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--jobs", o.omni.jobs, "povray processes at once (one thread each)")
      ->check(CLI::Range(1, 64));
  app.add_option("--quality", o.omni.quality, "POV-Ray +Q quality 0..11")->check(CLI::Range(0, 11));
  app.add_option("--omni-supersample", o.omni.supersample,
                 "render the omni camera at N x N samples a pixel")
      ->check(CLI::Range(1, 4));
  app.add_option("--stereo-supersample", o.stereo.supersample,
                 "render the stereo pair at N x N samples a pixel")
      ->check(CLI::Range(1, 4));
  app.add_option("--antialias", o.omni.antialias_threshold,
                 "POV-Ray adaptive anti-aliasing threshold (+A, +AM2 +R2); 0 = off")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stereo-hfov", o.stereo_hfov_deg, "the stereo cameras' horizontal FOV, deg")
      ->check(CLI::Range(20.0, 120.0));
  app.add_option("--photos", o.photos, "where aero1.jpg and aero3.jpg (or .jpg.gz) are");
  app.add_flag("--keep-work", o.keep_work, "keep the .pov scenes and logs in OUT/povray-work");
  o.stereo.supersample = 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  o.stereo.jobs = o.omni.jobs;
  o.stereo.quality = o.omni.quality;
  o.stereo.antialias_threshold = o.omni.antialias_threshold;

  auto data = io::DatasetReader::open(o.in);
  if (!data) return fail(data.error());
  if (data->truth().empty()) {
    return fail(o.in.string() + ": no state_groundtruth_estimate0 (the poses to render at)");
  }
  const bool want_omni = o.cameras.find("omni") != std::string::npos;
  const bool want_stereo = o.cameras.find("stereo") != std::string::npos;
  const auto& cams = data->cameras();
  const int omni_index = sensor::camera_index(cams, "cam_omni");
  const int left_index = sensor::camera_index(cams, "cam_left");
  const int right_index = sensor::camera_index(cams, "cam_right");
  if (want_omni && omni_index < 0) return fail(o.in.string() + ": no cam_omni to take stamps from");
  if (want_stereo && (left_index < 0 || right_index < 0)) {
    return fail(o.in.string() + ": no cam_left and cam_right to take stamps from");
  }

  const fs::path mav0 = o.out / "mav0";
  if (fs::exists(mav0)) return fail(mav0.string() + ": exists (write to a new directory)");
  fs::create_directories(mav0);
  // Every non-camera stream is copied byte for byte: the flight stays the simulator's.
  std::set<std::string> camera_folders;
  for (const sensor::CameraInfo& c : cams) camera_folders.insert(c.name);
  for (const auto& entry : fs::directory_iterator(o.in / "mav0")) {
    if (!entry.is_directory() || camera_folders.count(entry.path().filename().string())) continue;
    fs::copy(entry.path(), mav0 / entry.path().filename(), fs::copy_options::recursive);
  }
  const fs::path work = o.out / "povray-work";
  fs::create_directories(work);
  const povray::WorldAssets assets;
  if (auto failed = povray::write_world_assets(o.photos, work, assets)) return fail(*failed);
  {
    std::ofstream inc(work / "world.inc");
    inc << povray::world_inc(assets);
  }

  const auto& truth = data->truth();
  auto render = [&](const sensor::CameraInfo& info, const std::vector<std::int64_t>& stamps,
                    const std::vector<povray::PovView>& views,
                    const povray::RenderOptions& ro) -> std::optional<std::string> {
    const auto t0 = std::chrono::steady_clock::now();
    const povray::RenderResult r = povray::render_animation(
        povray::animation_pov(views, "world.inc"), static_cast<int>(stamps.size()), info.width,
        info.height, work, info.name, ro);
    if (!r.error.empty()) return r.error;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "%s: %zu frames %dx%d (x%d supersampled) in %.1f s wall with %d jobs: "
        "%.2f s a frame per job\n",
        info.name.c_str(), stamps.size(), info.width, info.height, ro.supersample, s, ro.jobs,
        s * ro.jobs / static_cast<double>(stamps.size()));
    std::fflush(stdout);
    return write_camera(mav0, info, stamps, r, ro.supersample);
  };

  if (want_omni) {
    const sensor::CameraInfo& recorded = cams[omni_index];
    const povray::ParabolicOmni mirror;
    const sensor::CameraInfo info = mirror.camera_info(recorded.body_T_sensor, recorded.rate_hz);
    const std::vector<std::int64_t> stamps = stamps_of(*data, omni_index, o);
    std::vector<povray::PovView> views;
    for (std::int64_t t : stamps) {
      views.push_back(mirror.view(povray::world_T_body_at(truth, t) * recorded.body_T_sensor));
    }
    if (auto failed = render(info, stamps, views, o.omni)) return fail(*failed);
  }
  if (want_stereo) {
    const povray::PovPinhole lens =
        povray::PovPinhole::from_hfov(320, 240, o.stereo_hfov_deg * geometry::kPi / 180);
    for (int index : {left_index, right_index}) {
      const sensor::CameraInfo& recorded = cams[index];
      const sensor::CameraInfo info =
          lens.camera_info(recorded.name, recorded.body_T_sensor, recorded.rate_hz);
      const std::vector<std::int64_t> stamps = stamps_of(*data, index, o);
      std::vector<povray::PovView> views;
      for (std::int64_t t : stamps) {
        views.push_back(lens.view(povray::world_T_body_at(truth, t) * recorded.body_T_sensor,
                                  o.stereo.supersample));
      }
      if (auto failed = render(info, stamps, views, o.stereo)) return fail(*failed);
    }
  }
  if (!o.keep_work) fs::remove_all(work);
  std::printf("wrote %s\n", o.out.string().c_str());
  return 0;
}
