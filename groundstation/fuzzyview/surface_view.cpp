#include "fuzzyview/surface_view.h"

#include <QLinearGradient>
#include <QPaintEvent>
#include <QPainter>
#include <QPolygonF>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vireo::gsfuzzyview {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Room for the tick labels and axis titles around the plot, and for the colour bar on the right.
constexpr double kLeft = 64, kTop = 12, kRight = 92, kBottom = 44;
constexpr double kBarGap = 12, kBarWidth = 14;
constexpr int kTicks = 5;

// Colorbrewer RdBu's ends: readable on white, and distinguishable for red-green colour blindness.
constexpr int kBlue[3] = {33, 102, 172};
constexpr int kRed[3] = {178, 24, 43};
const QColor kNanColour(160, 160, 160);

QString number(double v) {
  return QString::number(std::abs(v) < 1e-12 ? 0.0 : v, 'g', 4);
}

}  // namespace

QRgb diverging_colour(double z, double max_abs) {
  if (!std::isfinite(z)) return kNanColour.rgb();
  const double t = std::clamp(z / max_abs, -1.0, 1.0);
  const int* end = t < 0 ? kBlue : kRed;
  const double a = std::abs(t);
  auto mix = [&](int c) { return static_cast<int>(std::lround(255 + a * (c - 255))); };
  return qRgb(mix(end[0]), mix(end[1]), mix(end[2]));
}

SurfaceView::SurfaceView(QWidget* parent) : QWidget(parent), marker_x_(kNaN), marker_y_(kNaN) {
  setAttribute(Qt::WA_OpaquePaintEvent);  // the whole widget is painted every time
}

void SurfaceView::setSurface(const Surface& s, const QString& x_label, const QString& y_label,
                             const QString& z_label) {
  surface_ = s;
  x_label_ = x_label;
  y_label_ = y_label;
  z_label_ = z_label;
  renderImage();
  update();
}

void SurfaceView::setSymmetricScale(double max_abs) {
  fixed_scale_ = std::isfinite(max_abs) && max_abs > 0 ? max_abs : 0;
  renderImage();
  update();
}

void SurfaceView::setMarker(double x, double y) {
  marker_x_ = x;
  marker_y_ = y;
  update();
}

void SurfaceView::addOperatingPoint(double x, double y, std::int64_t t_ns) {
  if (!trail_.empty() && t_ns < trail_.back().t_ns) trail_.clear();
  trail_.push_back({x, y, t_ns});
  dropOldPoints();
  update();
}

void SurfaceView::setTrailSeconds(double s) {
  trail_seconds_ = std::isfinite(s) ? std::max(0.0, s) : 0.0;
  dropOldPoints();
  update();
}

void SurfaceView::clearTrail() {
  trail_.clear();
  update();
}

void SurfaceView::dropOldPoints() {
  if (trail_.empty()) return;
  const double newest = static_cast<double>(trail_.back().t_ns);
  while (trail_.size() > kMaxTrailPoints ||
         newest - static_cast<double>(trail_.front().t_ns) > trail_seconds_ * 1e9) {
    trail_.pop_front();
  }
}

QRectF SurfaceView::plotArea() const {
  return QRectF(kLeft, kTop, std::max(1.0, width() - kLeft - kRight),
                std::max(1.0, height() - kTop - kBottom));
}

QPointF SurfaceView::toWidget(double x, double y) const {
  const QRectF p = plotArea();
  const Surface& s = surface_;
  return {p.left() + (x - s.x_min) / (s.x_max - s.x_min) * p.width(),
          p.bottom() - (y - s.y_min) / (s.y_max - s.y_min) * p.height()};
}

void SurfaceView::renderImage() {
  const Surface& s = surface_;
  const double auto_scale = std::max(std::abs(s.z_min), std::abs(s.z_max));
  scale_ = fixed_scale_ > 0 ? fixed_scale_ : (auto_scale > 0 ? auto_scale : 1.0);
  if (s.n == 0) {
    image_ = QImage();
    return;
  }
  image_ = QImage(s.n, s.n, QImage::Format_RGB32);
  for (int k = 0; k < s.n; ++k) {
    auto* row = reinterpret_cast<QRgb*>(image_.scanLine(s.n - 1 - k));  // y grows upwards
    for (int i = 0; i < s.n; ++i) row[i] = diverging_colour(s.at(i, k), scale_);
  }
}

void SurfaceView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  const QRectF plot = plotArea();
  const Surface& s = surface_;
  if (s.n == 0 || image_.isNull()) {
    p.drawText(rect(), Qt::AlignCenter, tr("no surface"));
    return;
  }

  // Each sample is a cell centred on its grid point, so the image extends half a cell beyond
  // the range on every side; the clip trims it to the plot area.
  const double cw = plot.width() / (s.n - 1), ch = plot.height() / (s.n - 1);
  p.save();
  p.setClipRect(plot);
  p.drawImage(plot.adjusted(-cw / 2, -ch / 2, cw / 2, ch / 2), image_);
  p.restore();
  p.setPen(palette().color(QPalette::WindowText));
  p.drawRect(plot);

  // Axes: ticks at equal fractions of the range, then the titles.
  const QFontMetricsF fm(font());
  for (int t = 0; t < kTicks; ++t) {
    const double f = static_cast<double>(t) / (kTicks - 1);
    const double x = s.x_min + f * (s.x_max - s.x_min), y = s.y_min + f * (s.y_max - s.y_min);
    const QPointF px = toWidget(x, s.y_min), py = toWidget(s.x_min, y);
    p.drawLine(px, px + QPointF(0, 4));
    p.drawLine(py, py - QPointF(4, 0));
    const QString lx = number(x), ly = number(y);
    p.drawText(QPointF(px.x() - fm.horizontalAdvance(lx) / 2, px.y() + 4 + fm.ascent()), lx);
    p.drawText(QPointF(py.x() - 6 - fm.horizontalAdvance(ly), py.y() + fm.ascent() / 2 - 1), ly);
  }
  p.drawText(QRectF(plot.left(), height() - fm.height() - 2, plot.width(), fm.height()),
             Qt::AlignCenter, x_label_);
  p.save();
  p.translate(2, plot.center().y());
  p.rotate(-90);
  // Elided: a long name on a short plot would be cut at both ends.
  p.drawText(QRectF(-plot.height() / 2, 0, plot.height(), fm.height()), Qt::AlignCenter,
             fm.elidedText(y_label_, Qt::ElideMiddle, static_cast<int>(plot.height())));
  p.restore();

  // Colour bar: the map is linear between blue, white and red, so a three-stop gradient is it.
  const QRectF bar(plot.right() + kBarGap, plot.top(), kBarWidth, plot.height());
  QLinearGradient g(bar.topLeft(), bar.bottomLeft());
  g.setColorAt(0, QColor(diverging_colour(scale_, scale_)));
  g.setColorAt(0.5, QColor(diverging_colour(0, scale_)));
  g.setColorAt(1, QColor(diverging_colour(-scale_, scale_)));
  p.fillRect(bar, g);
  p.drawRect(bar);
  const double lx = bar.right() + 4;
  p.drawText(QPointF(lx, bar.top() + fm.ascent()), number(scale_));
  p.drawText(QPointF(lx, bar.center().y() + fm.ascent() / 2 - 1), "0");
  p.drawText(QPointF(lx, bar.bottom()), number(-scale_));
  p.save();
  p.translate(width() - fm.height() - 2, plot.center().y());
  p.rotate(90);
  p.drawText(QRectF(-plot.height() / 2, 0, plot.height(), fm.height()), Qt::AlignCenter,
             fm.elidedText(z_label_, Qt::ElideMiddle, static_cast<int>(plot.height())));
  p.restore();

  p.setRenderHint(QPainter::Antialiasing);
  if (std::isfinite(marker_x_) && std::isfinite(marker_y_)) {
    const QPointF m = toWidget(marker_x_, marker_y_);
    for (const auto& [colour, width] : {std::pair{Qt::white, 4.0}, std::pair{Qt::black, 2.0}}) {
      p.setPen(QPen(colour, width));
      p.drawLine(m + QPointF(-7, -7), m + QPointF(7, 7));
      p.drawLine(m + QPointF(-7, 7), m + QPointF(7, -7));
    }
  }

  // The trail, clamped to the range as the controller clamps its inputs; older segments fade.
  if (trail_.empty()) return;
  auto at = [&](const TrailPoint& t) {
    return toWidget(std::clamp(t.x, std::min(s.x_min, s.x_max), std::max(s.x_min, s.x_max)),
                    std::clamp(t.y, std::min(s.y_min, s.y_max), std::max(s.y_min, s.y_max)));
  };
  const std::size_t count = trail_.size();
  QPointF previous = at(trail_.front());
  QColor ink(20, 20, 20);
  for (std::size_t j = 1; j < count; ++j) {
    const QPointF next = at(trail_[j]);
    ink.setAlphaF(0.1f + 0.9f * static_cast<float>(j) / static_cast<float>(count - 1));
    p.setPen(QPen(ink, 2));
    p.drawLine(previous, next);
    previous = next;
  }
  p.setPen(QPen(Qt::white, 1.5));
  p.setBrush(QColor(20, 20, 20));
  p.drawEllipse(previous, 5, 5);
}

}  // namespace vireo::gsfuzzyview
