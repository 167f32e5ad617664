/// @file
/// One thumbnail as the GUI gets it: the agent's ThumbnailInfo, the decoded picture and when it
/// arrived. A plain value (QImage is implicitly shared and safe to create off the GUI thread).
#pragma once

#include <QImage>
#include <QString>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "base/result.h"
#include "protocol/schema.h"

namespace vireo::gslink {

struct ThumbnailFrame {
  protocol::ThumbnailInfo info;
  QImage image;  ///< decoded JPEG, info.width x info.height
  std::shared_ptr<const std::vector<std::uint8_t>> jpeg;  ///< as it came, for the recording
  std::int64_t arrived_ns = 0;  ///< steady clock (link::steady_now_ns): transfer complete
  float rtt_ms = -1;            ///< the link's RTT then; -1 = unknown
  std::uint32_t transfer_id = 0;
};

/// The thumbnail in a thumbnail_jpeg transfer, decoded (protocol::decode_thumbnail, then the
/// JPEG), or why not: the header's reason, "thumbnail: the JPEG does not decode", or a JPEG
/// whose size differs from the header's. Safe on any thread.
base::Result<ThumbnailFrame, QString> decode_thumbnail_frame(std::span<const std::uint8_t> bytes);

}  // namespace vireo::gslink
