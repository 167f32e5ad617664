#include "protocol/controller_file.h"

#include "protocol/codec.h"

namespace vireo::protocol {

std::vector<std::uint8_t> encode_controller_file(ControllerFileInfo info, std::string_view text) {
  info.file_bytes = static_cast<std::uint32_t>(text.size());
  std::vector<std::uint8_t> out;
  out.reserve(96 + text.size());
  Writer w(out);
  w.put(info);
  out.insert(out.end(), text.begin(), text.end());
  return out;
}

base::Result<ControllerFile, std::string> decode_controller_file(
    std::span<const std::uint8_t> bytes) {
  ControllerFile f;
  Reader r(bytes);
  r.get(f.info);
  if (!r.ok()) {
    const char* field = r.failed_field();
    return std::string("controller_file: malformed header") +
           (field ? std::string(" at ") + field : "");
  }
  const std::size_t rest = bytes.size() - r.position();
  if (rest != f.info.file_bytes) {
    return "controller_file: file_bytes " + std::to_string(f.info.file_bytes) + " but " +
           std::to_string(rest) + " follow";
  }
  if (f.info.sha256.size() != 32) {
    return "controller_file: sha256 has " + std::to_string(f.info.sha256.size()) + " bytes, not 32";
  }
  f.text.assign(bytes.begin() + static_cast<std::ptrdiff_t>(r.position()), bytes.end());
  return f;
}

}  // namespace vireo::protocol
