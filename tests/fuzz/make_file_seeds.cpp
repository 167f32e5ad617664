// vireo-fuzz-file-seeds DIR: the seed corpora of the file-reader fuzz targets, from real files:
// the controllers in resources/controllers and the other tools' files in tests/fuzzy/data, their
// rules one per file, the scenarios in resources/scenarios, and a dataset the simulator records
// (its sensor.yaml files and CSV files, and small crops of its frames as PNG and JPEG), and small
// flight logs from the MCAP writer.
//   DIR/{json,fll,fis,rule,sensor_yaml,scenario,png,jpeg,dataset_csv,mcap}/
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "flightlog/writer.h"
#include "fuzzy/rule_text.h"
#include "fuzzy_io/formats.h"
#include "io/dataset.h"
#include "io/jpeg.h"
#include "io/sources.h"
#include "sim/source.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
}

int rule_seeds(const fs::path& out, const fuzzy::Definition& d, const std::string& stem) {
  int n = 0;
  for (const auto& r : fuzzy::all_rules(d)) {
    put(out / "rule" / (stem + "-" + std::to_string(n++) + ".txt"), fuzzy::format_rule(r));
  }
  return n;
}

// A short simulated flight recorded as a dataset, then spread over the corpora.
bool dataset_seeds(const fs::path& out) {
  auto scenario = sim::load_scenario("manual", VIREO_SCENARIO_DIR);
  if (!scenario.ok()) return false;
  sim::SimulatorOptions o;
  o.duration_s = 0.2;
  sim::SimulatorSource source(*scenario, o);
  const fs::path dir = out / "recorded";
  fs::remove_all(dir);
  auto writer = io::DatasetWriter::create(dir, source.cameras());
  if (!writer.ok()) return false;
  int frames = 0;
  while (auto e = source.next()) {
    // Small crops of real frames: libFuzzer mutates inputs up to -max_len (64 KiB) well.
    if (auto* f = std::get_if<sensor::Frame>(&*e); f && frames < 4) {
      const cv::Mat crop = f->image(cv::Rect(0, 0, 48, 36)).clone();
      const std::string stem = f->camera + "-" + std::to_string(frames++);
      std::vector<std::uint8_t> bytes;
      if (io::encode_jpeg(crop, 80, bytes).empty()) {
        put(out / "jpeg" / (stem + ".jpg"), std::string(bytes.begin(), bytes.end()));
      }
      const fs::path png = out / "png" / (stem + ".png");
      fs::create_directories(png.parent_path());
      (void)io::write_png(png, crop);
    }
    if ((*writer)->write(*e)) return false;
  }
  if ((*writer)->close()) return false;
  // The CSV target's first byte picks the file (fuzz/io_fuzz.cpp's order).
  const char* const csvs[] = {"cam_omni/data.csv", "state_groundtruth_estimate0/data.csv",
                              "state_onboard0/data.csv", "pantilt0/data.csv", "gps0/data.csv"};
  for (int i = 0; i < 5; ++i) {
    const fs::path f = dir / "mav0" / csvs[i];
    if (fs::exists(f)) put(out / "dataset_csv" / std::to_string(i), char(i) + slurp(f));
  }
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename() == "sensor.yaml") {
      put(out / "sensor_yaml" / (e.path().parent_path().filename().string() + ".yaml"),
          slurp(e.path()));
    }
  }
  fs::remove_all(dir);
  return frames > 0;
}

// Small flight logs from the writer: zstd and stored chunks, two channels, an attachment and
// metadata, so that every record type is in the corpus.
void mcap_seeds(const fs::path& out) {
  for (const bool compress : {true, false}) {
    flightlog::Bytes file;
    flightlog::WriterOptions o;
    o.compress = compress;
    flightlog::Writer w(flightlog::vector_sink(file), o);
    const std::string schema = R"({"type":"object","properties":{"x_m":{"type":"number"}}})";
    const auto sid =
        w.add_schema("vireo.Test", "jsonschema", flightlog::Bytes(schema.begin(), schema.end()));
    const auto a = w.add_channel("/a", "json", sid, {{"unit", "m"}});
    const auto b = w.add_channel("/b", "json", sid);
    for (std::uint32_t i = 0; i < 12; ++i) {
      const std::string json = "{\"x_m\":" + std::to_string(i) + "}";
      w.write_message({i % 3 ? a : b, i, 1'000'000'000ull + i * 200'000'000ull, 0,
                       flightlog::Bytes(json.begin(), json.end())});
    }
    w.write_attachment({1'500'000'000ull, 0, "pan.json", "application/json", {'{', '}'}, 0});
    w.write_metadata({"vireo", {{"agent_version", "0.1.0"}}});
    w.finish();
    put(out / "mcap" / (compress ? "zstd.mcap" : "stored.mcap"),
        std::string(file.begin(), file.end()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vireo-fuzz-file-seeds DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  int rules = 0;
  for (const auto& e : fs::directory_iterator(VIREO_CONTROLLERS_DIR)) {
    const std::string text = slurp(e.path());
    put(out / "json" / e.path().filename(), text);
    if (auto d = fuzzy_io::from_json(text); d.ok()) {
      rules += rule_seeds(out, *d, e.path().stem().string());
      if (auto fll = fuzzy_io::to_fll(*d); fll.ok()) {
        put(out / "fll" / (e.path().stem().string() + ".fll"), fll->text);
      }
      if (auto fis = fuzzy_io::to_fis(*d); fis.ok()) {
        put(out / "fis" / (e.path().stem().string() + ".fis"), fis->text);
      }
    }
  }
  for (const auto& e : fs::directory_iterator(VIREO_FUZZY_DATA_DIR)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".fll" || ext == ".fis")
      put(out / ext.substr(1) / e.path().filename(), slurp(e.path()));
  }
  for (const auto& e : fs::directory_iterator(VIREO_SCENARIO_DIR)) {
    put(out / "scenario" / e.path().filename(), slurp(e.path()));
  }
  mcap_seeds(out);
  if (rules == 0 || !dataset_seeds(out)) {
    std::fprintf(stderr, "vireo-fuzz-file-seeds: could not make every corpus in %s\n", argv[1]);
    return 1;
  }
  std::printf("vireo-fuzz-file-seeds: corpora in %s (%d rules)\n", argv[1], rules);
  return 0;
}
