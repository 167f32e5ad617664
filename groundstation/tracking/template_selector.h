/// @file
/// Drag-to-select on a gslive::ThumbnailView, installed as an event filter (the view itself is
/// not changed). Left-drag on the picture of the tracking camera draws a rubber band; on release
/// the box, mapped to full-resolution pixels, becomes a select_template body naming the frame that
/// was on screen when the drag STARTED (the picture the operator chose from). Esc cancels a drag;
/// right-click asks for a release. GUI thread only.
#pragma once

#include <QObject>
#include <QPointF>
#include <QPointer>
#include <QRectF>
#include <QString>

#include <optional>

#include "protocol/schema.h"

namespace vireo::gslive {
class ThumbnailView;
}

namespace vireo::gstracking {

class TemplateSelector : public QObject {
  Q_OBJECT
 public:
  /// Installs itself on `view` and becomes its child (it lives as long as the view). Gives the
  /// view click focus so that Esc reaches it during a drag.
  explicit TemplateSelector(gslive::ThumbnailView* view);
  ~TemplateSelector() override;

  bool dragging() const { return dragging_; }
  /// The rubber band in the full-resolution pixels of the frame shown at press (normalized);
  /// nullopt when not dragging.
  std::optional<QRectF> dragBoxPx() const;
  /// The last refusal or cancellation ("" after a selection was emitted).
  const QString& lastReason() const { return last_reason_; }

 signals:
  /// A box the agent can be sent as is (clamped, whole pixels, at least 8x8).
  void selected(const vireo::protocol::SelectTemplate& selection);
  /// Nothing is sent, and why: "select on cam_track (the picture is cam_omni)", "box 5x4 px is
  /// too small, need at least 8x8", "selection cancelled (Esc)", "no picture to select on".
  void refused(const QString& reason);
  /// Right-click on the picture (outside a drag).
  void releaseRequested();
  /// The rubber band changed (started, moved, ended); the view has been asked to repaint.
  void dragChanged();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool onPress(QPointF widget_pos, Qt::MouseButton button);
  void onMove(QPointF widget_pos);
  void onRelease(QPointF widget_pos);
  void cancel(const QString& reason);
  void refuse(const QString& reason);
  void endDrag();

  // The view, and a guard that goes null when it is destroyed. The guard is a QObject pointer:
  // while the view is being destroyed (~QWidget still sends events) it is no longer a
  // ThumbnailView, and a QPointer<ThumbnailView> would downcast it (UBSan).
  gslive::ThumbnailView* view_;
  QPointer<QObject> alive_;
  bool dragging_ = false;
  protocol::ThumbnailInfo press_info_;  ///< the frame on screen at press
  QPointF press_px_, current_px_;       ///< full-resolution pixels of that frame
  QString last_reason_;
};

}  // namespace vireo::gstracking
