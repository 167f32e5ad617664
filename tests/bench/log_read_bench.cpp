// vireo-log on a one-hour flight log written by the real recorder (issue 17's bars):
//   - info (summary, channels, events, controllers, metadata): <= 1 s;
//   - exporting the 50 Hz /vehicle_state channel as CSV: >= 1 M messages/s.
// The log: 50 Hz VehicleState, 30 Hz TrackingState, 10 Hz AttitudeEstimate, StereoEstimate and
// AgentHealth, 10 fps thumbnails (real JPEGs of a 320x240 image, ~12 KB), an event a minute and
// three controller files; written once into a temp file (about half a minute) and removed at
// exit.
// Also measured, to see where export's time goes: decompressing every chunk, and the CSV rows
// alone from messages already in memory; and both bars on the same hour written with the
// thumbnails in chunks of their own (the recorder change proposed in docs/vireo-log.md).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

#include "flightlog/writer.h"
#include "logjson/logjson.h"
#include "logread/csv_export.h"
#include "logread/events.h"
#include "logread/log.h"
#include "logread/mapped_file.h"
#include "logread/report.h"
#include "logread/summary.h"
#include "recorder/recorder.h"

namespace vireo::logread {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kStartNs = 1'766'361'600'000'000'000;
constexpr int kSeconds = 3600;
constexpr std::int64_t kMs = 1'000'000;

std::vector<std::vector<std::uint8_t>> jpegs() {
  std::vector<std::vector<std::uint8_t>> out;
  cv::RNG rng(7);
  for (int i = 0; i < 8; ++i) {
    cv::Mat texture(240, 320, CV_32FC3), img;
    rng.fill(texture, cv::RNG::NORMAL, cv::Scalar::all(128), cv::Scalar::all(70));
    cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.5);
    texture.convertTo(img, CV_8UC3);
    std::vector<std::uint8_t> jpeg;
    for (int quality = 50; quality <= 98 && jpeg.size() < 12'000; quality += 2) {
      cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
    }
    out.push_back(std::move(jpeg));
  }
  return out;
}

// Waits while the recorder's queue holds more than `ahead` items (it never blocks by design).
void pace(recorder::Recorder& rec, std::uint64_t recorded, std::uint64_t ahead) {
  for (;;) {
    const auto s = rec.stats();
    if (s.written + s.dropped_full + ahead >= recorded) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// The real recorder.
struct RecorderSink {
  std::unique_ptr<recorder::Recorder> rec;
  std::uint64_t recorded = 0;

  explicit RecorderSink(const fs::path& file) {
    recorder::RecorderOptions options;
    options.queue_capacity = 1 << 16;
    auto opened = recorder::Recorder::open(
        file, options, {{"agent_version", "bench"}, {"source", "sim:manual"}, {"seed", "1"}});
    if (!opened) throw std::runtime_error(opened.error());
    rec = std::move(*opened);
  }
  void record(std::string_view topic, std::int64_t t, const protocol::Message& m) {
    rec->record(topic, t, m);
    if (++recorded % 1000 == 0) pace(*rec, recorded, 2000);
  }
  void image(std::string_view topic, std::int64_t t, recorder::CompressedImage i) {
    rec->record_image(topic, t, std::move(i));
    ++recorded;
  }
  void event(std::int64_t t, recorder::LogEvent e) {
    rec->record_event(t, std::move(e));
    ++recorded;
  }
  void attach(const std::string& name, std::vector<std::uint8_t> data) {
    rec->attach(name, "application/json", kStartNs, std::move(data));
  }
  void close() {
    rec->close();
    if (rec->stats().dropped_full != 0) {
      std::fprintf(stderr, "log_read_bench: %llu messages dropped\n",
                   static_cast<unsigned long long>(rec->stats().dropped_full));
    }
  }
};

// The proposal measured: the same messages through flightlog::Writer, but the thumbnails (or
// every channel) held back and written in chunks of their own once a second, so that a channel's
// export skips the others (ChunkIndex.message_index_offsets says which channels a chunk holds).
template <bool kEveryChannelApart>
struct ChunksApartSink {
  std::FILE* out;
  flightlog::Writer writer;
  std::map<std::string, std::uint16_t, std::less<>> channels, schemas;
  std::map<std::uint16_t, std::uint32_t> sequence;
  std::map<std::uint16_t, std::vector<flightlog::Message>> held;  // per channel
  std::int64_t held_since = 0;

  explicit ChunksApartSink(const fs::path& file)
      : out(std::fopen(file.c_str(), "wb")),
        writer([this](std::span<const std::uint8_t> b) { std::fwrite(b.data(), 1, b.size(), out); },
               {.profile = "vireo"}) {
    writer.write_metadata({"vireo", {{"agent_version", "bench"}}});
  }
  std::uint16_t channel(std::string_view topic, const std::string& schema,
                        const logjson::Json& doc) {
    if (auto it = channels.find(topic); it != channels.end()) return it->second;
    auto s = schemas.find(schema);
    if (s == schemas.end()) {
      const std::string text = logjson::dump(doc);
      s = schemas
              .emplace(schema, writer.add_schema(schema, "jsonschema", {text.begin(), text.end()}))
              .first;
    }
    return channels
        .emplace(std::string(topic), writer.add_channel(std::string(topic), "json", s->second))
        .first->second;
  }
  flightlog::Message message(std::uint16_t id, std::int64_t t, const std::string& json) {
    const auto time = static_cast<std::uint64_t>(t);
    return {id, sequence[id]++, time, time, {json.begin(), json.end()}};
  }
  void record(std::string_view topic, std::int64_t t, const protocol::Message& m) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          const std::string name = "vireo." + std::string(protocol::to_string(T::kType));
          const auto id = channel(topic, name, logjson::json_schema<T>(name, "bench"));
          write(id, t, logjson::dump(logjson::to_json(v)), kEveryChannelApart);
        },
        m);
  }
  void image(std::string_view topic, std::int64_t t, recorder::CompressedImage i) {
    const auto id = channel(topic, std::string(recorder::kCompressedImageSchema),
                            recorder::compressed_image_schema());
    write(id, t, logjson::dump(recorder::to_json(i, t)), true);
  }
  void write(std::uint16_t id, std::int64_t t, const std::string& json, bool apart) {
    if (!apart) return writer.write_message(message(id, t, json));
    if (held_since == 0) held_since = t;
    held[id].push_back(message(id, t, json));
    if (t - held_since >= 1'000'000'000) flush();
  }
  void flush() {
    for (auto& [id, messages] : held) {
      writer.close_chunk();
      for (const auto& m : messages) writer.write_message(m);
      writer.close_chunk();
    }
    held.clear();
    held_since = 0;
  }
  void event(std::int64_t t, recorder::LogEvent e) {
    const auto id = channel(recorder::kEventsTopic, "vireo.event",
                            logjson::json_schema<recorder::LogEvent>("vireo.event", "bench"));
    writer.write_message(message(id, t, logjson::dump(logjson::to_json(e))));
  }
  void attach(const std::string& name, std::vector<std::uint8_t> data) {
    writer.write_attachment({kStartNs, kStartNs, name, "application/json", std::move(data), 0});
  }
  void close() {
    flush();
    writer.finish();
    std::fclose(out);
  }
};

struct HourLog {
  fs::path file;
  std::uint64_t vehicle_states = 0;
  std::size_t jpeg_bytes = 0;

  template <class Sink>
  explicit HourLog(std::string_view name, Sink*)
      : file(fs::temp_directory_path() /
             ("vireo-log-bench-" + std::to_string(getpid()) + "-" + std::string(name) + ".mcap")) {
    Sink sink(file);
    const auto images = jpegs();
    for (const auto& j : images) jpeg_bytes += j.size();
    jpeg_bytes /= images.size();
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1, 1);
    for (const char* slot : {"pan", "tilt", "heading"}) {
      sink.attach("controllers/" + std::string(slot) + ".v1.json",
                  std::vector<std::uint8_t>(3000, '{'));
    }
    // 10 ms ticks: 50 Hz every 2nd, 30 Hz on 3 of every 10, 10 Hz every 10th.
    for (std::int64_t tick = 0; tick < kSeconds * 100; ++tick) {
      const std::int64_t t = kStartNs + tick * 10 * kMs + 1;
      if (tick % 2 == 0) {
        protocol::VehicleState v;
        v.stamp_ns = t;
        v.onboard.valid = v.truth.valid = 1;
        for (float* f : {&v.onboard.roll_rad, &v.onboard.pitch_rad, &v.onboard.yaw_rad,
                         &v.onboard.north_m, &v.onboard.east_m, &v.onboard.down_m,
                         &v.onboard.vn_mps, &v.onboard.ve_mps, &v.onboard.vd_mps, &v.truth.roll_rad,
                         &v.truth.pitch_rad, &v.truth.yaw_rad, &v.pan_rad, &v.tilt_rad}) {
          *f = u(rng);
        }
        v.pan_cmd = 128;
        sink.record("/vehicle_state", t, v);
        ++vehicle_states;
      }
      if (tick % 10 == 0 || tick % 10 == 3 || tick % 10 == 7) {
        protocol::TrackingState s;
        s.stamp_ns = t;
        s.state = 1;
        s.u_px = 320 + 50 * u(rng);
        s.v_px = 240 + 50 * u(rng);
        s.match_score = u(rng);
        s.pan_rules = {0, 12, 255, 40, 0, 0, 9};
        sink.record("/tracking_state", t, s);
      }
      if (tick % 10 == 5) {
        protocol::AttitudeEstimate a;
        a.stamp_ns = t;
        a.valid = 1;
        a.roll_rad = u(rng);
        a.skyline.assign(16, protocol::PixelPoint{});
        sink.record("/attitude_estimate", t, a);
        protocol::StereoEstimate st;
        st.stamp_ns = t;
        st.height_m = 20 + u(rng);
        sink.record("/stereo_estimate", t, st);
        protocol::AgentHealth h;
        h.uptime_ms = static_cast<std::uint64_t>(tick * 10);
        h.loops.assign(4, protocol::LoopStat{});
        sink.record("/agent_health", t, h);
        recorder::CompressedImage image;
        image.frame_id = "cam_track";
        image.data = images[static_cast<std::size_t>(tick / 10) % images.size()];
        sink.image("/thumbnail", t, std::move(image));
      }
      if (tick % 6000 == 100) {
        recorder::LogEvent e;
        e.kind = "command";
        e.command = "select_template";
        e.result = "applied";
        sink.event(t, e);
      }
    }
    sink.close();
  }
  // VIREO_LOG_BENCH_KEEP=1 keeps the files (to try vireo-log on an hour).
  ~HourLog() {
    if (!std::getenv("VIREO_LOG_BENCH_KEEP")) fs::remove(file);
  }
};

const HourLog& hour_log() {
  static const HourLog log("recorder", static_cast<RecorderSink*>(nullptr));
  return log;
}
const HourLog& thumbnail_chunks_log() {
  static const HourLog log("thumbnail-chunks", static_cast<ChunksApartSink<false>*>(nullptr));
  return log;
}
const HourLog& channel_chunks_log() {
  static const HourLog log("channel-chunks", static_cast<ChunksApartSink<true>*>(nullptr));
  return log;
}

Log open_log(const MappedFile& mapped, const HourLog& h = hour_log()) {
  auto log = Log::open(h.file.string(), mapped.bytes, mapped.owner);
  if (!log) throw std::runtime_error(log.error());
  return std::move(*log);
}

void Info(benchmark::State& st, const HourLog& (*which)()) {
  const auto& h = which();
  std::size_t chars = 0;
  for (auto _ : st) {
    auto mapped = map_file(h.file);
    const Log log = open_log(*mapped, h);
    const std::string text = info_text(log, summarize(log), read_events(log));
    chars = text.size();
    benchmark::DoNotOptimize(text);
  }
  st.counters["file_MB"] = static_cast<double>(fs::file_size(h.file)) / 1e6;
  st.counters["jpeg_KB"] = static_cast<double>(h.jpeg_bytes) / 1e3;
  st.counters["text_chars"] = static_cast<double>(chars);
  // What reading the events costs: the chunks that hold them, of all chunks.
  auto mapped = map_file(h.file);
  const Log log = open_log(*mapped, h);
  const auto* events = log.channel(recorder::kEventsTopic);
  double event_chunks = 0;
  for (const auto& index : log.summary().chunk_indexes) {
    event_chunks += events && index.message_index_offsets.contains(events->id);
  }
  st.counters["event_chunks"] = event_chunks;
  st.counters["chunks"] = static_cast<double>(log.summary().chunk_indexes.size());
}
BENCHMARK_CAPTURE(Info, recorder_log, hour_log)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(Info, thumbnails_in_own_chunks, thumbnail_chunks_log)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(Info, each_channel_in_own_chunks, channel_chunks_log)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void ExportVehicleState(benchmark::State& st, const HourLog& (*which)()) {
  const auto& h = which();
  std::uint64_t rows = 0, bytes = 0;
  for (auto _ : st) {
    auto mapped = map_file(h.file);
    const Log log = open_log(*mapped, h);
    auto r = export_csv(log, "/vehicle_state", [&](std::string_view s) { bytes += s.size(); });
    rows = r ? r->rows : 0;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(rows * st.iterations()));
  st.counters["rows"] = static_cast<double>(rows);
  st.counters["csv_MB"] = static_cast<double>(bytes) / 1e6 / static_cast<double>(st.iterations());
}
BENCHMARK_CAPTURE(ExportVehicleState, recorder_log, hour_log)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()  // export decompresses on a second thread: the rate is wall time
    ->Iterations(3);
BENCHMARK_CAPTURE(ExportVehicleState, thumbnails_in_own_chunks, thumbnail_chunks_log)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()  // export decompresses on a second thread: the rate is wall time
    ->Iterations(3);
BENCHMARK_CAPTURE(ExportVehicleState, each_channel_in_own_chunks, channel_chunks_log)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()  // export decompresses on a second thread: the rate is wall time
    ->Iterations(3);

// Where export's time goes (1): every chunk decompressed, nothing else.
void DecompressEveryChunk(benchmark::State& st) {
  auto mapped = map_file(hour_log().file);
  const Log log = open_log(*mapped);
  std::uint64_t bytes = 0;
  for (auto _ : st) {
    bytes = 0;
    for (const auto& index : log.summary().chunk_indexes) {
      auto records = flightlog::read_chunk_at(log.bytes(), index);
      bytes += records ? records->size() : 0;
    }
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(bytes * st.iterations()));
  st.counters["chunks"] = static_cast<double>(log.summary().chunk_indexes.size());
}
BENCHMARK(DecompressEveryChunk)->Unit(benchmark::kMillisecond)->Iterations(3);

// (2): the CSV rows alone, from the channel's messages already decompressed.
void CsvRowsFromMemory(benchmark::State& st) {
  auto mapped = map_file(hour_log().file);
  const Log log = open_log(*mapped);
  const auto* channel = log.channel("/vehicle_state");
  const auto* schema = log.schema_of(*channel);
  std::vector<std::pair<std::uint64_t, std::string>> messages;
  log.for_each_message(channel->id, [&](const flightlog::MessageView& m) {
    messages.emplace_back(m.log_time_ns, std::string(m.data.begin(), m.data.end()));
  });
  auto rows = CsvRows::for_schema(
      {reinterpret_cast<const char*>(schema->data.data()), schema->data.size()});
  std::string header = rows->header(), out;
  for (auto _ : st) {
    out.clear();
    for (const auto& [t, json] : messages) {
      rows->append_row(t, {reinterpret_cast<const std::uint8_t*>(json.data()), json.size()}, out);
      if (out.size() > (1 << 20)) out.clear();
    }
    benchmark::DoNotOptimize(out);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(messages.size() * st.iterations()));
}
BENCHMARK(CsvRowsFromMemory)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vireo::logread

BENCHMARK_MAIN();
