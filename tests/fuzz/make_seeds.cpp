// vireo-fuzz-seeds DIR: writes a seed corpus for vireo-fuzz-decoder: valid datagrams of every
// message type sealed with the fuzz key, a few sizes each, and their bare payloads.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz/fuzz_key.h"
#include "protocol/chunking.h"
#include "protocol/codec.h"
#include "protocol/frame.h"

using namespace vireo::protocol;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vireo-fuzz-seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const Authenticator auth(vireo::fuzz::fuzz_key());

  std::vector<Message> messages;
  messages.push_back(Heartbeat{});
  messages.push_back(Heartbeat{0x1234, 1'700'000'000'000'000'000, 1500, 7});
  AgentHealth h;
  messages.push_back(h);
  h.uptime_ms = 5000;
  h.loops = {{"health", 10, 101, 0}, {"attitude", 12, 90, 3}};
  h.link.rejected_by_reason = {{3, 20}, {6, 25}};
  messages.push_back(h);
  messages.push_back(
      Command{1, 0x1234, CommandKind::set_health_rate, encode_struct(SetHealthRate{20})});
  messages.push_back(Command{2, 0x1234, CommandKind::reset_link_stats, {}});
  messages.push_back(CommandAck{1, AckResult::applied, ""});
  messages.push_back(
      CommandAck{2, AckResult::rejected, "set_health_rate: rate_hz 500 outside 1..50"});
  std::vector<std::uint8_t> blob(3000);
  for (std::size_t i = 0; i < blob.size(); ++i) blob[i] = static_cast<std::uint8_t>(i * 31);
  for (Chunk& c : split(9, ContentKind::thumbnail_jpeg, blob)) messages.push_back(std::move(c));
  messages.push_back(split(10, ContentKind::blob, {}).front());

  int n = 0;
  auto write = [&](const std::string& name, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(dir / name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    ++n;
  };
  std::uint32_t seq = 0;
  for (const Message& m : messages) {
    Header hd;
    hd.vehicle_id = 1;
    hd.sender = type_of(m) == MessageType::command ? Role::ground_station : Role::agent;
    hd.session_id = 0xC0FFEE;
    hd.seq = ++seq;
    hd.send_time_ns = 1'700'000'000'000'000'000;
    std::vector<std::uint8_t> out, scratch;
    seal_message(hd, m, auth, out, scratch);
    const std::string type = to_string(type_of(m));
    write("sealed-" + type + "-" + std::to_string(seq), out);
    write("payload-" + type + "-" + std::to_string(seq), encode_payload(m));
  }
  // Chunk sequences for the reassembler: two transfers interleaved, a duplicate, a pause.
  std::vector<std::uint8_t> sequence;
  auto record = [&](std::uint8_t wait_ms, const Chunk& c) {
    const std::vector<std::uint8_t> p = encode_struct(c);
    const auto len = static_cast<std::uint16_t>(p.size());
    sequence.push_back(wait_ms);
    sequence.push_back(static_cast<std::uint8_t>(len & 0xff));
    sequence.push_back(static_cast<std::uint8_t>(len >> 8));
    sequence.insert(sequence.end(), p.begin(), p.end());
  };
  const std::vector<std::uint8_t> small(blob.begin(), blob.begin() + 2600);
  const auto a = split(21, ContentKind::thumbnail_jpeg, small);
  const auto b = split(22, ContentKind::blob, small);
  for (std::size_t i = 0; i < a.size(); ++i) {
    record(1, a[i]);
    record(1, b[i]);
  }
  record(0, a[0]);
  record(200, b[0]);
  write("sequence-interleaved", sequence);
  // More incomplete sets than the reassembler holds: the oldest are evicted.
  sequence.clear();
  for (std::uint32_t id = 31; id <= 37; ++id) {
    record(1, split(id, ContentKind::thumbnail_jpeg, small).front());
  }
  write("sequence-evicting", sequence);
  // A set that times out, a chunk repeated within its set, and a chunk inconsistent with its set.
  sequence.clear();
  const auto t = split(41, ContentKind::thumbnail_jpeg, small);
  record(0, t[0]);
  record(1, t[0]);
  Chunk odd = t[1];
  odd.content = ContentKind::blob;
  record(1, odd);
  record(250, t[1]);
  record(1, t[2]);
  write("sequence-timeout", sequence);
  std::printf("wrote %d seeds to %s\n", n, dir.c_str());
  return 0;
}
