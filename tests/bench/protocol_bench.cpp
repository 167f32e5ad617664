// vireo-bench-protocol: the link's per-datagram costs and issue 2's bars.
//   telemetry: a ~200-byte AgentHealth sealed, opened and decoded      bar <= 2 us
//   thumbnail: 40 kB split, sealed, opened, decoded and reassembled     bar <= 50 us
//   context:   HMAC-SHA256 of 200 bytes, Vireo's Authenticator against OpenSSL's one-shot HMAC()
// Run pinned to one core: taskset -c 0 vireo-bench-protocol (./vireo bench does).
#include <benchmark/benchmark.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

#include "protocol/auth.h"
#include "protocol/chunking.h"
#include "protocol/codec.h"
#include "protocol/frame.h"

namespace {

using namespace vireo::protocol;
using Bytes = std::vector<std::uint8_t>;

Key test_key() {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 7 + 1);
  return k;
}

Bytes random_bytes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Bytes b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

Header header() {
  Header h;
  h.vehicle_id = 1;
  h.sender = Role::agent;
  h.session_id = 0x12345678;
  h.seq = 1;
  h.send_time_ns = 1'700'000'000'000'000'000;
  return h;
}

// What the agent sends at 10 Hz: two loops and a link with three rejection reasons. The sealed
// datagram is 199 bytes (26 header + 141 payload + 32 tag).
AgentHealth telemetry() {
  AgentHealth h;
  h.uptime_ms = 123'456;
  h.cpu_load_pct = 3.5f;
  h.rss_bytes = 7'800'000;
  h.health_rate_hz = 10;
  h.commands_applied = 4;
  h.loops = {{"health", 10.f, 101.f, 0}, {"attitude", 12.f, 90.f, 1}};
  h.link.received = 100'000;
  h.link.lost = 12;
  h.link.duplicated = 3;
  h.link.reordered = 1;
  h.link.rejected = 50;
  h.link.loss_pct = 0.1f;
  h.link.rtt_ms = 1.5f;
  h.link.since_heard_ms = 80;
  h.link.rejected_by_reason = {{3, 20}, {6, 25}, {10, 5}};
  return h;
}

void BM_TelemetryRoundTrip(benchmark::State& state) {
  const Authenticator auth(test_key());
  const Message m = telemetry();
  Header h = header();
  Bytes out, scratch;
  for (auto _ : state) {
    ++h.seq;
    seal_message(h, m, auth, out, scratch);
    auto opened = open(out, auth);
    if (!opened) state.SkipWithError("open failed");
    auto decoded = decode_payload(opened->header.type, opened->payload);
    if (!decoded) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(decoded);
  }
  state.counters["datagram_B"] = static_cast<double>(out.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * out.size()));
}
BENCHMARK(BM_TelemetryRoundTrip)->Unit(benchmark::kNanosecond);

// The same three steps one by one, to see where the time goes.
void BM_TelemetrySeal(benchmark::State& state) {
  const Authenticator auth(test_key());
  const Message m = telemetry();
  Header h = header();
  Bytes out, scratch;
  for (auto _ : state) {
    ++h.seq;
    seal_message(h, m, auth, out, scratch);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_TelemetrySeal)->Unit(benchmark::kNanosecond);

void BM_TelemetryOpen(benchmark::State& state) {
  const Authenticator auth(test_key());
  Bytes out, scratch;
  seal_message(header(), telemetry(), auth, out, scratch);
  for (auto _ : state) {
    auto opened = open(out, auth);
    benchmark::DoNotOptimize(opened);
  }
}
BENCHMARK(BM_TelemetryOpen)->Unit(benchmark::kNanosecond);

void BM_TelemetryDecode(benchmark::State& state) {
  const Bytes payload = encode_payload(telemetry());
  for (auto _ : state) {
    auto decoded = decode_payload(MessageType::agent_health, payload);
    benchmark::DoNotOptimize(decoded);
  }
}
BENCHMARK(BM_TelemetryDecode)->Unit(benchmark::kNanosecond);

void BM_TelemetryEncode(benchmark::State& state) {
  const Message m = telemetry();
  Bytes scratch;
  for (auto _ : state) {
    scratch.clear();
    encode_payload(m, scratch);
    benchmark::DoNotOptimize(scratch.data());
  }
}
BENCHMARK(BM_TelemetryEncode)->Unit(benchmark::kNanosecond);

// A 40 kB thumbnail end to end, as the two links do it: split, seal each chunk, open, decode,
// reassemble (32 datagrams of <= 1373 bytes).
void BM_ThumbnailRoundTrip(benchmark::State& state) {
  const Authenticator sender(test_key());
  const Authenticator receiver(test_key());
  const Bytes thumbnail = random_bytes(40'000, 42);
  Reassembler reassembler;
  Header h = header();
  Bytes out, scratch;
  std::uint32_t transfer_id = 0;
  std::int64_t now_ns = 0;
  std::size_t datagrams = 0;
  for (auto _ : state) {
    std::optional<Transfer> done;
    for (Chunk& c : split(++transfer_id, ContentKind::thumbnail_jpeg, thumbnail)) {
      ++h.seq;
      seal_message(h, Message{std::move(c)}, sender, out, scratch);
      auto opened = open(out, receiver);
      if (!opened) state.SkipWithError("open failed");
      auto decoded = decode_payload(opened->header.type, opened->payload);
      if (!decoded) state.SkipWithError("decode failed");
      done = reassembler.add(std::get<Chunk>(decoded.value()), now_ns);
      ++datagrams;
    }
    if (!done || done->data.size() != thumbnail.size()) state.SkipWithError("not reassembled");
    benchmark::DoNotOptimize(done);
    now_ns += 1'000'000;
  }
  state.counters["datagrams"] =
      static_cast<double>(datagrams) / static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * thumbnail.size()));
}
BENCHMARK(BM_ThumbnailRoundTrip)->Unit(benchmark::kMicrosecond);

// The two ends of the thumbnail separately: the agent splits and seals, the ground station opens,
// decodes and reassembles. Each end does one HMAC pass over the 40 kB.
void BM_ThumbnailSend(benchmark::State& state) {
  const Authenticator sender(test_key());
  const Bytes thumbnail = random_bytes(40'000, 42);
  Header h = header();
  std::vector<Bytes> datagrams(32);
  Bytes scratch;
  std::uint32_t transfer_id = 0;
  for (auto _ : state) {
    std::size_t i = 0;
    for (Chunk& c : split(++transfer_id, ContentKind::thumbnail_jpeg, thumbnail)) {
      ++h.seq;
      seal_message(h, Message{std::move(c)}, sender, datagrams[i++ % datagrams.size()], scratch);
    }
    benchmark::DoNotOptimize(datagrams.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * thumbnail.size()));
}
BENCHMARK(BM_ThumbnailSend)->Unit(benchmark::kMicrosecond);

void BM_ThumbnailReceive(benchmark::State& state) {
  const Authenticator sender(test_key());
  const Authenticator receiver(test_key());
  const Bytes thumbnail = random_bytes(40'000, 42);
  Header h = header();
  // Sealed up front: 16 transfers, cycled through. The receiver would take a repeated id for a
  // late duplicate, so it is replaced (outside the timing) each time the cycle starts again.
  constexpr std::uint32_t kTransfers = 16;
  std::vector<std::vector<Bytes>> sealed(kTransfers);
  Bytes scratch;
  for (std::uint32_t t = 0; t < kTransfers; ++t) {
    for (Chunk& c : split(t + 1, ContentKind::thumbnail_jpeg, thumbnail)) {
      ++h.seq;
      sealed[t].emplace_back();
      seal_message(h, Message{std::move(c)}, sender, sealed[t].back(), scratch);
    }
  }
  Reassembler reassembler;
  std::int64_t now_ns = 0;
  std::uint32_t t = 0;
  for (auto _ : state) {
    std::optional<Transfer> done;
    for (const Bytes& d : sealed[t]) {
      auto opened = open(d, receiver);
      if (!opened) state.SkipWithError("open failed");
      auto decoded = decode_payload(opened->header.type, opened->payload);
      if (!decoded) state.SkipWithError("decode failed");
      done = reassembler.add(std::get<Chunk>(decoded.value()), now_ns);
    }
    if (!done || done->data.size() != thumbnail.size()) state.SkipWithError("not reassembled");
    benchmark::DoNotOptimize(done);
    now_ns += 1'000'000;
    if (++t == kTransfers) {
      state.PauseTiming();
      t = 0;
      reassembler = Reassembler{};
      state.ResumeTiming();
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * thumbnail.size()));
}
BENCHMARK(BM_ThumbnailReceive)->Unit(benchmark::kMicrosecond);

// Thumbnail without the HMAC: what the framing, copies and reassembly cost by themselves.
void BM_ThumbnailSplitAndReassembleOnly(benchmark::State& state) {
  const Bytes thumbnail = random_bytes(40'000, 42);
  Reassembler reassembler;
  std::uint32_t transfer_id = 0;
  std::int64_t now_ns = 0;
  for (auto _ : state) {
    std::optional<Transfer> done;
    for (Chunk& c : split(++transfer_id, ContentKind::thumbnail_jpeg, thumbnail)) {
      const Bytes payload = encode_payload(Message{std::move(c)});
      auto decoded = decode_payload(MessageType::chunk, payload);
      done = reassembler.add(std::get<Chunk>(decoded.value()), now_ns);
    }
    benchmark::DoNotOptimize(done);
    now_ns += 1'000'000;
  }
}
BENCHMARK(BM_ThumbnailSplitAndReassembleOnly)->Unit(benchmark::kMicrosecond);

// HMAC-SHA256 of 200 bytes.
void BM_HmacAuthenticator200(benchmark::State& state) {
  const Authenticator auth(test_key());
  const Bytes data = random_bytes(200, 1);
  for (auto _ : state) {
    Tag t = auth.tag(data);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_HmacAuthenticator200)->Unit(benchmark::kNanosecond);

// The naive form: OpenSSL's one-shot HMAC(), which sets up the key every call.
void BM_HmacOpenSslOneShot200(benchmark::State& state) {
  const Key key = test_key();
  const Bytes data = random_bytes(200, 1);
  for (auto _ : state) {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data.data(), data.size(), md, &n);
    benchmark::DoNotOptimize(md);
  }
}
BENCHMARK(BM_HmacOpenSslOneShot200)->Unit(benchmark::kNanosecond);

// HMAC of 1373 bytes (a full chunk datagram) and the raw SHA-256 floor for it.
void BM_HmacAuthenticator1373(benchmark::State& state) {
  const Authenticator auth(test_key());
  const Bytes data = random_bytes(1373 - kTagBytes, 1);
  for (auto _ : state) {
    Tag t = auth.tag(data);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_HmacAuthenticator1373)->Unit(benchmark::kNanosecond);

void BM_Sha256Evp1373(benchmark::State& state) {
  const Bytes data = random_bytes(1373 - kTagBytes, 1);
  EVP_MD* sha = EVP_MD_fetch(nullptr, "SHA256", nullptr);
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  for (auto _ : state) {
    unsigned char md[32];
    unsigned int n = 0;
    EVP_DigestInit_ex(ctx, sha, nullptr);
    EVP_DigestUpdate(ctx, data.data(), data.size());
    EVP_DigestFinal_ex(ctx, md, &n);
    benchmark::DoNotOptimize(md);
  }
  EVP_MD_CTX_free(ctx);
  EVP_MD_free(sha);
}
BENCHMARK(BM_Sha256Evp1373)->Unit(benchmark::kNanosecond);

// Keeps the console output and remembers each benchmark's time, for the summary lines.
class Reporter : public benchmark::ConsoleReporter {
 public:
  Reporter()
      : ConsoleReporter(
            static_cast<OutputOptions>(OO_Tabular | (::isatty(STDOUT_FILENO) ? OO_Color : 0))) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      // One figure per benchmark: the run itself, or the median when repeated.
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median) continue;
      if (r.run_type == Run::RT_Iteration && medians_.count(r.run_name.function_name)) continue;
      if (median) medians_.insert(r.run_name.function_name);
      ns_[r.run_name.function_name] =
          r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e9;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::optional<double> ns(const std::string& name) const {
    auto it = ns_.find(name);
    return it == ns_.end() ? std::nullopt : std::optional<double>(it->second);
  }

 private:
  std::map<std::string, double> ns_;
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  auto bar = [&](const char* what, const char* name, double limit_ns) {
    if (auto t = reporter.ns(name)) {
      std::printf("bar: %-44s %10.3f us  (bar %.0f us)  %s\n", what, *t / 1e3, limit_ns / 1e3,
                  *t <= limit_ns ? "met" : "MISSED");
    }
  };
  bar("telemetry ~200 B seal+open+decode", "BM_TelemetryRoundTrip", 2'000);
  bar("thumbnail 40 kB chunk+seal+open+reassemble", "BM_ThumbnailRoundTrip", 50'000);
  bar("  of which the sender (split+seal)", "BM_ThumbnailSend", 50'000);
  bar("  of which the receiver (open+decode+reassemble)", "BM_ThumbnailReceive", 50'000);
  const auto ours = reporter.ns("BM_HmacAuthenticator200");
  const auto naive = reporter.ns("BM_HmacOpenSslOneShot200");
  if (ours && naive) {
    std::printf(
        "ratio: HMAC-SHA256 200 B, one-shot HMAC() / Authenticator = %.0f ns / %.0f ns = "
        "%.2fx\n",
        *naive, *ours, *naive / *ours);
  }
  return 0;
}
