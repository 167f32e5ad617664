// VariableView's painting: the layer (axes, sector, curves, names, handles), cached in a pixmap
// until the variable, the selection, the size, the font or the palette change, and the cursor
// drawn over it on every paint.
#include <QEvent>
#include <QFontMetricsF>
#include <QPainter>

#include <algorithm>
#include <array>
#include <cmath>

#include "fuzzyview/variable_view.h"

namespace vireo::gsfuzzyview {
namespace {

constexpr double kHandleSize = 6.0;

// Tableau 10: distinct on light and dark backgrounds.
const std::array<QColor, 10> kPalette = {
    QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
    QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
    QColor(188, 189, 34),  QColor(23, 190, 207)};

QColor colour_of(int term) {
  return kPalette[static_cast<std::size_t>(term) % kPalette.size()];
}

}  // namespace

void VariableView::changeEvent(QEvent* event) {
  QWidget::changeEvent(event);
  if (event->type() == QEvent::FontChange || event->type() == QEvent::PaletteChange) {
    rebuild();
    update();
  }
}

void VariableView::paintEvent(QPaintEvent*) {
  const qreal dpr = devicePixelRatioF();
  if (layer_.size() != size() * dpr || layer_.devicePixelRatio() != dpr) {
    layer_dirty_ = true;
  }
  if (layer_dirty_) {
    if (layer_.size() != size() * dpr) layer_ = QPixmap(size() * dpr);
    layer_.setDevicePixelRatio(dpr);
    layer_.fill(palette().color(QPalette::Base));
    QPainter layer(&layer_);
    layer.setFont(font());
    paintLayer(layer);
    layer_dirty_ = false;
  }
  QPainter p(this);
  p.drawPixmap(0, 0, layer_);
  const fuzzy::Variable& v = variable_;
  if (!problem_.isEmpty() || !std::isfinite(cursor_)) return;
  const double line = QFontMetricsF(font()).height();
  const double x = pixelOf(std::clamp(cursor_, v.min, v.max));
  p.setPen(QPen(palette().color(QPalette::Text), 1.0));
  p.drawLine(QPointF(x, plot_.top()), QPointF(x, plot_.bottom()));
  const QString unit = v.unit.empty() ? QString() : " " + QString::fromStdString(v.unit);
  const QString label = formatValue(cursor_) + unit;
  const double lw = QFontMetricsF(font()).horizontalAdvance(label) + 4.0;
  const double lx = x + lw + 2.0 <= plot_.right() ? x + 2.0 : x - lw - 2.0;
  p.drawText(QPointF(lx, plot_.top() + line * 0.8), label);
}

void VariableView::paintLayer(QPainter& p) {
  const QColor text = palette().color(QPalette::Text);
  if (!problem_.isEmpty()) {
    p.setPen(text);
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, problem_);
    return;
  }
  const fuzzy::Variable& v = variable_;
  const double line = QFontMetricsF(font()).height();
  if (v.layout && v.layout->count >= 5) {
    const double half = 0.5 * (v.max - v.min) * v.layout->sector;
    const double x0 = pixelOf(0.5 * (v.min + v.max) - half);
    const double x1 = pixelOf(0.5 * (v.min + v.max) + half);
    p.fillRect(QRectF(x0, plot_.top(), x1 - x0, plot_.height()), QColor(255, 190, 0, 45));
  }
  // Axes; the ends and the middle of the range; the name and unit right of the status line.
  p.setPen(palette().color(QPalette::Mid));
  p.drawLine(plot_.bottomLeft(), plot_.bottomRight());
  p.drawLine(plot_.bottomLeft(), plot_.topLeft());
  p.drawLine(QPointF(plot_.left() - 3, plot_.top()), plot_.topLeft());
  p.setPen(text);
  const double row1 = plot_.bottom() + 3.0;
  const double w = plot_.width() / 3.0;
  p.drawText(QRectF(plot_.left() - w / 2, row1, w, line), Qt::AlignHCenter | Qt::AlignTop,
             formatValue(v.min));
  p.drawText(QRectF(plot_.center().x() - w / 2, row1, w, line), Qt::AlignHCenter | Qt::AlignTop,
             formatValue(0.5 * (v.min + v.max)));
  p.drawText(QRectF(plot_.right() - w / 2, row1, w, line), Qt::AlignHCenter | Qt::AlignTop,
             formatValue(v.max));
  p.drawText(QRectF(0, plot_.top() - line / 2, plot_.left() - 4, line), Qt::AlignRight, "1");
  p.drawText(QRectF(0, plot_.bottom() - line / 2, plot_.left() - 4, line), Qt::AlignRight, "0");
  const QString title = QString::fromStdString(v.name) +
                        (v.unit.empty() ? QString() : " [" + QString::fromStdString(v.unit) + "]");
  const QRectF row2(plot_.left(), row1 + line + 2, plot_.width(), line);
  p.drawText(row2, Qt::AlignRight, title);
  const double status_width = plot_.width() - QFontMetricsF(font()).horizontalAdvance(title) - 12;
  p.drawText(row2, Qt::AlignLeft,
             QFontMetricsF(font()).elidedText(status_, Qt::ElideRight, status_width));

  p.setRenderHint(QPainter::Antialiasing);
  p.save();
  p.setClipRect(plot_.adjusted(-2, -2, 2, 2));
  for (std::size_t i = 0; i < curves_.size(); ++i) {
    const bool selected = static_cast<int>(i) == selected_;
    // Width 1 keeps Qt's fast antialiased line path: 1.5 costs ~3x the whole paint.
    p.setPen(QPen(colour_of(static_cast<int>(i)), selected ? 3.0 : 1.0));
    p.drawPolyline(curves_[i]);
  }
  p.restore();
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (std::isnan(peaks_[i].x())) continue;
    p.setPen(colour_of(static_cast<int>(i)));
    const double width = names_[i].size().width();
    const double left = std::clamp(peaks_[i].x() - width / 2, 0.0, this->width() - width);
    p.drawStaticText(QPointF(left, peaks_[i].y() - line - 2.0), names_[i]);
  }
  p.setRenderHint(QPainter::Antialiasing, false);
  for (const Handle& h : handles_) {
    const QColor c = h.term >= 0 ? colour_of(h.term) : text;
    const double size = h.term >= 0 && h.term == selected_ ? kHandleSize + 2.0 : kHandleSize;
    p.setPen(c.darker(140));
    p.setBrush(h.draggable ? QBrush(c) : Qt::NoBrush);
    p.drawRect(QRectF(handlePoint(h) - QPointF(size / 2, size / 2), QSizeF(size, size)));
  }
}

}  // namespace vireo::gsfuzzyview
