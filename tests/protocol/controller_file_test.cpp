// The controller_file transfer framing (get_controller's answer): exact round trip, and every
// inconsistency named.
#include "protocol/controller_file.h"

#include <gtest/gtest.h>

#include "protocol/codec.h"

namespace vireo::protocol {
namespace {

ControllerFileInfo info() {
  ControllerFileInfo i;
  i.slot = "pan";
  i.version = 7;
  i.running = 1;
  i.sha256.assign(32, 0xab);
  i.held = {{3}, {5}, {7}};
  return i;
}

TEST(ControllerFile, RoundTripsByteForByteAndCarriesMoreThan64KiB) {
  std::string text(100'000, ' ');
  for (std::size_t k = 0; k < text.size(); ++k) text[k] = static_cast<char>(k * 7 + 3);
  const auto bytes = encode_controller_file(info(), text);
  auto f = decode_controller_file(bytes);
  ASSERT_TRUE(f.ok()) << f.error();
  ControllerFileInfo expected = info();
  expected.file_bytes = 100'000;
  EXPECT_EQ(f->info, expected);
  EXPECT_EQ(f->text, text);
}

TEST(ControllerFile, TruncatedOrPaddedTransfersAreRefusedWithTheSizes) {
  auto bytes = encode_controller_file(info(), std::string(900, '{'));
  bytes.pop_back();
  auto f = decode_controller_file(bytes);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error(), "controller_file: file_bytes 900 but 899 follow");
  bytes.push_back(1);
  bytes.push_back(2);
  f = decode_controller_file(bytes);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error(), "controller_file: file_bytes 900 but 901 follow");
}

TEST(ControllerFile, AHeaderCutShortNamesTheFieldAndAShortHashIsRefused) {
  const auto bytes = encode_controller_file(info(), "{}");
  auto f = decode_controller_file(std::span(bytes).first(6));
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error(), "controller_file: malformed header at version");
  ControllerFileInfo short_hash = info();
  short_hash.sha256.resize(4);
  f = decode_controller_file(encode_controller_file(short_hash, "{}"));
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error(), "controller_file: sha256 has 4 bytes, not 32");
}

}  // namespace
}  // namespace vireo::protocol
