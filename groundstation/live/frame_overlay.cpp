#include "live/frame_overlay.h"

#include <QPainter>
#include <QPen>

namespace vireo::gslive {

void CentreCrosshair::paint(QPainter& painter, const FrameMapping& map,
                            const gslink::ThumbnailFrame&) {
  const QSizeF full = map.fullSize();
  const QPointF c = map.toWidget(QPointF(full.width() / 2, full.height() / 2));
  constexpr double kArmPx = 10;  // on screen, whatever the zoom
  painter.setPen(QPen(QColor(255, 255, 255, 170), 1));
  painter.drawLine(c - QPointF(kArmPx, 0), c + QPointF(kArmPx, 0));
  painter.drawLine(c - QPointF(0, kArmPx), c + QPointF(0, kArmPx));
}

}  // namespace vireo::gslive
