// Decoding a thumbnail_jpeg transfer into a picture, and the reasons when it cannot be.
#include <gtest/gtest.h>

#include <QBuffer>
#include <QImage>

#include "link/thumbnail_frame.h"
#include "protocol/thumbnail.h"

namespace vireo::gstest {
namespace {

std::vector<std::uint8_t> jpeg_of(int width, int height) {
  QImage image(width, height, QImage::Format_RGB32);
  image.fill(QColor(10, 120, 240));
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  EXPECT_TRUE(image.save(&buffer, "JPEG", 80));
  return {bytes.begin(), bytes.end()};
}

protocol::ThumbnailInfo info_of(int width, int height) {
  protocol::ThumbnailInfo info;
  info.camera = "cam_omni";
  info.frame_sequence = 42;
  info.full_width = 640;
  info.full_height = 480;
  info.width = static_cast<std::uint16_t>(width);
  info.height = static_cast<std::uint16_t>(height);
  return info;
}

TEST(ThumbnailFrame, DecodesTheHeaderAndThePicture) {
  const auto bytes = protocol::encode_thumbnail(info_of(160, 120), jpeg_of(160, 120));
  auto frame = gslink::decode_thumbnail_frame(bytes);
  ASSERT_TRUE(frame) << frame.error().toStdString();
  EXPECT_EQ(frame->info.frame_sequence, 42u);
  EXPECT_EQ(frame->image.size(), QSize(160, 120));
  const QColor c = frame->image.pixelColor(80, 60);
  EXPECT_NEAR(c.blue(), 240, 8);
  EXPECT_NEAR(c.green(), 120, 8);
}

TEST(ThumbnailFrame, SaysWhyATransferIsNotAThumbnail) {
  auto bytes = protocol::encode_thumbnail(info_of(160, 120), jpeg_of(160, 120));
  const std::size_t jpeg_size = jpeg_of(160, 120).size();
  bytes.pop_back();
  EXPECT_EQ(gslink::decode_thumbnail_frame(bytes).error().toStdString(),
            "thumbnail: jpeg_bytes " + std::to_string(jpeg_size) + " but " +
                std::to_string(jpeg_size - 1) + " follow");
  EXPECT_EQ(gslink::decode_thumbnail_frame(
                protocol::encode_thumbnail(info_of(160, 120), std::vector<std::uint8_t>(500, 7)))
                .error(),
            "thumbnail: the JPEG does not decode");
  EXPECT_EQ(gslink::decode_thumbnail_frame(
                protocol::encode_thumbnail(info_of(320, 240), jpeg_of(160, 120)))
                .error(),
            "thumbnail: JPEG is 160x120 but the header says 320x240");
  EXPECT_TRUE(gslink::decode_thumbnail_frame({}).error().startsWith("thumbnail: malformed"));
}

}  // namespace
}  // namespace vireo::gstest
