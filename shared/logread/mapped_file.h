/// @file
/// A file's bytes mapped read-only (mmap): an hour-long log is not read into memory to print its
/// summary; only the pages the readers touch are loaded.
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "base/result.h"

namespace vireo::logread {

struct MappedFile {
  std::span<const std::uint8_t> bytes;
  std::shared_ptr<const void> owner;  ///< unmaps when the last copy goes
};

/// The file mapped, or "<path>: <why>" ("No such file or directory").
base::Result<MappedFile, std::string> map_file(const std::filesystem::path& path);

}  // namespace vireo::logread
