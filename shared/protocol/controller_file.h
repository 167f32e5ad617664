/// @file
/// The bytes of a controller_file transfer, the agent's answer to get_controller: the encoded
/// ControllerFileInfo, then the file exactly as it was installed (the tuner starts from what
/// flies, byte for byte, and checks it by its SHA-256 before using it).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "protocol/schema.h"

namespace vireo::protocol {

struct ControllerFile {
  ControllerFileInfo info;
  std::string text;
};

/// Sets info.file_bytes from `text` and returns the transfer's bytes.
std::vector<std::uint8_t> encode_controller_file(ControllerFileInfo info, std::string_view text);

/// The file in a transfer, or why it is not one ("controller_file: file_bytes 900 but 800
/// follow"). The SHA-256 is the caller's to check (the codec has no hash).
base::Result<ControllerFile, std::string> decode_controller_file(
    std::span<const std::uint8_t> bytes);

}  // namespace vireo::protocol
