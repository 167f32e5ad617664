// HMAC-SHA256, key files, and what open() says about tampered or foreign datagrams.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "protocol/auth.h"
#include "protocol/frame.h"
#include "protocol/random_fill.h"

namespace vireo::protocol {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<std::uint8_t> bytes(const std::string& s) {
  return {s.begin(), s.end()};
}
std::vector<std::uint8_t> unhex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}
// Keys shorter than the 64-byte SHA-256 block are zero-padded by HMAC itself, so an RFC test key
// of up to 32 bytes padded with zeros to 32 bytes gives the RFC's result.
Key padded(const std::vector<std::uint8_t>& k) {
  Key key{};
  std::copy(k.begin(), k.end(), key.begin());
  return key;
}
Tag expect_tag(const std::string& hex) {
  Tag t{};
  const auto b = unhex(hex);
  std::copy(b.begin(), b.end(), t.begin());
  return t;
}

TEST(Authenticator, MatchesRfc4231TestVectors) {
  // RFC 4231 test cases 1-4 (keys of 20, 4, 20 and 25 bytes; none has 32).
  EXPECT_EQ(Authenticator(padded(std::vector<std::uint8_t>(20, 0x0b))).tag(bytes("Hi There")),
            expect_tag("b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"));
  EXPECT_EQ(Authenticator(padded(bytes("Jefe"))).tag(bytes("what do ya want for nothing?")),
            expect_tag("5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"));
  EXPECT_EQ(Authenticator(padded(std::vector<std::uint8_t>(20, 0xaa)))
                .tag(std::vector<std::uint8_t>(50, 0xdd)),
            expect_tag("773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe"));
  std::vector<std::uint8_t> k4;
  for (int i = 1; i <= 25; ++i) k4.push_back(static_cast<std::uint8_t>(i));
  EXPECT_EQ(Authenticator(padded(k4)).tag(std::vector<std::uint8_t>(50, 0xcd)),
            expect_tag("82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b"));
}

TEST(Authenticator, AgreesWithOpenSslOneShotHmacForRandomKeysAndSplits) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 500; ++i) {
    Key key{};
    for (auto& b : key) b = static_cast<std::uint8_t>(rng());
    std::vector<std::uint8_t> msg(rng() % 1500);
    for (auto& b : msg) b = static_cast<std::uint8_t>(rng());
    Tag expected{};
    unsigned int n = 0;
    ASSERT_NE(HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), msg.data(), msg.size(),
                   expected.data(), &n),
              nullptr);
    ASSERT_EQ(n, kTagBytes);
    const Authenticator auth(key);
    const std::size_t cut = msg.empty() ? 0 : rng() % (msg.size() + 1);
    const std::span<const std::uint8_t> all(msg);
    EXPECT_EQ(auth.tag(all), expected);
    EXPECT_EQ(auth.tag(all.first(cut), all.subspan(cut)), expected) << "split at " << cut;
    // Repeated use of one Authenticator gives the same tag (the pads are not consumed).
    EXPECT_EQ(auth.tag(all), expected);
    EXPECT_TRUE(auth.verify(all.first(cut), all.subspan(cut), expected));
    Tag wrong = expected;
    wrong[rng() % kTagBytes] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    EXPECT_FALSE(auth.verify(all, {}, wrong));
    EXPECT_FALSE(auth.verify(all, {}, std::span(expected).first(kTagBytes - 1)));
  }
}

TEST(Authenticator, CopyGivesTheSameTagsAndOutlivesTheOriginal) {
  Key key{};
  key[0] = 1;
  key[31] = 2;
  const auto msg = bytes("copy me");
  auto original = std::make_unique<Authenticator>(key);
  const Tag t = original->tag(msg);
  Authenticator copy(*original);
  EXPECT_EQ(copy.tag(msg), t);
  original.reset();
  EXPECT_EQ(copy.tag(msg), t);
  Authenticator copy_of_copy(copy);
  EXPECT_EQ(copy_of_copy.tag(msg), t);
  EXPECT_NE(Authenticator(Key{}).tag(msg), t);
}

// ---- open() on tampered datagrams -------------------------------------------------------------

std::vector<std::uint8_t> sealed_sample(const Authenticator& auth) {
  Command c{77, 0xabcdef, CommandKind::set_health_rate, encode_struct(SetHealthRate{25})};
  Header h{MessageType::command, 3, Role::ground_station, 0x1234, 99, 1'700'000'000'000'000'000};
  std::vector<std::uint8_t> out, scratch;
  seal_message(h, c, auth, out, scratch);
  return out;
}

// The first check that catches a flipped bit at `offset` of a datagram of `size` bytes.
DropReason expected_reason(std::size_t offset) {
  if (offset < 2) return DropReason::bad_magic;
  if (offset == 2) return DropReason::bad_version;
  if (offset == 7 || offset == 8 || offset == 9) return DropReason::bad_length;
  return DropReason::bad_tag;
}

TEST(Open, EverySingleBitFlipIsCaughtByTheFirstCheckThatCanSeeIt) {
  const Authenticator auth(Key{9});
  const auto good = sealed_sample(auth);
  ASSERT_TRUE(open(good, auth).ok());
  int by_tag = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto d = good;
      d[i] ^= static_cast<std::uint8_t>(1u << bit);
      auto r = open(d, auth);
      ASSERT_FALSE(r.ok()) << "byte " << i << " bit " << bit;
      ASSERT_EQ(r.error(), expected_reason(i))
          << "byte " << i << " bit " << bit << ": " << to_string(r.error());
      by_tag += r.error() == DropReason::bad_tag;
    }
  }
  // Header bytes 3-6 and 10-25, the whole payload and the whole tag: only the tag can tell.
  EXPECT_EQ(by_tag, 8 * static_cast<int>(good.size() - 6));
}

TEST(Open, WrongKeyIsBadTag) {
  const Authenticator ours(Key{1});
  std::mt19937_64 rng(8);
  for (int i = 0; i < 100; ++i) {
    Key other{};
    for (auto& b : other) b = static_cast<std::uint8_t>(rng());
    const auto d = sealed_sample(Authenticator(other));
    auto r = open(d, ours);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), DropReason::bad_tag);
  }
  // A key differing in a single bit is just as foreign.
  Key near{1};
  near[31] ^= 0x80;
  EXPECT_EQ(open(sealed_sample(Authenticator(near)), ours).error(), DropReason::bad_tag);
}

TEST(Open, SwappedTagsAndSplicedPayloadsAreBadTag) {
  const Authenticator auth(Key{4});
  std::vector<std::uint8_t> a, b, scratch;
  Header h;
  h.sender = Role::agent;
  seal_message(h, Heartbeat{1, 2, 3, 4}, auth, a, scratch);
  h.seq = 2;
  seal_message(h, Heartbeat{1, 2, 3, 5}, auth, b, scratch);
  ASSERT_EQ(a.size(), b.size());
  auto spliced = a;  // a's header with b's payload and tag
  std::copy(b.begin() + kHeaderBytes, b.end(), spliced.begin() + kHeaderBytes);
  EXPECT_EQ(open(spliced, auth).error(), DropReason::bad_tag);
  auto retagged = a;  // a with b's tag
  std::copy(b.end() - kTagBytes, b.end(), retagged.end() - kTagBytes);
  EXPECT_EQ(open(retagged, auth).error(), DropReason::bad_tag);
}

// ---- key files ------------------------------------------------------------------------------

class KeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/vireo-keyfile-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text, mode_t mode) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    ::chmod(p.c_str(), mode);
    return p;
  }
  fs::path dir_;
};

const std::string kHex = "00112233445566778899aabbccddeeff0123456789abcdefFEDCBA9876543210";

TEST_F(KeyFile, LoadsSixtyFourHexCharactersWithSurroundingWhitespace) {
  const auto p = write("k", "  " + kHex + "\n\n", 0600);
  auto key = load_key_file(p);
  ASSERT_TRUE(key.ok()) << key.error();
  EXPECT_EQ((*key)[0], 0x00);
  EXPECT_EQ((*key)[1], 0x11);
  EXPECT_EQ((*key)[15], 0xff);
  EXPECT_EQ((*key)[24], 0xfe);
  EXPECT_EQ((*key)[31], 0x10);
  EXPECT_TRUE(load_key_file(write("k400", kHex, 0400)).ok());
}

TEST_F(KeyFile, MissingFileIsNamed) {
  const auto p = dir_ / "nope.key";
  auto key = load_key_file(p);
  ASSERT_FALSE(key.ok());
  EXPECT_THAT(key.error(), HasSubstr(p.string()));
  EXPECT_THAT(key.error(), HasSubstr("No such file"));
}

TEST_F(KeyFile, UnreadableFileIsNamed) {
  fs::path p;
  if (::geteuid() == 0) {
    // root reads any mode; /proc/self/mem is a regular 0600 file whose first page cannot be read.
    p = "/proc/self/mem";
  } else {
    p = write("locked", kHex, 0200);
  }
  auto key = load_key_file(p);
  ASSERT_FALSE(key.ok());
  EXPECT_THAT(key.error(), HasSubstr(p.string()));
  EXPECT_THAT(key.error(), HasSubstr("cannot be read"));
}

TEST_F(KeyFile, ReadableByOthersSaysChmod) {
  for (const mode_t mode : {0644, 0640, 0604, 0660}) {
    const auto p = write("open" + std::to_string(mode), kHex, mode);
    auto key = load_key_file(p);
    ASSERT_FALSE(key.ok()) << std::oct << mode;
    EXPECT_THAT(key.error(), HasSubstr(p.string()));
    EXPECT_THAT(key.error(), HasSubstr("chmod 600"));
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
    EXPECT_THAT(key.error(), HasSubstr(octal));
  }
}

TEST_F(KeyFile, WrongLengthSaysHowLong) {
  const auto shorter = write("short", kHex.substr(1), 0600);
  auto key = load_key_file(shorter);
  ASSERT_FALSE(key.ok());
  EXPECT_THAT(key.error(), HasSubstr(shorter.string()));
  EXPECT_THAT(key.error(), HasSubstr("expected 64 hex characters"));
  EXPECT_THAT(key.error(), HasSubstr("found 63"));
  const auto longer = write("long", kHex + "00", 0600);
  EXPECT_THAT(load_key_file(longer).error(), HasSubstr("found 66"));
  const auto empty = write("empty", "", 0600);
  EXPECT_THAT(load_key_file(empty).error(), HasSubstr("found 0"));
  // A file that is not a key at all (someone passed the wrong path) is refused without reading
  // it all into memory.
  const auto big = write("big", std::string(1 << 20, 'a'), 0600);
  auto r = load_key_file(big);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr(big.string()));
  EXPECT_THAT(r.error(), HasSubstr("too long"));
}

TEST_F(KeyFile, NonHexCharacterIsPointedAt) {
  std::string text = kHex;
  text[9] = 'g';
  const auto p = write("nonhex", text, 0600);
  auto key = load_key_file(p);
  ASSERT_FALSE(key.ok());
  EXPECT_THAT(key.error(), HasSubstr(p.string()));
  EXPECT_THAT(key.error(), HasSubstr("character 10 is not a hex digit"));
  text = kHex;
  text[2] = 'x';
  EXPECT_THAT(parse_key_hex(text).error(), HasSubstr("character 3 is not a hex digit"));
  text = kHex;
  text[40] = ' ';  // whitespace inside the key is not trimmed
  EXPECT_THAT(parse_key_hex(text).error(), HasSubstr("character 41 is not a hex digit"));
}

TEST_F(KeyFile, DirectoryIsNotAKeyFile) {
  auto key = load_key_file(dir_);
  ASSERT_FALSE(key.ok());
  EXPECT_THAT(key.error(), HasSubstr(dir_.string()));
  EXPECT_THAT(key.error(), HasSubstr("not a regular file"));
}

TEST_F(KeyFile, GenerateMakesMode0600AndRefusesToOverwrite) {
  const auto p = dir_ / "new.key";
  auto made = generate_key_file(p);
  ASSERT_TRUE(made.ok()) << made.error();
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(fs::file_size(p), 65u);  // 64 hex characters and a newline
  auto loaded = load_key_file(p);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(*loaded, *made);

  auto again = generate_key_file(p);
  ASSERT_FALSE(again.ok());
  EXPECT_THAT(again.error(), HasSubstr(p.string()));
  EXPECT_THAT(again.error(), HasSubstr("exists"));
  EXPECT_EQ(*load_key_file(p), *made) << "the existing key was overwritten";

  auto second = generate_key_file(dir_ / "second.key");
  ASSERT_TRUE(second.ok());
  EXPECT_NE(*second, *made);

  auto nowhere = generate_key_file(dir_ / "no" / "such" / "dir.key");
  ASSERT_FALSE(nowhere.ok());
  EXPECT_THAT(nowhere.error(), HasSubstr("dir.key"));
}

}  // namespace
}  // namespace vireo::protocol
