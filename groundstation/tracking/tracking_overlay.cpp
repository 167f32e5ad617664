#include "tracking/tracking_overlay.h"

#include <QFontMetrics>
#include <QPainter>
#include <QPen>

#include "tracking/selection.h"

namespace vireo::gstracking {

QString tracker_state_name(std::uint8_t state) {
  switch (static_cast<TrackerState>(state)) {
    case TrackerState::idle:
      return QStringLiteral("idle");
    case TrackerState::tracking:
      return QStringLiteral("tracking");
    case TrackerState::coasting:
      return QStringLiteral("coasting");
    case TrackerState::lost:
      return QStringLiteral("lost");
  }
  return QStringLiteral("state %1").arg(state);
}

QColor tracker_state_colour(std::uint8_t state) {
  switch (static_cast<TrackerState>(state)) {
    case TrackerState::tracking:
      return {40, 220, 60};
    case TrackerState::coasting:
      return {255, 191, 0};
    case TrackerState::lost:
      return {255, 60, 60};
    case TrackerState::idle:
      break;
  }
  return {160, 160, 160};
}

TrackingOverlay::TrackingOverlay(std::shared_ptr<const TrackingStateRing> states,
                                 TemplateSelector* selector)
    : states_(std::move(states)), selector_(selector) {}

void TrackingOverlay::paint(QPainter& painter, const gslive::FrameMapping& map,
                            const gslink::ThumbnailFrame& frame) {
  if (frame.info.camera != kTrackingCamera) return;
  painter.save();
  const protocol::TrackingState* s =
      states_ ? states_->best_match(frame.info.frame_sequence, frame.info.stamp_ns) : nullptr;
  if (s && static_cast<TrackerState>(s->state) != TrackerState::idle) {
    const QColor colour = tracker_state_colour(s->state);
    // Dashed while coasting: the box is a prediction, not a measurement.
    const bool predicted = static_cast<TrackerState>(s->state) == TrackerState::coasting;
    // The box is in continuous full-resolution pixels already (x .. x+w covers pixels x..x+w-1).
    const QRectF box =
        map.toWidget(QRectF(s->box_x_px, s->box_y_px, s->box_width_px, s->box_height_px));
    painter.setPen(QPen(colour, 2, predicted ? Qt::DashLine : Qt::SolidLine));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(box);
    // The tracker's centre is in pixel-centre coordinates (pixel (0, 0) is centred at 0, 0),
    // the mapping's in continuous ones: half a pixel apart.
    const QPointF c = map.toWidget(QPointF(s->u_px + 0.5, s->v_px + 0.5));
    constexpr double kArmPx = 6;  // on screen
    painter.drawLine(c - QPointF(kArmPx, kArmPx), c + QPointF(kArmPx, kArmPx));
    painter.drawLine(c - QPointF(kArmPx, -kArmPx), c + QPointF(kArmPx, -kArmPx));
    const QString label =
        s->reason.empty() ? tracker_state_name(s->state) : QString::fromStdString(s->reason);
    const QFontMetrics fm(painter.font());
    const QPointF at = box.bottomLeft() + QPointF(0, fm.ascent() + 2);
    painter.setPen(colour);
    painter.drawText(at, label);
  }
  if (selector_) {
    if (const auto band = selector_->dragBoxPx()) {
      painter.setPen(QPen(kRubberBand, 1.5));
      painter.setBrush(QColor(kRubberBand.red(), kRubberBand.green(), kRubberBand.blue(), 40));
      painter.drawRect(map.toWidget(*band));
    }
  }
  painter.restore();
}

}  // namespace vireo::gstracking
