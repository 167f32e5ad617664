#include "attitude/skyline_overlay.h"

#include <QFontMetrics>
#include <QPainter>
#include <QPen>

#include <cassert>
#include <cmath>
#include <numbers>

namespace vireo::gsattitude {

QColor skyline_colour(bool valid) {
  return valid ? QColor(0, 230, 0) : QColor(255, 40, 40);
}

QPointF estimator_to_frame_px(double u_px, double v_px) {
  return {u_px + 0.5, v_px + 0.5};
}

QPolygonF skyline_ellipse_frame_px(const protocol::AttitudeEstimate& e, int vertices) {
  QPolygonF poly;
  if (!(e.ellipse_a_px > 0 && e.ellipse_b_px > 0) || vertices < 3) return poly;
  const QPointF c = estimator_to_frame_px(e.ellipse_cx_px, e.ellipse_cy_px);
  const double ca = std::cos(e.ellipse_angle_rad), sa = std::sin(e.ellipse_angle_rad);
  poly.reserve(vertices);
  for (int i = 0; i < vertices; ++i) {
    const double th = 2 * std::numbers::pi * i / vertices;
    const double x = e.ellipse_a_px * std::cos(th), y = e.ellipse_b_px * std::sin(th);
    poly.append(c + QPointF(ca * x - sa * y, sa * x + ca * y));
  }
  return poly;
}

SkylineOverlay::SkylineOverlay(std::shared_ptr<const EstimateRing> estimates)
    : estimates_(std::move(estimates)) {
  assert(estimates_);
}

const protocol::AttitudeEstimate* SkylineOverlay::estimateFor(
    const gslink::ThumbnailFrame& frame) const {
  if (frame.info.camera != kOmniCamera) return nullptr;
  return estimates_->closest(frame.info.stamp_ns, kMaxStampDiffNs);
}

void SkylineOverlay::paint(QPainter& painter, const gslive::FrameMapping& map,
                           const gslink::ThumbnailFrame& frame) {
  if (!map.valid()) return;
  const protocol::AttitudeEstimate* e = estimateFor(frame);
  if (!e) return;
  const QColor colour = skyline_colour(e->valid != 0);
  painter.save();
  // The points first, as dark-rimmed beads, then the ellipse over them: the points used lie on
  // it, so the line stays whole and a point off it still shows.
  painter.setPen(QPen(QColor(0, 0, 0, 200), 1));
  painter.setBrush(colour);
  for (const protocol::PixelPoint& p : e->skyline) {
    painter.drawEllipse(map.toWidget(estimator_to_frame_px(p.u, p.v)), kPointPx, kPointPx);
  }
  // Mapped vertex by vertex rather than through a painter transform: the thumbnail's height is
  // rounded, so the vertical scale can differ from the horizontal one by a fraction of a pixel.
  QPolygonF ellipse = skyline_ellipse_frame_px(*e);
  for (QPointF& p : ellipse) p = map.toWidget(p);
  painter.setBrush(Qt::NoBrush);
  painter.setPen(QPen(colour, kLinePx));
  if (!ellipse.isEmpty()) painter.drawPolygon(ellipse);
  if (!e->valid) {
    // Along the bottom of the picture, on a dark band (the video label owns the top).
    const QString text = QString::fromStdString(e->reason);
    const QFontMetrics fm(painter.font());
    const QRectF image = map.imageRect();
    const QRectF band(image.left(), image.bottom() - fm.height() - 8, image.width(),
                      fm.height() + 8);
    painter.fillRect(band, QColor(0, 0, 0, 160));
    painter.setPen(colour);
    painter.drawText(band.adjusted(6, 0, -6, 0), Qt::AlignLeft | Qt::AlignVCenter,
                     fm.elidedText(text, Qt::ElideRight, static_cast<int>(band.width()) - 12));
  }
  painter.restore();
}

}  // namespace vireo::gsattitude
