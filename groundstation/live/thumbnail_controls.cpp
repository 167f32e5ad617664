#include "live/thumbnail_controls.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>

#include <cmath>

namespace vireo::gslive {

namespace {
/// Item data of the "full" width entry: the camera's own width.
constexpr int kFullWidth = 0;
}  // namespace

ThumbnailControls::ThumbnailControls(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  camera_ = new QComboBox(this);
  camera_->setObjectName(QStringLiteral("thumbnailCamera"));
  camera_->setMinimumContentsLength(8);
  camera_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  camera_->setToolTip(tr("Camera to stream (the agent's cameras)"));
  width_ = new QComboBox(this);
  width_->setObjectName(QStringLiteral("thumbnailWidth"));
  for (int w : {160, 320, 640}) width_->addItem(QStringLiteral("%1 px").arg(w), w);
  width_->addItem(tr("full"), kFullWidth);
  width_->setToolTip(tr("Thumbnail width; full = the camera's resolution"));
  quality_ = new QSpinBox(this);
  quality_->setObjectName(QStringLiteral("thumbnailQuality"));
  quality_->setRange(1, 100);
  quality_->setPrefix(tr("q "));
  quality_->setToolTip(tr("JPEG quality, 1..100"));
  rate_ = new QDoubleSpinBox(this);
  rate_->setObjectName(QStringLiteral("thumbnailRate"));
  rate_->setRange(0, 30);
  rate_->setDecimals(1);
  rate_->setSuffix(tr(" Hz"));
  rate_->setToolTip(tr("Thumbnails per second; 0 = off"));
  {
    const QSignalBlocker b1(quality_), b2(rate_);
    quality_->setValue(agent_.quality);
    rate_->setValue(agent_.rate_hz);
    setWidthItem(agent_.max_width, 0);
  }

  // No labels: the values say what they are ("cam_omni", "320 px", "q 70", "10.0 Hz"), which
  // keeps the strip narrow enough for the window on a small screen.
  auto* title = new QLabel(tr("Video"), this);
  title->setToolTip(tr("What the agent streams as thumbnails"));
  layout->addWidget(title);
  layout->addWidget(camera_);
  layout->addWidget(width_);
  layout->addWidget(quality_);
  layout->addWidget(rate_);
  layout->addStretch(1);
  setEnabled(false);  // until the agent says which cameras it has

  // Only the operator's own changes ask the agent for something (activated / editingFinished
  // are not emitted for programmatic changes).
  connect(camera_, &QComboBox::activated, this, [this] {
    if (camera_->currentText() != shown_camera_) {
      shown_camera_ = camera_->currentText();
      emit cameraChanged(shown_camera_);
    }
    operatorChanged();
  });
  connect(width_, &QComboBox::activated, this, &ThumbnailControls::operatorChanged);
  connect(quality_, &QSpinBox::editingFinished, this, &ThumbnailControls::operatorChanged);
  connect(rate_, &QDoubleSpinBox::editingFinished, this, &ThumbnailControls::operatorChanged);
}

int ThumbnailControls::cameraWidth(const QString& camera) const {
  for (const auto& c : cameras_) {
    if (QString::fromStdString(c.name) == camera) return c.width;
  }
  return 0;
}

void ThumbnailControls::setWidthItem(int max_width, int camera_width) {
  const QSignalBlocker block(width_);
  if (camera_width > 0 && max_width >= camera_width) {
    width_->setCurrentIndex(width_->findData(kFullWidth));
    return;
  }
  int index = width_->findData(max_width);
  if (index < 0) {  // a width set elsewhere (vireo-link, a config): show it as it is
    width_->insertItem(width_->count() - 1, QStringLiteral("%1 px").arg(max_width), max_width);
    index = width_->findData(max_width);
  }
  width_->setCurrentIndex(index);
}

void ThumbnailControls::showAgentSettings(const std::vector<protocol::CameraDesc>& cameras,
                                          const protocol::SetThumbnails& current) {
  if (cameras != cameras_) {
    cameras_ = cameras;
    const QSignalBlocker block(camera_);
    const QString keep = camera_->currentText();
    camera_->clear();
    for (const auto& c : cameras_) {
      camera_->addItem(QString::fromStdString(c.name));
      camera_->setItemData(camera_->count() - 1,
                           QStringLiteral("%1x%2, %3 Hz").arg(c.width).arg(c.height).arg(c.rate_hz),
                           Qt::ToolTipRole);
    }
    camera_->setCurrentIndex(std::max(0, camera_->findText(keep)));
  }
  setEnabled(!cameras_.empty());  // a source without cameras (--source none) has no video
  agent_ = current;
  if (since_request_.isValid() && since_request_.elapsed() < kHoldAfterRequestMs) return;
  const QString camera = QString::fromStdString(current.camera);
  {
    const QSignalBlocker b1(camera_), b2(quality_), b3(rate_);
    if (const int i = camera_->findText(camera); i >= 0) camera_->setCurrentIndex(i);
    if (!quality_->hasFocus()) quality_->setValue(current.quality);
    if (!rate_->hasFocus()) rate_->setValue(current.rate_hz);
  }
  setWidthItem(current.max_width, cameraWidth(camera));
  if (camera_->currentText() != shown_camera_) {
    shown_camera_ = camera_->currentText();
    emit cameraChanged(shown_camera_);
  }
}

protocol::SetThumbnails ThumbnailControls::selection() const {
  protocol::SetThumbnails s;
  s.camera = camera_->currentText().toStdString();
  const int width = width_->currentData().toInt();
  const int camera_width = cameraWidth(camera_->currentText());
  s.max_width = static_cast<std::uint16_t>(
      width != kFullWidth ? width : (camera_width > 0 ? camera_width : 4096));
  s.quality = static_cast<std::uint8_t>(quality_->value());
  s.rate_hz = static_cast<float>(rate_->value());
  return s;
}

void ThumbnailControls::operatorChanged() {
  const protocol::SetThumbnails s = selection();
  if (s == agent_) return;
  since_request_.start();
  emit requested(s);
}

}  // namespace vireo::gslive
