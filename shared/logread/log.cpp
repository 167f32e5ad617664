#include "logread/log.h"

#include <algorithm>

#include "flightlog/stream_reader.h"
#include "flightlog/walk.h"
#include "logread/chunk_prefetch.h"

namespace vireo::logread {

base::Result<Log, std::string> Log::open(std::string name, std::span<const std::uint8_t> bytes,
                                         std::shared_ptr<const void> owner) {
  Log log;
  log.name_ = std::move(name);
  log.bytes_ = bytes;
  log.owner_ = std::move(owner);
  auto indexed = log.open_indexed();
  if (!indexed) return indexed.error();
  if (!*indexed) log.open_streamed();
  if (log.recovery_ && log.recovery_->complete_bytes == 0) {
    return log.name_ + ": " + log.recovery_->reader_error;  // not MCAP at all
  }
  return log;
}

// False (not an error) when the file has no usable summary: it is then read streamed.
base::Result<bool, std::string> Log::open_indexed() {
  auto summary = flightlog::read_summary(bytes_);
  if (!summary || summary->chunk_indexes.empty()) return false;
  summary_ = std::move(*summary);
  schemas_ = summary_.schemas;
  channels_ = summary_.channels;
  for (const auto& a : summary_.attachment_indexes) {
    attachments_.push_back({a.name, a.media_type, a.log_time_ns, a.data_size});
  }
  for (const auto& m : summary_.metadata_indexes) {
    auto record = flightlog::read_record_at(bytes_, m.offset);
    if (!record) return name_ + ": metadata '" + m.name + "': " + record.error().message;
    const auto* metadata = std::get_if<flightlog::Metadata>(&*record);
    if (!metadata) return name_ + ": metadata index '" + m.name + "' points at another record";
    metadata_.push_back(*metadata);
  }
  return true;
}

void Log::open_streamed() {
  flightlog::StreamedFile file = flightlog::read_streamed(bytes_);
  Recovery r;
  r.complete_bytes = file.complete_bytes;
  r.file_bytes = bytes_.size();
  for (flightlog::Record& record : file.records) {
    if (auto* s = std::get_if<flightlog::Schema>(&record)) schemas_.push_back(std::move(*s));
    if (auto* c = std::get_if<flightlog::Channel>(&record)) channels_.push_back(std::move(*c));
    if (auto* m = std::get_if<flightlog::Message>(&record)) streamed_.push_back(std::move(*m));
    if (auto* m = std::get_if<flightlog::Metadata>(&record)) metadata_.push_back(std::move(*m));
    if (auto* a = std::get_if<flightlog::Attachment>(&record)) {
      attachments_.push_back({a->name, a->media_type, a->log_time_ns, a->data.size()});
    }
  }
  r.messages = streamed_.size();
  if (file.error) {
    r.reader_error = file.error->message;
    recovery_ = std::move(r);
  }
  // A complete file without a summary is not a crash: no recovery is reported.
}

const flightlog::Channel* Log::channel(std::string_view topic) const {
  for (const auto& c : channels_) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

const flightlog::Schema* Log::schema_of(const flightlog::Channel& channel) const {
  for (const auto& s : schemas_) {
    if (s.id == channel.schema_id) return &s;
  }
  return nullptr;
}

std::vector<std::string> Log::for_each_message(std::uint16_t channel_id,
                                               const MessageFn& fn) const {
  std::vector<std::string> problems;
  if (summary_.chunk_indexes.empty()) {
    for (const flightlog::Message& m : streamed_) {
      if (m.channel_id != channel_id) continue;
      fn({m.channel_id, m.sequence, m.log_time_ns, m.data});
    }
    return problems;
  }
  // The chunk index lists the channels the chunk holds: others are not decompressed.
  std::vector<const flightlog::ChunkIndex*> chunks;
  for (const flightlog::ChunkIndex& index : summary_.chunk_indexes) {
    if (index.message_index_offsets.contains(channel_id)) chunks.push_back(&index);
  }
  ChunkPrefetch prefetch(bytes_, chunks);
  for (const flightlog::ChunkIndex* at : chunks) {
    const flightlog::ChunkIndex& index = *at;
    auto records = *prefetch.next();
    if (!records) {
      problems.push_back(name_ + ": " + records.error().message);
      continue;
    }
    const std::span<const std::uint8_t> inner(*records);
    std::size_t pos = 0;
    while (pos < inner.size()) {
      auto framed = flightlog::next_framed(inner, pos, 0, "chunk");
      if (!framed) {
        problems.push_back(name_ + ": chunk at " + std::to_string(index.chunk_start_offset) +
                           ": records at " + framed.error().message);
        break;
      }
      if (framed->opcode != static_cast<std::uint8_t>(flightlog::Opcode::kMessage)) continue;
      flightlog::MessageView view;
      if (flightlog::view_message(framed->content, view) && view.channel_id == channel_id) {
        fn(view);
      }
    }
  }
  return problems;
}

}  // namespace vireo::logread
