#include "flightlog/footer.h"

#include <cstring>
#include <string>

#include "flightlog/bytes.h"
#include "flightlog/chunk.h"
#include "flightlog/walk.h"

namespace vireo::flightlog {
namespace {

// Footer: opcode, u64 length 20, summary_start, summary_offset_start, summary_crc.
constexpr size_t kFooterRecordBytes = 1 + 8 + 20;

}  // namespace

Result<Footer> footer_of(std::span<const uint8_t> file, uint64_t& footer_offset) {
  const size_t n = file.size();
  if (n < 2 * sizeof(kMagic) + kFooterRecordBytes ||
      std::memcmp(file.data(), kMagic, sizeof(kMagic)) != 0 ||
      std::memcmp(file.data() + n - sizeof(kMagic), kMagic, sizeof(kMagic)) != 0) {
    return at_offset(0, "not a complete MCAP file (no leading or trailing magic)");
  }
  footer_offset = n - sizeof(kMagic) - kFooterRecordBytes;
  size_t pos = static_cast<size_t>(footer_offset);
  auto framed = next_framed(file, pos, 0, "file");
  if (!framed) return framed.error();
  if (framed->opcode != static_cast<uint8_t>(Opcode::kFooter) || pos != n - sizeof(kMagic)) {
    return at_offset(footer_offset, "no Footer record before the trailing magic");
  }
  auto parsed = parse_framed(*framed);
  if (!parsed) return parsed.error();
  return std::get<Footer>(**parsed);
}

std::optional<Error> check_summary_crc(std::span<const uint8_t> file, const Footer& footer,
                                       uint64_t footer_offset) {
  if (footer.summary_crc == 0) return std::nullopt;
  const uint64_t end = footer_offset + 1 + 8 + 8 + 8;  // through summary_offset_start
  const uint32_t crc = crc32_of(file.subspan(footer.summary_start, end - footer.summary_start));
  if (crc == footer.summary_crc) return std::nullopt;
  return at_offset(footer_offset, "Footer record: summary_crc " +
                                      std::to_string(footer.summary_crc) +
                                      " does not match the summary (" + std::to_string(crc) + ")");
}

}  // namespace vireo::flightlog
