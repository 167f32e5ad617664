#include "fuzzyview/variable_view.h"

#include <QFontMetricsF>
#include <QMouseEvent>

#include <algorithm>
#include <cmath>

#include "fuzzy/layout.h"
#include "fuzzy/problem.h"
#include "fuzzy/terms.h"

namespace vireo::gsfuzzyview {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHandleHit = 8.0;     // grabbed within this many pixels, either axis
constexpr double kCurveHit = 5.0;      // a click this close to a curve selects its term
constexpr double kCoincidentPx = 0.5;  // handles closer than this are one under the pointer

double distance_to_segment(QPointF p, QPointF a, QPointF b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  const QPointF d = p - (a + t * ab);
  return std::hypot(d.x(), d.y());
}

// Where a term's name goes: its peak, or the end of the range a sigmoid rises to.
double peak_of(const fuzzy::Term& t, const fuzzy::Variable& v) {
  const std::vector<double>& p = t.params;
  switch (t.shape) {
    case fuzzy::Shape::trapezoid:
      return 0.5 * (p[1] + p[2]);
    case fuzzy::Shape::triangle:
      return p[1];
    case fuzzy::Shape::sigmoid:
      return p[1] > 0.0 ? v.max : v.min;
    default:
      return p[0];
  }
}

}  // namespace

VariableView::VariableView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);  // the pointer changes over draggable handles
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  rebuild();
}

void VariableView::setVariable(const fuzzy::Variable& v) {
  variable_ = v;
  rebuild();
  if (selected_ >= static_cast<int>(terms_.size())) selected_ = -1;
  refreshStatus();
  update();
}

void VariableView::setCursor(double value) {
  if (value == cursor_ || (std::isnan(value) && std::isnan(cursor_))) return;
  cursor_ = value;
  update();
}

void VariableView::setSelectedTerm(int index) {
  if (index < -1 || index >= static_cast<int>(terms_.size())) index = -1;
  if (index == selected_) return;
  selected_ = index;
  refreshStatus();  // and the layer, whose curve widths and handles show the selection
  update();
}

void VariableView::select(int index) {
  if (index == selected_) return;
  setSelectedTerm(index);
  emit termSelected(selected_);
}

double VariableView::pixelOf(double value) const {
  return plot_.left() + (value - variable_.min) / (variable_.max - variable_.min) * plot_.width();
}

double VariableView::valueAt(double pixel) const {
  return variable_.min + (pixel - plot_.left()) / plot_.width() * (variable_.max - variable_.min);
}

QPointF VariableView::pointOf(double x, double mu) const {
  return {pixelOf(x), plot_.bottom() - mu * plot_.height()};
}

QPointF VariableView::handlePosition(int term, int param) const {
  for (const Handle& h : handles_) {
    if (h.kind == HandleKind::param && h.term == term && h.param == param) return handlePoint(h);
  }
  return {kNaN, kNaN};
}

QPointF VariableView::positionOf(HandleKind kind) const {
  for (const Handle& h : handles_) {
    if (h.kind == kind) return handlePoint(h);
  }
  return {kNaN, kNaN};
}

QPointF VariableView::sectorHandlePosition() const {
  return positionOf(HandleKind::sector_high);
}
QPointF VariableView::plateauHandlePosition() const {
  return positionOf(HandleKind::plateau);
}
QPointF VariableView::zeroPlateauHandlePosition() const {
  return positionOf(HandleKind::zero_plateau);
}

void VariableView::rebuild() {
  layer_dirty_ = true;
  const QFontMetricsF fm(font());
  const double line = fm.height();
  // Room for the end labels, centred under the ends, and the names above the peaks.
  const double left = std::max(fm.horizontalAdvance("0.5") + 10.0,
                               fm.horizontalAdvance(formatValue(variable_.min)) / 2 + 4.0);
  const double right = std::max(14.0, fm.horizontalAdvance(formatValue(variable_.max)) / 2 + 4.0);
  plot_ = QRectF(rect()).adjusted(left, line + 6.0, -right, -(2.0 * line + 8.0));
  terms_.clear();
  handles_.clear();
  curves_.clear();
  peaks_.clear();
  names_.clear();
  problem_.clear();
  const fuzzy::Variable& v = variable_;
  if (!(v.max > v.min) || !std::isfinite(v.min) || !std::isfinite(v.max)) {
    problem_ = tr("%1: no range to draw").arg(QString::fromStdString(v.name));
    return;
  }
  if (v.layout) {
    const fuzzy::Problems problems = fuzzy::validate_layout(*v.layout, "layout");
    if (!problems.empty()) {
      problem_ = QString::fromStdString(fuzzy::to_string(problems.front()));
      return;
    }
  }
  terms_ = fuzzy::terms_of(v);
  handles_ = handles_of(v, terms_);
  // Smooth shapes are sampled about every 3 pixels: finer is not visible.
  const int samples = std::clamp(static_cast<int>(plot_.width() / 3.0), 32, 256);
  for (const fuzzy::Term& t : terms_) {
    QPolygonF curve;
    QPointF peak(kNaN, kNaN);
    const std::vector<double>& p = t.params;
    if (static_cast<int>(p.size()) == fuzzy::param_count(t.shape)) {
      switch (t.shape) {
        case fuzzy::Shape::triangle:
          curve << pointOf(p[0], 0.0) << pointOf(p[1], 1.0) << pointOf(p[2], 0.0);
          break;
        case fuzzy::Shape::trapezoid:
          curve << pointOf(p[0], 0.0) << pointOf(p[1], 1.0) << pointOf(p[2], 1.0)
                << pointOf(p[3], 0.0);
          break;
        case fuzzy::Shape::singleton:
          curve << pointOf(p[0], 0.0) << pointOf(p[0], 1.0);
          break;
        default:
          curve.reserve(samples + 1);
          for (int i = 0; i <= samples; ++i) {
            const double x = v.min + (v.max - v.min) * i / samples;
            const double mu = fuzzy::membership(t.shape, p.data(), x);
            curve << pointOf(x, std::isfinite(mu) ? mu : 0.0);
          }
          break;
      }
      peak = pointOf(std::clamp(peak_of(t, v), v.min, v.max), 1.0);
    }
    curves_.push_back(std::move(curve));
    peaks_.push_back(peak);
    QStaticText name(QString::fromStdString(t.name));
    name.prepare(QTransform(), font());
    names_.push_back(std::move(name));
  }
}

void VariableView::refreshStatus() {
  layer_dirty_ = true;
  status_.clear();
  if (selected_ >= 0 && selected_ < static_cast<int>(terms_.size())) {
    const fuzzy::Term& t = terms_[static_cast<std::size_t>(selected_)];
    status_ = QString::fromStdString(t.name) + "  " +
              QString::fromUtf8(fuzzy::shape_name(t.shape).data(),
                                static_cast<qsizetype>(fuzzy::shape_name(t.shape).size()));
    const auto names = fuzzy::param_names(t.shape);
    for (std::size_t i = 0; i < t.params.size() && i < names.size(); ++i) {
      status_ += QString("  %1 %2").arg(
          QString::fromUtf8(names[i].data(), static_cast<qsizetype>(names[i].size())),
          formatValue(t.params[i]));
    }
  }
  if (variable_.layout) {
    const fuzzy::Layout& l = *variable_.layout;
    QString layout = tr("sector %1").arg(l.sector, 0, 'g', 4);
    if (l.shape == fuzzy::Shape::trapezoid) {
      layout += tr("  plateau %1  zero plateau %2")
                    .arg(l.plateau, 0, 'g', 4)
                    .arg(l.zero_plateau.value_or(l.plateau), 0, 'g', 4);
    }
    status_ = status_.isEmpty() ? layout : status_ + "  |  " + layout;
  }
}

QString VariableView::formatValue(double value) const {
  const double step = rounding_step(variable_.max - variable_.min);
  if (!(step > 0.0)) return QString::number(value, 'g', 6);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  QString text = QString::number(round_to_step(value, step), 'f', decimals);
  if (text.contains('.')) {
    while (text.endsWith('0')) text.chop(1);
    if (text.endsWith('.')) text.chop(1);
  }
  return text == "-0" ? QString("0") : text;
}

int VariableView::handleAt(QPointF pos) const {
  int best = -1;
  double best_d = 0.0;
  for (std::size_t i = 0; i < handles_.size(); ++i) {
    const Handle& h = handles_[i];
    const QPointF d = handlePoint(h) - pos;
    if (std::abs(d.x()) > kHandleHit || std::abs(d.y()) > kHandleHit) continue;
    // The selected term's handles win over others at the same place (shared vertices).
    const double dist = std::hypot(d.x(), d.y()) - (h.term >= 0 && h.term == selected_ ? 100 : 0);
    if (best < 0 || dist < best_d) {
      best = static_cast<int>(i);
      best_d = dist;
    }
  }
  return best;
}

int VariableView::termAt(QPointF pos) const {
  int best = -1;
  double best_d = kCurveHit;
  for (std::size_t i = 0; i < curves_.size(); ++i) {
    const QPolygonF& c = curves_[i];
    for (qsizetype k = 0; k + 1 < c.size(); ++k) {
      const double d = distance_to_segment(pos, c[k], c[k + 1]);
      if (d <= best_d) {
        best = static_cast<int>(i);
        best_d = d;
      }
    }
  }
  return best;
}

void VariableView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  rebuild();
}

void VariableView::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return QWidget::mousePressEvent(event);
  const QPointF pos = event->position();
  const int index = handleAt(pos);
  if (index < 0) {
    select(termAt(pos));
    return;
  }
  const Handle handle = handles_[static_cast<std::size_t>(index)];
  if (handle.term >= 0) select(handle.term);
  if (!handle.draggable) return;
  drag_ = Drag{};
  drag_.active = true;
  drag_.handle = handle;
  drag_.grab_dx = pos.x() - handlePoint(handle).x();
  for (const Handle& h : handles_) {
    const QPointF d = handlePoint(h) - handlePoint(handle);
    if (h.kind == HandleKind::param && h.term == handle.term && h.param != handle.param &&
        h.draggable && std::hypot(d.x(), d.y()) < kCoincidentPx) {
      drag_.coincident.push_back(h);
    }
  }
  if (!drag_.coincident.empty()) drag_.coincident.push_back(handle);
}

void VariableView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  if (!drag_.active) {
    const int index = handleAt(pos);
    if (index >= 0 && handles_[static_cast<std::size_t>(index)].draggable) {
      QWidget::setCursor(Qt::SizeHorCursor);
    } else {
      unsetCursor();
    }
    return;
  }
  const double x = valueAt(pos.x() - drag_.grab_dx);
  if (!drag_.coincident.empty()) {
    if (x == drag_.handle.x) return;
    // Moving right takes the highest of the stacked parameters, left the lowest: the one free.
    const bool right = x > drag_.handle.x;
    drag_.handle = *std::max_element(drag_.coincident.begin(), drag_.coincident.end(),
                                     [&](const Handle& a, const Handle& b) {
                                       return right ? a.param < b.param : a.param > b.param;
                                     });
    drag_.coincident.clear();
  }
  if (!drag_handle(variable_, drag_.handle, x)) return;
  rebuild();
  refreshStatus();
  update();
  drag_.changed = true;
  emit edited(variable_);
}

void VariableView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !drag_.active) return QWidget::mouseReleaseEvent(event);
  const bool changed = drag_.changed;
  drag_ = Drag{};
  if (changed) emit editFinished();
}

}  // namespace vireo::gsfuzzyview
