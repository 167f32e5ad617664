// The thumbnail transfer framing: exact round trip, and every inconsistency named.
#include "protocol/thumbnail.h"

#include <gtest/gtest.h>

#include "protocol/codec.h"

namespace vireo::protocol {
namespace {

ThumbnailInfo info() {
  ThumbnailInfo i;
  i.camera = "cam_omni";
  i.frame_sequence = 1234;
  i.stamp_ns = 82'333'333'333;
  i.full_width = 640;
  i.full_height = 480;
  i.width = 320;
  i.height = 240;
  i.encode_us = 950;
  return i;
}

TEST(Thumbnail, RoundTripsExactlyAndCarriesMoreThan64KiB) {
  std::vector<std::uint8_t> jpeg(100'000);
  for (std::size_t k = 0; k < jpeg.size(); ++k) jpeg[k] = static_cast<std::uint8_t>(k * 7 + 3);
  const auto bytes = encode_thumbnail(info(), jpeg);
  auto t = decode_thumbnail(bytes);
  ASSERT_TRUE(t.ok()) << t.error();
  ThumbnailInfo expected = info();
  expected.jpeg_bytes = 100'000;
  EXPECT_EQ(t->info, expected);
  EXPECT_EQ(t->jpeg, jpeg);
}

TEST(Thumbnail, TruncatedOrPaddedTransfersAreRefusedWithTheSizes) {
  const std::vector<std::uint8_t> jpeg(4000, 9);
  auto bytes = encode_thumbnail(info(), jpeg);
  bytes.pop_back();
  auto t = decode_thumbnail(bytes);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error(), "thumbnail: jpeg_bytes 4000 but 3999 follow");
  bytes.push_back(1);
  bytes.push_back(2);
  t = decode_thumbnail(bytes);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error(), "thumbnail: jpeg_bytes 4000 but 4001 follow");
}

TEST(Thumbnail, AHeaderCutShortNamesTheField) {
  const auto bytes = encode_thumbnail(info(), {});
  auto t = decode_thumbnail(std::span(bytes).first(12));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error(), "thumbnail: malformed header at frame_sequence");
  ThumbnailInfo zero = info();
  zero.width = 0;
  t = decode_thumbnail(encode_thumbnail(zero, std::vector<std::uint8_t>(3, 1)));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error(), "thumbnail: zero size");
}

}  // namespace
}  // namespace vireo::protocol
