#include "live/live_panel.h"

#include <QVBoxLayout>

#include "live/thumbnail_controls.h"
#include "live/thumbnail_view.h"

namespace vireo::gslive {

LivePanel::LivePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  controls_ = new ThumbnailControls(this);
  view_ = new ThumbnailView(this);
  view_->addOverlay(std::make_unique<CentreCrosshair>());
  layout->addWidget(controls_);
  layout->addWidget(view_, 1);
  connect(controls_, &ThumbnailControls::cameraChanged, view_, &ThumbnailView::setCamera);
}

}  // namespace vireo::gslive
