/// @file
/// SurfaceView: a heat map of a controller's output surface (surface.h) with labelled axes, a
/// colour bar, a marker (e.g. where an edit changes the output most) and the live operating
/// point's fading trail. The heat map is rendered into a QImage once per setSurface() or scale
/// change and drawn scaled, so a paint costs one image blit and a short polyline. GUI thread only.
#pragma once

#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QWidget>

#include <cstdint>
#include <deque>

#include "fuzzyview/surface.h"

namespace vireo::gsfuzzyview {

/// The diverging colour map: blue for -max_abs (and below), white for 0, red for +max_abs (and
/// above); grey for a non-finite z. Precondition: max_abs > 0.
QRgb diverging_colour(double z, double max_abs);

class SurfaceView : public QWidget {
  Q_OBJECT

 public:
  /// The trail keeps at most this many points (a few seconds at 30 Hz), whatever its seconds.
  static constexpr std::size_t kMaxTrailPoints = 300;

  explicit SurfaceView(QWidget* parent = nullptr);

  /// Renders the heat map into the cached image once. Labels carry name and unit, e.g.
  /// "err_u_px [px]"; z_label goes on the colour bar.
  void setSurface(const Surface& s, const QString& x_label, const QString& y_label,
                  const QString& z_label);
  const Surface& surface() const { return surface_; }
  /// The colour bar's half-span: red at +max_abs, blue at -max_abs. 0 = auto (max |z|), so two
  /// views (edited, running) can share one scale.
  void setSymmetricScale(double max_abs);
  /// The half-span in use (auto resolved; 1 for an all-zero surface).
  double scale() const { return scale_; }
  /// A cross at (x, y), e.g. where the largest change is; NaN hides it.
  void setMarker(double x, double y);
  /// The live trail. Only calls update() (Qt coalesces repaints), so 30 Hz costs nothing until
  /// the next paint. Points older than the trail's seconds before the newest are dropped; a time
  /// before the newest point's (a new session) starts a new trail.
  void addOperatingPoint(double x, double y, std::int64_t t_ns);
  void setTrailSeconds(double s);  ///< default 5 s
  void clearTrail();
  std::size_t trailSize() const { return trail_.size(); }

  /// Surface coordinates to widget pixels: (x_min, y_min) is the plot area's bottom left, (x_max,
  /// y_max) its top right. Outside the range, the point is outside the plot area.
  QPointF toWidget(double x, double y) const;
  /// Where the heat map is drawn, inside the axes and the colour bar.
  QRectF plotArea() const;

  QSize sizeHint() const override { return {480, 360}; }
  QSize minimumSizeHint() const override { return {240, 180}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  struct TrailPoint {
    double x, y;
    std::int64_t t_ns;
  };
  void renderImage();
  void dropOldPoints();

  Surface surface_;
  QString x_label_, y_label_, z_label_;
  double fixed_scale_ = 0;  ///< 0 = auto
  double scale_ = 1;
  QImage image_;  ///< n x n, row 0 = y_max (top)
  double marker_x_, marker_y_;
  std::deque<TrailPoint> trail_;
  double trail_seconds_ = 5;
};

}  // namespace vireo::gsfuzzyview
