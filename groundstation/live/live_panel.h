/// @file
/// The central "Live" area: the thumbnail controls strip above the live picture.
#pragma once

#include <QWidget>

namespace vireo::gslive {

class ThumbnailControls;
class ThumbnailView;

class LivePanel : public QWidget {
  Q_OBJECT
 public:
  /// Wires the strip's camera to the view's camera filter.
  explicit LivePanel(QWidget* parent = nullptr);

  ThumbnailView* view() const { return view_; }
  ThumbnailControls* controls() const { return controls_; }

 private:
  ThumbnailView* view_ = nullptr;
  ThumbnailControls* controls_ = nullptr;
};

}  // namespace vireo::gslive
