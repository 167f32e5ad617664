#include "tracking/template_selector.h"

#include <QEvent>
#include <QKeyEvent>
#include <QMouseEvent>

#include "live/thumbnail_view.h"
#include "tracking/selection.h"

namespace vireo::gstracking {

TemplateSelector::TemplateSelector(gslive::ThumbnailView* view)
    : QObject(view), view_(view), alive_(view) {
  setObjectName(QStringLiteral("templateSelector"));
  if (view->focusPolicy() == Qt::NoFocus) view->setFocusPolicy(Qt::ClickFocus);
  view->installEventFilter(this);
}

TemplateSelector::~TemplateSelector() {
  if (alive_) alive_->removeEventFilter(this);
}

std::optional<QRectF> TemplateSelector::dragBoxPx() const {
  if (!dragging_) return std::nullopt;
  return QRectF(press_px_, current_px_).normalized();
}

bool TemplateSelector::eventFilter(QObject* watched, QEvent* event) {
  if (!alive_ || watched != alive_.data()) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      const auto* e = static_cast<QMouseEvent*>(event);
      return onPress(e->position(), e->button());
    }
    case QEvent::MouseMove:
      if (!dragging_) return false;
      onMove(static_cast<QMouseEvent*>(event)->position());
      return true;
    case QEvent::MouseButtonRelease: {
      const auto* e = static_cast<QMouseEvent*>(event);
      if (!dragging_ || e->button() != Qt::LeftButton) return dragging_;
      onRelease(e->position());
      return true;
    }
    case QEvent::KeyPress:
      if (dragging_ && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape) {
        cancel(tr("selection cancelled (Esc)"));
        return true;
      }
      return false;
    case QEvent::Hide:
      // No release or Esc will come to a hidden view: the drag cannot end properly.
      if (dragging_) cancel(tr("selection cancelled (the picture was hidden)"));
      return false;
    default:
      return false;
  }
}

bool TemplateSelector::onPress(QPointF widget_pos, Qt::MouseButton button) {
  if (button == Qt::RightButton) {
    if (dragging_) {
      cancel(tr("selection cancelled (right button)"));
    } else {
      emit releaseRequested();
    }
    return true;
  }
  if (button != Qt::LeftButton || dragging_) return dragging_;
  if (!view_->hasFrame()) {
    refuse(tr("no picture to select on"));
    return true;
  }
  const gslink::ThumbnailFrame& frame = view_->frame();
  if (frame.info.camera != kTrackingCamera) {
    refuse(tr("select on %1 (the picture is %2)")
               .arg(QLatin1String(kTrackingCamera), QString::fromStdString(frame.info.camera)));
    return true;
  }
  const gslive::FrameMapping map = view_->mapping();
  if (!map.onImage(widget_pos)) {
    refuse(tr("press on the picture, not beside it"));
    return true;
  }
  view_->setFocus(Qt::MouseFocusReason);
  press_info_ = frame.info;
  press_px_ = current_px_ = map.toFrame(widget_pos);
  dragging_ = true;
  emit dragChanged();
  view_->update();
  return true;
}

void TemplateSelector::onMove(QPointF widget_pos) {
  // Mapped with the mapping of the moment: the widget may have been resized during the drag, and
  // the box is kept in frame pixels so it stays on the same part of the picture. A picture of
  // another size (thumbnail width changed) keeps the frame's full-resolution pixels too.
  const gslive::FrameMapping map = view_->mapping();
  if (!map.valid()) return;
  current_px_ = map.toFrame(widget_pos);
  emit dragChanged();
  view_->update();
}

void TemplateSelector::onRelease(QPointF widget_pos) {
  onMove(widget_pos);
  const QRectF box = QRectF(press_px_, current_px_).normalized();
  endDrag();
  auto s = make_selection(press_info_, box);
  if (!s) {
    refuse(s.error());
    return;
  }
  last_reason_.clear();
  emit selected(*s);
}

void TemplateSelector::cancel(const QString& reason) {
  endDrag();
  refuse(reason);
}

void TemplateSelector::refuse(const QString& reason) {
  last_reason_ = reason;
  emit refused(reason);
}

void TemplateSelector::endDrag() {
  dragging_ = false;
  emit dragChanged();
  if (alive_) view_->update();
}

}  // namespace vireo::gstracking
