#include "protocol/auth.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace vireo::protocol {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string to_hex(const Key& key) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : key) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

}  // namespace

base::Result<Key, std::string> parse_key_hex(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  if (text.size() != 2 * kKeyBytes) {
    return "expected " + std::to_string(2 * kKeyBytes) + " hex characters (" +
           std::to_string(kKeyBytes) + " bytes), found " + std::to_string(text.size());
  }
  Key key{};
  for (std::size_t i = 0; i < kKeyBytes; ++i) {
    const int hi = hex_value(text[2 * i]);
    const int lo = hex_value(text[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      return "character " + std::to_string(2 * i + (hi < 0 ? 1 : 2)) + " is not a hex digit";
    }
    key[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return key;
}

base::Result<Key, std::string> load_key_file(const std::filesystem::path& path) {
  const std::string name = "key file " + path.string();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return name + ": " + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return name + ": not a regular file";
  if (st.st_mode & (S_IRWXG | S_IRWXO)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return name + ": readable by group or others (mode " + mode + "); run chmod 600 on it";
  }
  // A key file is 64 hex characters and perhaps some whitespace; read a little more than that so
  // the length error can say how long it is, but never a whole large file someone pointed us at.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return name + ": cannot be read: " + std::strerror(errno);
  constexpr std::size_t kMaxKeyFileBytes = 4096;
  std::string text(kMaxKeyFileBytes + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string error = std::strerror(errno);
      ::close(fd);
      return name + ": cannot be read: " + error;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (got > kMaxKeyFileBytes) {
    return name + ": too long for a key file (expected " + std::to_string(2 * kKeyBytes) +
           " hex characters)";
  }
  text.resize(got);
  auto key = parse_key_hex(text);
  OPENSSL_cleanse(text.data(), text.size());
  if (!key) return name + ": " + key.error();
  return key;
}

base::Result<Key, std::string> generate_key_file(const std::filesystem::path& path) {
  const std::string name = "key file " + path.string();
  Key key{};
  if (RAND_bytes(key.data(), static_cast<int>(key.size())) != 1) {
    return name + ": the system random generator failed";
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return name + ": cannot create: " + std::strerror(errno);
  const std::string text = to_hex(key) + "\n";
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    const std::string error = std::strerror(errno);
    ::unlink(path.c_str());  // leave no half-written key behind to be loaded later
    return name + ": write failed: " + error;
  }
  return key;
}

// HMAC(K, m) = H((K ^ opad) || H((K ^ ipad) || m)). The two pad blocks are hashed once here;
// each tag then costs a context copy and the message blocks.
struct Authenticator::State {
  EVP_MD_CTX* inner = nullptr;
  EVP_MD_CTX* outer = nullptr;
  EVP_MD_CTX* work = nullptr;
  ~State() {
    EVP_MD_CTX_free(inner);
    EVP_MD_CTX_free(outer);
    EVP_MD_CTX_free(work);
  }
};

Authenticator::Authenticator(const Key& key) : s_(std::make_unique<State>()) {
  std::uint8_t ipad[64];
  std::uint8_t opad[64];
  for (std::size_t i = 0; i < 64; ++i) {
    const std::uint8_t k = i < key.size() ? key[i] : 0;
    ipad[i] = k ^ 0x36;
    opad[i] = k ^ 0x5c;
  }
  s_->inner = EVP_MD_CTX_new();
  s_->outer = EVP_MD_CTX_new();
  s_->work = EVP_MD_CTX_new();
  EVP_DigestInit_ex(s_->inner, EVP_sha256(), nullptr);
  EVP_DigestUpdate(s_->inner, ipad, sizeof ipad);
  EVP_DigestInit_ex(s_->outer, EVP_sha256(), nullptr);
  EVP_DigestUpdate(s_->outer, opad, sizeof opad);
  OPENSSL_cleanse(ipad, sizeof ipad);
  OPENSSL_cleanse(opad, sizeof opad);
}

Authenticator::Authenticator(const Authenticator& other) : s_(std::make_unique<State>()) {
  s_->inner = EVP_MD_CTX_new();
  s_->outer = EVP_MD_CTX_new();
  s_->work = EVP_MD_CTX_new();
  EVP_MD_CTX_copy_ex(s_->inner, other.s_->inner);
  EVP_MD_CTX_copy_ex(s_->outer, other.s_->outer);
}

Authenticator::~Authenticator() = default;

Tag Authenticator::tag(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) const {
  Tag inner_digest{};
  Tag out{};
  unsigned int n = 0;
  EVP_MD_CTX_copy_ex(s_->work, s_->inner);
  EVP_DigestUpdate(s_->work, a.data(), a.size());
  if (!b.empty()) EVP_DigestUpdate(s_->work, b.data(), b.size());
  EVP_DigestFinal_ex(s_->work, inner_digest.data(), &n);
  EVP_MD_CTX_copy_ex(s_->work, s_->outer);
  EVP_DigestUpdate(s_->work, inner_digest.data(), inner_digest.size());
  EVP_DigestFinal_ex(s_->work, out.data(), &n);
  return out;
}

bool Authenticator::verify(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b,
                           std::span<const std::uint8_t> expected) const {
  if (expected.size() != kTagBytes) return false;
  const Tag t = tag(a, b);
  return CRYPTO_memcmp(t.data(), expected.data(), kTagBytes) == 0;
}

}  // namespace vireo::protocol
