#include "live/frame_mapping.h"

#include <algorithm>

namespace vireo::gslive {

FrameMapping::FrameMapping(QSizeF widget_size, QSizeF image_size, QSizeF full_size)
    : full_(full_size) {
  if (widget_size.isEmpty() || image_size.isEmpty() || full_size.isEmpty()) return;
  const double scale = std::min(widget_size.width() / image_size.width(),
                                widget_size.height() / image_size.height());
  const QSizeF drawn = image_size * scale;
  rect_ = QRectF(QPointF((widget_size.width() - drawn.width()) / 2,
                         (widget_size.height() - drawn.height()) / 2),
                 drawn);
  valid_ = true;
}

QPointF FrameMapping::toFrame(QPointF widget) const {
  return {(widget.x() - rect_.x()) * full_.width() / rect_.width(),
          (widget.y() - rect_.y()) * full_.height() / rect_.height()};
}

QPointF FrameMapping::toWidget(QPointF frame) const {
  return {rect_.x() + frame.x() * rect_.width() / full_.width(),
          rect_.y() + frame.y() * rect_.height() / full_.height()};
}

QRectF FrameMapping::toFrame(const QRectF& widget) const {
  return QRectF(toFrame(widget.topLeft()), toFrame(widget.bottomRight()));
}

QRectF FrameMapping::toWidget(const QRectF& frame) const {
  return QRectF(toWidget(frame.topLeft()), toWidget(frame.bottomRight()));
}

}  // namespace vireo::gslive
