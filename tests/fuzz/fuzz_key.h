/// @file
/// The fixed key of the fuzz targets and of their seed corpus (a test key, never a real one).
#pragma once

#include "protocol/auth.h"

namespace vireo::fuzz {

inline protocol::Key fuzz_key() {
  protocol::Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0xA5 ^ (i * 13));
  return k;
}

}  // namespace vireo::fuzz
