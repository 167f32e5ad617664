#include "io/sequence_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <system_error>
#include <vector>

#include "io/dataset.h"
#include "io/jpeg.h"
#include "io/png.h"

namespace vireo::io {

using sensor::CameraInfo;
namespace {

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

base::Result<int, std::string> import_sequence(const SequenceImport& in) {
  if (!(in.rate_hz > 0) || !std::isfinite(in.rate_hz)) {
    return "--rate: " + std::to_string(in.rate_hz) + " Hz is not a frame rate";
  }
  std::error_code ec;
  if (!fs::is_directory(in.frames_dir, ec)) return in.frames_dir.string() + ": not a folder";
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(in.frames_dir, ec)) {
    const std::string ext = lower_extension(e.path());
    if (e.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png")) {
      frames.push_back(e.path());
    }
  }
  if (ec) return in.frames_dir.string() + ": " + ec.message();
  if (frames.empty()) return in.frames_dir.string() + ": no .jpg, .jpeg or .png frames";
  std::sort(frames.begin(), frames.end());

  std::string why;
  const fs::path& first = frames.front();
  const cv::Mat image =
      lower_extension(first) == ".png" ? read_png(first, &why) : read_jpeg(first, &why);
  if (image.empty()) return first.string() + ": " + why;

  const fs::path cam_dir = in.out_dir / "mav0" / in.camera;
  if (fs::exists(in.out_dir / "mav0", ec)) {
    return (in.out_dir / "mav0").string() + ": exists already";
  }
  fs::create_directories(cam_dir / "data", ec);
  if (ec) return (cam_dir / "data").string() + ": " + ec.message();

  CameraInfo cam;
  cam.name = in.camera;
  cam.model = CameraInfo::Model::pinhole;
  cam.width = image.cols;
  cam.height = image.rows;
  cam.rate_hz = in.rate_hz;
  cam.intrinsics = {static_cast<double>(image.cols), static_cast<double>(image.cols),
                    (image.cols - 1) / 2.0, (image.rows - 1) / 2.0};
  cam.comment =
      in.camera + " from the image sequence " + in.frames_dir.string() +
      "; no calibration published: intrinsics nominal (fu = fv = width), no pan-tilt mount";
  {
    std::ofstream yaml(cam_dir / "sensor.yaml");
    yaml << sensor_yaml(cam) << '\n';
    if (!yaml) return (cam_dir / "sensor.yaml").string() + ": cannot write";
  }
  std::ofstream csv(cam_dir / "data.csv");
  csv << kCameraCsvHeader << '\n';
  const double period_ns = 1e9 / in.rate_hz;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto stamp = static_cast<std::int64_t>(std::llround(static_cast<double>(i) * period_ns));
    const std::string name = std::to_string(stamp) + lower_extension(frames[i]);
    const fs::path link = cam_dir / "data" / name;
    fs::create_symlink(fs::absolute(frames[i]), link, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(frames[i], link, ec);
      if (ec) return link.string() + ": " + ec.message();
    }
    csv << stamp << ',' << name << '\n';
  }
  if (!csv) return (cam_dir / "data.csv").string() + ": cannot write";
  return static_cast<int>(frames.size());
}

}  // namespace vireo::io
