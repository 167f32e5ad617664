/// @file
/// Pre-shared key and HMAC-SHA256 (OpenSSL). Key files hold 64 hex characters and must not be
/// readable by group or others.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "base/result.h"

namespace vireo::protocol {

inline constexpr std::size_t kKeyBytes = 32;
inline constexpr std::size_t kTagBytes = 32;
using Key = std::array<std::uint8_t, kKeyBytes>;
using Tag = std::array<std::uint8_t, kTagBytes>;

/// Reads a key file. Errors name the file and what is wrong (missing, unreadable, permissions,
/// length, non-hex character).
base::Result<Key, std::string> load_key_file(const std::filesystem::path& path);
/// Writes a fresh random key with mode 0600; refuses to overwrite an existing file.
base::Result<Key, std::string> generate_key_file(const std::filesystem::path& path);
/// Parses 64 hex characters (surrounding whitespace allowed).
base::Result<Key, std::string> parse_key_hex(std::string_view text);

/// HMAC-SHA256 with the key's inner and outer pads hashed once at construction.
/// Not thread-safe: give each thread its own (copying is cheap).
class Authenticator {
 public:
  explicit Authenticator(const Key& key);
  Authenticator(const Authenticator& other);
  Authenticator& operator=(const Authenticator&) = delete;
  ~Authenticator();

  /// Tag over the concatenation of the two spans.
  Tag tag(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b = {}) const;
  /// Constant-time comparison of the tag of (a, b) with `expected`.
  bool verify(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b,
              std::span<const std::uint8_t> expected) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace vireo::protocol
