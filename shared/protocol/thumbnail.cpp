#include "protocol/thumbnail.h"

#include "protocol/codec.h"

namespace vireo::protocol {

std::vector<std::uint8_t> encode_thumbnail(ThumbnailInfo info, std::span<const std::uint8_t> jpeg) {
  info.jpeg_bytes = static_cast<std::uint32_t>(jpeg.size());
  std::vector<std::uint8_t> out;
  out.reserve(64 + jpeg.size());
  Writer w(out);
  w.put(info);
  out.insert(out.end(), jpeg.begin(), jpeg.end());
  return out;
}

base::Result<Thumbnail, std::string> decode_thumbnail(std::span<const std::uint8_t> bytes) {
  Thumbnail t;
  Reader r(bytes);
  r.get(t.info);
  if (!r.ok()) {
    const char* field = r.failed_field();
    return std::string("thumbnail: malformed header") + (field ? std::string(" at ") + field : "");
  }
  const std::size_t rest = bytes.size() - r.position();
  if (rest != t.info.jpeg_bytes) {
    return "thumbnail: jpeg_bytes " + std::to_string(t.info.jpeg_bytes) + " but " +
           std::to_string(rest) + " follow";
  }
  if (t.info.width == 0 || t.info.height == 0) return std::string("thumbnail: zero size");
  t.jpeg.assign(bytes.begin() + static_cast<std::ptrdiff_t>(r.position()), bytes.end());
  return t;
}

}  // namespace vireo::protocol
