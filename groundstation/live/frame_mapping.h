/// @file
/// Where a frame is drawn in a widget, and the map between widget coordinates and the frame's
/// full-resolution pixels. Overlays (skyline ellipse, tracked box, crosshair) and the operator's
/// drag-to-select box work in full-resolution pixels and go through this to be drawn or sent.
#pragma once

#include <QPointF>
#include <QRectF>
#include <QSizeF>

namespace vireo::gslive {

/// Fits a picture of `image_size` into `widget_size`, centred, keeping the picture's aspect
/// (letterbox or pillarbox bars on the free sides). Frame pixels are continuous: (0, 0) is the
/// top-left corner of the top-left pixel and pixel (i, j) covers [i, i+1) x [j, j+1), so a box
/// (x, y, w, h) maps corner to corner. A plain value; no Qt widgets involved.
class FrameMapping {
 public:
  /// An empty mapping: nothing drawn (valid() is false).
  FrameMapping() = default;
  /// `image_size`: the thumbnail's pixels (its aspect decides the drawn rectangle);
  /// `full_size`: the frame's full resolution (what the thumbnail was scaled down from).
  FrameMapping(QSizeF widget_size, QSizeF image_size, QSizeF full_size);

  bool valid() const { return valid_; }
  /// Where the picture is drawn, in widget coordinates.
  QRectF imageRect() const { return rect_; }
  QSizeF fullSize() const { return full_; }
  /// Widget pixels per full-resolution pixel, horizontally (vertically it is the same up to the
  /// rounding of the thumbnail's height).
  double widgetPerFramePx() const { return valid_ ? rect_.width() / full_.width() : 0; }

  /// Precondition for these: valid().
  QPointF toFrame(QPointF widget) const;
  QPointF toWidget(QPointF frame) const;
  QRectF toFrame(const QRectF& widget) const;
  QRectF toWidget(const QRectF& frame) const;
  /// True if `widget` falls on the picture (not on the bars).
  bool onImage(QPointF widget) const { return valid_ && rect_.contains(widget); }

 private:
  bool valid_ = false;
  QRectF rect_;
  QSizeF full_;
};

}  // namespace vireo::gslive
