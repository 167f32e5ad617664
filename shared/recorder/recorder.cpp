#include "recorder/recorder.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "logjson/logjson.h"
#include "protocol/codec.h"

namespace vireo::recorder {
namespace {

constexpr auto kIdleWake = std::chrono::milliseconds(50);  // checks the chunk's age when idle

std::string schema_name(const protocol::Message& m) {
  return std::string("vireo.") + protocol::to_string(protocol::type_of(m));
}
std::string schema_name(const LogEvent&) {
  return "vireo.event";
}
std::string schema_name(const CompressedImage&) {
  return std::string(kCompressedImageSchema);
}

logjson::Json schema(const protocol::Message& m) {
  const std::string name = schema_name(m);
  return std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        return logjson::json_schema<T>(name, "Vireo link message " + name + " (docs/protocol.md)");
      },
      m);
}
logjson::Json schema(const LogEvent&) {
  return logjson::json_schema<LogEvent>("vireo.event", "Vireo flight event (docs/log-format.md)");
}
logjson::Json schema(const CompressedImage&) {
  return compressed_image_schema();
}

std::string text(const protocol::Message& m, std::int64_t) {
  return std::visit([](const auto& v) { return logjson::dump(logjson::to_json(v)); }, m);
}
std::string text(const LogEvent& e, std::int64_t) {
  return logjson::dump(logjson::to_json(e));
}
std::string text(const CompressedImage& image, std::int64_t log_time_ns) {
  return logjson::dump(to_json(image, log_time_ns));
}

flightlog::Bytes bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

}  // namespace

base::Result<std::unique_ptr<Recorder>, std::string> Recorder::open(
    const std::filesystem::path& file, RecorderOptions options,
    const flightlog::StringMap& metadata) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(file, ec)) {
    return file.string() + ": exists; a flight log is never overwritten";
  }
  // "x": fails if a file appeared meanwhile.
  std::FILE* out = std::fopen(file.c_str(), std::filesystem::exists(file, ec) ? "wb" : "wbx");
  if (!out) return file.string() + ": cannot create: " + std::strerror(errno);
  std::unique_ptr<Recorder> r(new Recorder(file, out, std::move(options)));
  r->writer_.write_metadata({"vireo", metadata});
  r->sync();  // the header and the metadata are on the disk before the flight starts
  if (r->failed_) {
    const std::string why = r->stats().error;
    return why;
  }
  r->thread_ = std::thread([p = r.get()] { p->run(); });
  return r;
}

Recorder::Recorder(const std::filesystem::path& file, std::FILE* out, RecorderOptions options)
    : file_(file),
      out_(out),
      options_(std::move(options)),
      writer_(
          [this](std::span<const std::uint8_t> b) { sink(b); },
          flightlog::WriterOptions{
              options_.profile, "vireo recorder", 1 << 20,
              static_cast<std::uint64_t>(std::chrono::nanoseconds(options_.max_unwritten).count()),
              true, 3}) {}

Recorder::~Recorder() {
  close();
}

void Recorder::record(std::string_view topic, std::int64_t log_time_ns,
                      const protocol::Message& message) {
  enqueue(topic, log_time_ns, message);
}

void Recorder::record_event(std::int64_t log_time_ns, LogEvent event) {
  enqueue(kEventsTopic, log_time_ns, std::move(event));
}

void Recorder::record_image(std::string_view topic, std::int64_t log_time_ns,
                            CompressedImage image) {
  enqueue(topic, log_time_ns, std::move(image));
}

void Recorder::enqueue(std::string_view topic, std::int64_t log_time_ns, Payload payload) {
  std::lock_guard lock(mutex_);
  if (log_time_ns <= 0) {
    ++stats_.dropped_bad_time;
  } else if (!stats_.error.empty() || closing_) {
    ++stats_.dropped_failed;
  } else if (queue_.size() >= options_.queue_capacity) {
    ++stats_.dropped_full;
  } else {
    queue_.push_back(Item{std::string(topic), log_time_ns, std::move(payload)});
    wake_.notify_one();
  }
}

void Recorder::attach(std::string name, std::string media_type, std::int64_t log_time_ns,
                      std::vector<std::uint8_t> data) {
  flightlog::Attachment a;
  a.log_time_ns = a.create_time_ns = static_cast<std::uint64_t>(log_time_ns);
  a.name = std::move(name);
  a.media_type = std::move(media_type);
  a.data = std::move(data);
  std::lock_guard lock(mutex_);
  if (log_time_ns <= 0) {
    ++stats_.dropped_bad_time;
    return;
  }
  if (!stats_.error.empty() || closing_) {
    ++stats_.dropped_failed;
    return;
  }
  queue_.push_back(std::move(a));  // files are few: not bounded by the queue's capacity
  wake_.notify_one();
}

void Recorder::add_metadata(std::string name, flightlog::StringMap metadata) {
  std::lock_guard lock(mutex_);
  if (!stats_.error.empty() || closing_) {
    ++stats_.dropped_failed;
    return;
  }
  queue_.push_back(flightlog::Metadata{std::move(name), std::move(metadata)});
  wake_.notify_one();
}

void Recorder::close() {
  if (!out_) return;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    wake_.notify_one();
  }
  if (thread_.joinable()) thread_.join();
  if (!failed_) {
    writer_.finish();
    sync();
  }
  std::fclose(out_);
  out_ = nullptr;
}

RecorderStats Recorder::stats() const {
  std::lock_guard lock(mutex_);
  RecorderStats s = stats_;
  return s;
}

void Recorder::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, kIdleWake, [&] { return closing_ || !queue_.empty(); });
    std::deque<Work> batch;
    batch.swap(queue_);
    const bool closing = closing_;
    lock.unlock();
    std::uint64_t written = 0, lost = 0;
    for (Work& w : batch) {
      if (failed_) {
        ++lost;
      } else if (auto* item = std::get_if<Item>(&w)) {
        written += write(*item) ? 1 : 0;
      } else {
        // Written outside chunks (the writer closes the open one first): on the disk at once.
        if (auto* a = std::get_if<flightlog::Attachment>(&w)) {
          writer_.write_attachment(*a);
        } else {
          writer_.write_metadata(std::get<flightlog::Metadata>(w));
        }
        chunk_opened_.reset();
        sync();
      }
    }
    // The bound on what a crash loses: the open chunk goes to the disk once it is this old.
    const auto now = std::chrono::steady_clock::now();
    if (!failed_ && chunk_opened_ && now - *chunk_opened_ >= options_.max_unwritten) {
      close_chunk_and_sync();
    }
    lock.lock();
    stats_.written += written;
    stats_.dropped_failed += lost;
    if (closing && queue_.empty()) return;
  }
}

bool Recorder::write(Item& item) {
  auto it = channels_.find(item.topic);
  if (it == channels_.end()) {
    const std::string name = std::visit([](const auto& p) { return schema_name(p); }, item.payload);
    auto s = schemas_.find(name);
    if (s == schemas_.end()) {
      const std::string doc =
          std::visit([](const auto& p) { return logjson::dump(schema(p)); }, item.payload);
      s = schemas_.emplace(name, writer_.add_schema(name, "jsonschema", bytes_of(doc))).first;
    }
    // Each channel in chunks of its own: a reader of one channel (an export, a review's chart)
    // decompresses only that channel, never the thumbnails beside it.
    const auto group = static_cast<std::uint8_t>(std::min<std::size_t>(channels_.size(), 255));
    it =
        channels_.emplace(item.topic, writer_.add_channel(item.topic, "json", s->second, {}, group))
            .first;
  }
  const std::string json =
      std::visit([&](const auto& p) { return text(p, item.log_time_ns); }, item.payload);
  flightlog::Message m;
  m.channel_id = it->second;
  m.sequence = sequence_[it->second]++;
  m.log_time_ns = m.publish_time_ns = static_cast<std::uint64_t>(item.log_time_ns);
  m.data.assign(json.begin(), json.end());
  const std::uint64_t before = bytes_;
  writer_.write_message(m);
  // The writer closed a chunk itself (its size or log-time span): put it on the disk now. The
  // other group's chunk may still be open, so the age bound keeps running from when it began.
  if (bytes_ != before && !sync()) return false;
  if (!chunk_opened_) chunk_opened_ = std::chrono::steady_clock::now();
  return !failed_;
}

bool Recorder::close_chunk_and_sync() {
  writer_.close_chunk();
  chunk_opened_.reset();
  return sync();
}

bool Recorder::sync() {
  if (failed_) return false;
  if (std::fflush(out_) != 0) {
    fail(std::strerror(errno));
    return false;
  }
  // A device that cannot sync (a pipe, /dev/null) is not a failure of the log.
  if (::fdatasync(fileno(out_)) != 0 && errno != EINVAL && errno != EROFS) {
    fail(std::strerror(errno));
    return false;
  }
  return true;
}

void Recorder::sink(std::span<const std::uint8_t> bytes) {
  if (failed_ || bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), out_) != bytes.size()) {
    fail(std::strerror(errno));
    return;
  }
  bytes_ += bytes.size();
  std::lock_guard lock(mutex_);
  stats_.bytes = bytes_;
}

void Recorder::fail(const std::string& why) {
  failed_ = true;
  std::lock_guard lock(mutex_);
  if (stats_.error.empty()) stats_.error = file_.string() + ": recording stopped: " + why;
}

}  // namespace vireo::recorder
