/// @file
/// The skyline over the omni camera's live picture: the horizon ellipse the attitude estimator
/// fitted and the skyline points it used, in full-resolution pixels, from the estimate of the
/// frame on screen (matched by stamp in the panel's EstimateRing). Green when the estimate is
/// valid; red, with the reason written along the bottom of the picture, when it is not; nothing
/// for other cameras or when no estimate lies within kMaxStampDiffNs of the frame. GUI thread only.
#pragma once

#include <QColor>
#include <QPointF>
#include <QPolygonF>

#include <cstdint>
#include <memory>

#include "attitude/estimate_ring.h"
#include "live/frame_overlay.h"
#include "protocol/schema.h"

namespace vireo::gsattitude {

/// The camera whose pictures the skyline belongs to.
inline constexpr char kOmniCamera[] = "cam_omni";

/// Green (valid) or red (not).
QColor skyline_colour(bool valid);

/// An estimator pixel (pixel centres at integer coordinates, OpenCV's convention) in
/// FrameMapping's continuous frame pixels (pixel (i, j) covers [i, i+1) x [j, j+1)): + 0.5.
QPointF estimator_to_frame_px(double u_px, double v_px);

/// The fitted ellipse as a closed polygon of `vertices` points in continuous frame pixels:
/// centre (cx, cy), semi-axis a along ellipse_angle_rad from the u axis (towards +v, i.e.
/// clockwise on screen), semi-axis b across it. Empty when the estimate has no ellipse (a or b 0).
QPolygonF skyline_ellipse_frame_px(const protocol::AttitudeEstimate& estimate, int vertices = 144);

class SkylineOverlay : public gslive::FrameOverlay {
 public:
  /// Farther than this from the frame's stamp, an estimate is not of that frame (or of one near
  /// enough to stand for it): nothing is drawn.
  static constexpr std::int64_t kMaxStampDiffNs = 500'000'000;
  static constexpr double kLinePx = 2;   ///< ellipse pen, widget pixels whatever the zoom
  static constexpr double kPointPx = 3;  ///< radius of a skyline point, widget pixels

  /// Precondition: `estimates` is not null.
  explicit SkylineOverlay(std::shared_ptr<const EstimateRing> estimates);

  void paint(QPainter& painter, const gslive::FrameMapping& map,
             const gslink::ThumbnailFrame& frame) override;

  /// The estimate paint() would draw over `frame`, or nullptr.
  const protocol::AttitudeEstimate* estimateFor(const gslink::ThumbnailFrame& frame) const;

 private:
  std::shared_ptr<const EstimateRing> estimates_;
};

}  // namespace vireo::gsattitude
