/// @file
/// Something drawn over the live picture in full-resolution frame pixels: the skyline ellipse,
/// the tracked box, the operator's selection. ThumbnailView calls paint() after the picture, with
/// the mapping of the moment, so an overlay never needs to know the widget's size or the
/// thumbnail's scale.
#pragma once

#include "link/thumbnail_frame.h"
#include "live/frame_mapping.h"

class QPainter;

namespace vireo::gslive {

class FrameOverlay {
 public:
  virtual ~FrameOverlay() = default;
  /// Draws with `painter` (widget coordinates, clipped to the picture); `map` converts frame
  /// pixels to widget coordinates; `frame` is the thumbnail on screen. GUI thread.
  virtual void paint(QPainter& painter, const FrameMapping& map,
                     const gslink::ThumbnailFrame& frame) = 0;
};

/// A small cross at the frame centre (full_width / 2, full_height / 2): where the tracker
/// steers the target to.
class CentreCrosshair : public FrameOverlay {
 public:
  void paint(QPainter& painter, const FrameMapping& map,
             const gslink::ThumbnailFrame& frame) override;
};

}  // namespace vireo::gslive
