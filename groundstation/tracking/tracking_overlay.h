/// @file
/// The tracker on the live picture of the tracking camera: the tracked box and target centre of
/// the TrackingState that belongs to the thumbnail on screen (TrackingStateRing::best_match),
/// green while tracking, amber coasting, red lost (with the tracker's reason), nothing when idle;
/// and the operator's rubber band while a TemplateSelector drag is on. Other cameras: nothing.
#pragma once

#include <QColor>
#include <QPointer>

#include <memory>

#include "live/frame_overlay.h"
#include "tracking/template_selector.h"
#include "tracking/tracking_state_ring.h"

namespace vireo::gstracking {

/// TrackingState.state values (protocol/schema.h).
enum class TrackerState : std::uint8_t { idle = 0, tracking = 1, coasting = 2, lost = 3 };
/// "idle", "tracking", "coasting", "lost", or "state N" for an unknown value.
QString tracker_state_name(std::uint8_t state);
/// Green, amber, red; grey for idle and unknown values.
QColor tracker_state_colour(std::uint8_t state);

class TrackingOverlay : public gslive::FrameOverlay {
 public:
  /// Colour of the operator's rubber band.
  static inline const QColor kRubberBand{0, 200, 255};

  /// `states` is shared with the panel that fills it; `selector` may be null or go away first.
  TrackingOverlay(std::shared_ptr<const TrackingStateRing> states, TemplateSelector* selector);

  void paint(QPainter& painter, const gslive::FrameMapping& map,
             const gslink::ThumbnailFrame& frame) override;

 private:
  std::shared_ptr<const TrackingStateRing> states_;
  QPointer<TemplateSelector> selector_;
};

}  // namespace vireo::gstracking
