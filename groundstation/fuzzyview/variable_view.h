/// @file
/// One fuzzy variable drawn as its membership curves over [min, max], edited by dragging: an
/// explicit term's vertices, a gaussian's mean and width, a layout's important sector and
/// plateaus (variable_edit.h says what moves how). Also shows the live operating value as a
/// cursor. The view keeps its own drags ordered and inside the range but validates nothing else:
/// the caller runs the shared validator on edited() and may setVariable() the last valid state.
/// GUI thread only.
#pragma once

#include <QPixmap>
#include <QPointF>
#include <QPolygonF>
#include <QRectF>
#include <QStaticText>
#include <QString>
#include <QWidget>

#include <limits>
#include <vector>

#include "fuzzy/definition.h"
#include "fuzzyview/variable_edit.h"

namespace vireo::gsfuzzyview {

class VariableView : public QWidget {
  Q_OBJECT

 public:
  explicit VariableView(QWidget* parent = nullptr);

  /// Replaces what is shown (an OutputVariable is shown as its Variable part); no signal. A
  /// selection whose term no longer exists is cleared; a drag in progress goes on.
  void setVariable(const fuzzy::Variable& v);
  const fuzzy::Variable& variable() const { return variable_; }

  /// The live operating value: a vertical line and the value; NaN hides it. Only repaints.
  /// NB: hides QWidget::setCursor(const QCursor&); the mouse cursor is set through QWidget::.
  void setCursor(double value);
  double cursorValue() const { return cursor_; }

  /// -1 = none; the selected term is drawn thicker, its handles filled. No signal.
  void setSelectedTerm(int index);
  int selectedTerm() const { return selected_; }

  // Geometry in widget pixels (for tests and tools that click on the view).
  QRectF plotRect() const { return plot_; }
  double pixelOf(double value) const;  ///< widget x of a value of the variable
  double valueAt(double pixel) const;  ///< the value at widget x
  /// Where the handle of parameter `param` of explicit term `term` is; NaN, NaN when it has none.
  QPointF handlePosition(int term, int param) const;
  /// The important sector's upper edge (a layout of 5 or more terms); NaN, NaN otherwise.
  QPointF sectorHandlePosition() const;
  /// A trapezoid layout's plateau / zero_plateau handle; NaN, NaN otherwise.
  QPointF plateauHandlePosition() const;
  QPointF zeroPlateauHandlePosition() const;

  QSize sizeHint() const override { return {480, 220}; }
  QSize minimumSizeHint() const override { return {240, 120}; }

 signals:
  /// During a drag, on every move that changes the variable, with the changed variable.
  void edited(const vireo::fuzzy::Variable& v);
  /// The mouse was released after a drag that emitted edited(): one undo step.
  void editFinished();
  /// A click on a term (its curve or one of its handles), or on nothing (-1), changed the
  /// selection.
  void termSelected(int index);

 protected:
  void changeEvent(QEvent* event) override;
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  struct Drag {
    bool active = false;
    bool changed = false;  ///< edited() was emitted
    Handle handle;
    double grab_dx = 0.0;  ///< pointer minus handle, so grabbing off-centre does not jump
    /// Handles of the same term under the pointer (a trapezoid with b = c): the first move's
    /// direction picks the one that can move that way.
    std::vector<Handle> coincident;
  };

  /// Everything but the cursor, painted into layer_ when it is dirty.
  void paintLayer(QPainter& p);
  /// Recomputes what painting needs: terms, curves and handles in pixels, labels.
  void rebuild();
  QPointF pointOf(double x, double mu) const;
  QPointF handlePoint(const Handle& h) const { return pointOf(h.x, h.mu); }
  int handleAt(QPointF pos) const;  ///< index into handles_, or -1
  int termAt(QPointF pos) const;    ///< the term whose curve is nearest, within a few pixels
  QPointF positionOf(HandleKind kind) const;
  QString formatValue(double value) const;
  void refreshStatus();    ///< the line under the axis: the selected term's or the layout's numbers
  void select(int index);  ///< from a click: emits termSelected when it changes

  fuzzy::Variable variable_;
  std::vector<fuzzy::Term> terms_;  ///< the layout expanded, or the explicit terms
  std::vector<Handle> handles_;
  std::vector<QPolygonF> curves_;  ///< one per term, in pixels; empty for a malformed term
  std::vector<QPointF> peaks_;     ///< where each term's name goes
  std::vector<QStaticText> names_;
  QString status_;
  QString problem_;  ///< why nothing is drawn (a bad range or layout); empty when drawn
  QRectF plot_;
  /// Everything but the cursor: a cursor move (the live value, at the camera rate) repaints only
  /// this pixmap and one line.
  QPixmap layer_;
  bool layer_dirty_ = true;
  double cursor_ = std::numeric_limits<double>::quiet_NaN();
  int selected_ = -1;
  Drag drag_;
};

}  // namespace vireo::gsfuzzyview
