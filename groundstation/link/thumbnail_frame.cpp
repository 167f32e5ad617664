#include "link/thumbnail_frame.h"

#include "protocol/thumbnail.h"

namespace vireo::gslink {

base::Result<ThumbnailFrame, QString> decode_thumbnail_frame(std::span<const std::uint8_t> bytes) {
  auto thumbnail = protocol::decode_thumbnail(bytes);
  if (!thumbnail) return QString::fromStdString(thumbnail.error());
  ThumbnailFrame frame;
  frame.info = std::move(thumbnail.value().info);
  auto jpeg = std::make_shared<const std::vector<std::uint8_t>>(std::move(thumbnail.value().jpeg));
  frame.image = QImage::fromData(jpeg->data(), static_cast<int>(jpeg->size()), "JPEG");
  frame.jpeg = std::move(jpeg);
  if (frame.image.isNull()) return QStringLiteral("thumbnail: the JPEG does not decode");
  if (frame.image.width() != frame.info.width || frame.image.height() != frame.info.height) {
    return QStringLiteral("thumbnail: JPEG is %1x%2 but the header says %3x%4")
        .arg(frame.image.width())
        .arg(frame.image.height())
        .arg(frame.info.width)
        .arg(frame.info.height);
  }
  return frame;
}

}  // namespace vireo::gslink
