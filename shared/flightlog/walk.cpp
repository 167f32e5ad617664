#include "flightlog/walk.h"

#include "flightlog/bytes.h"

namespace vireo::flightlog {

Error at_offset(uint64_t offset, const std::string& message) {
  return Error{"offset " + std::to_string(offset) + ": " + message};
}

Result<FramedRecord> next_framed(std::span<const uint8_t> data, size_t& pos, uint64_t base,
                                 const char* where) {
  FramedRecord framed;
  framed.offset = base + pos;
  ByteReader r(data.subspan(pos));
  uint64_t length = 0;
  r.u8(framed.opcode, "opcode");
  r.u64(length, "content length");
  if (r.failed()) return at_offset(framed.offset, std::string("record header: ") + r.failure());
  if (length > r.remaining()) {
    return at_offset(framed.offset, opcode_name(framed.opcode) + " record: content length " +
                                        std::to_string(length) + " runs past the end of the " +
                                        where + " (" + std::to_string(r.remaining()) +
                                        " bytes remain)");
  }
  framed.content = data.subspan(pos + 9, static_cast<size_t>(length));
  pos += 9 + static_cast<size_t>(length);
  return framed;
}

Result<std::optional<Record>> parse_framed(const FramedRecord& framed) {
  auto parsed = parse_record(framed.opcode, framed.content);
  if (!parsed) return at_offset(framed.offset, parsed.error().message);
  return parsed;
}

}  // namespace vireo::flightlog
