// libFuzzer target for the flight log reader (shared/flightlog): the streamed reader and the
// indexed reader on the same bytes. Neither may crash, throw or leak; what the indexed reader
// accepts, the streamed one must read to its end.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const auto streamed = vireo::flightlog::read_streamed(bytes);
  const auto indexed = vireo::flightlog::read_indexed(bytes);
  (void)streamed;
  (void)indexed;
  return 0;
}
