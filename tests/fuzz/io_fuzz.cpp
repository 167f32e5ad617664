// libFuzzer targets for the dataset readers (one binary per input, chosen at compile time by
// VIREO_FUZZ_INPUT): sensor.yaml text, a scenario's YAML, a PNG frame, a JPEG frame, and a
// dataset whose CSV files are the input (a valid one-camera dataset around it; the first byte
// picks which CSV).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_file.h"
#include "io/dataset.h"
#include "io/jpeg.h"
#include "io/png.h"
#include "sim/scenario.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;

[[maybe_unused]] void dataset_with_csv(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return;
  static const char* const kFiles[] = {"cam0/data.csv", "state_groundtruth_estimate0/data.csv",
                                       "state_onboard0/data.csv", "pantilt0/data.csv",
                                       "gps0/data.csv"};
  const fs::path dir = fuzz::scratch_dir() / "dataset";
  fs::remove_all(dir);
  const fs::path mav = dir / "mav0";
  fs::create_directories(mav / "cam0" / "data");
  sensor::CameraInfo cam;
  cam.name = "cam0";
  cam.width = 8;
  cam.height = 6;
  cam.rate_hz = 15;
  {
    std::ofstream(mav / "cam0" / "sensor.yaml") << io::sensor_yaml(cam);
    std::ofstream(mav / "cam0" / "data.csv") << io::kCameraCsvHeader << "\n1000,1000.png\n";
    io::write_png(mav / "cam0" / "data" / "1000.png", cv::Mat(6, 8, CV_8UC3, cv::Scalar::all(90)));
  }
  const fs::path target = mav / kFiles[data[0] % 5];
  fs::create_directories(target.parent_path());
  fuzz::write_bytes(target, data + 1, size - 1);
  auto reader = io::DatasetReader::open(dir);
  if (!reader.ok()) return;
  for (int i = 0; i < 64; ++i) {
    if (!reader->next()) break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#if VIREO_FUZZ_INPUT == 0
  (void)io::parse_sensor_yaml(fuzz::text_of(data, size), "sensor.yaml");
#elif VIREO_FUZZ_INPUT == 1
  (void)sim::parse_scenario(fuzz::text_of(data, size), "scenario.yaml");
#elif VIREO_FUZZ_INPUT == 2
  const fs::path file = fuzz::scratch_dir() / "frame.png";
  fuzz::write_bytes(file, data, size);
  (void)io::read_png(file);
#elif VIREO_FUZZ_INPUT == 3
  const fs::path file = fuzz::scratch_dir() / "frame.jpg";
  fuzz::write_bytes(file, data, size);
  (void)io::read_jpeg(file);
#else
  dataset_with_csv(data, size);
#endif
  return 0;
}
