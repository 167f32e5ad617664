#include "flightlog/chunk.h"

#include <zstd.h>

#include <memory>
#include <string>

#include "flightlog/bytes.h"

namespace vireo::flightlog {
namespace {

Error chunk_error(const std::string& what) {
  return Error{"Chunk record: " + what};
}

// Streamed so that memory grows with what zstd really produces, never with the size the
// file claims; output past the claimed size is an error, not a reallocation.
Result<Bytes> zstd_decompress(const Bytes& compressed, uint64_t uncompressed_size) {
  // One context per thread, reset per chunk: creating one costs about as much as decompressing
  // a small chunk (vireo-log reads thousands).
  thread_local std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(),
                                                                         ZSTD_freeDCtx);
  if (!dctx) return chunk_error("zstd: out of memory");
  ZSTD_DCtx_reset(dctx.get(), ZSTD_reset_session_only);
  Bytes out;
  ZSTD_inBuffer in{compressed.data(), compressed.size(), 0};
  constexpr size_t kStep = 64 * 1024;
  size_t last = 1;  // ZSTD_decompressStream's hint: 0 once a frame is complete
  while (in.pos < in.size || last != 0) {
    const size_t before = out.size();
    out.resize(before + kStep);
    ZSTD_outBuffer buffer{out.data() + before, kStep, 0};
    last = ZSTD_decompressStream(dctx.get(), &buffer, &in);
    out.resize(before + buffer.pos);
    if (ZSTD_isError(last)) return chunk_error(std::string("zstd: ") + ZSTD_getErrorName(last));
    if (out.size() > uncompressed_size) {
      return chunk_error("zstd data decompresses to more than uncompressed_size " +
                         std::to_string(uncompressed_size));
    }
    if (buffer.pos == 0 && in.pos == in.size && last != 0) {
      return chunk_error("zstd data ends inside a frame");
    }
  }
  if (out.size() != uncompressed_size) {
    return chunk_error("zstd data decompresses to " + std::to_string(out.size()) +
                       " bytes, uncompressed_size says " + std::to_string(uncompressed_size));
  }
  return out;
}

}  // namespace

Result<Bytes> decompress_chunk(const Chunk& chunk) {
  if (chunk.uncompressed_size > kMaxChunkUncompressedBytes) {
    return chunk_error("uncompressed_size " + std::to_string(chunk.uncompressed_size) +
                       " is over the " + std::to_string(kMaxChunkUncompressedBytes) +
                       "-byte limit");
  }
  Bytes records;
  if (chunk.compression.empty()) {
    if (chunk.records.size() != chunk.uncompressed_size) {
      return chunk_error("uncompressed_size " + std::to_string(chunk.uncompressed_size) +
                         " differs from the " + std::to_string(chunk.records.size()) +
                         " stored bytes");
    }
    records = chunk.records;
  } else if (chunk.compression == "zstd") {
    auto out = zstd_decompress(chunk.records, chunk.uncompressed_size);
    if (!out) return out.error();
    records = std::move(out.value());
  } else {
    return chunk_error("compression \"" + chunk.compression + "\" is not supported (only \"\" " +
                       "and \"zstd\")");
  }
  if (chunk.uncompressed_crc != 0) {
    const uint32_t crc = crc32_of(records);
    if (crc != chunk.uncompressed_crc) {
      return chunk_error("uncompressed_crc " + std::to_string(chunk.uncompressed_crc) +
                         " does not match the records (" + std::to_string(crc) + ")");
    }
  }
  return records;
}

Bytes zstd_compress(const Bytes& records, int level) {
  Bytes out(ZSTD_compressBound(records.size()));
  const size_t n = ZSTD_compress(out.data(), out.size(), records.data(), records.size(), level);
  // ZSTD_compress fails only on a too-small destination, which compressBound rules out.
  out.resize(ZSTD_isError(n) ? 0 : n);
  return out;
}

}  // namespace vireo::flightlog
