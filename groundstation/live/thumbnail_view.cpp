#include "live/thumbnail_view.h"

#include <QPaintEvent>
#include <QPainter>
#include <QTimer>

#include "link/link.h"

namespace vireo::gslive {

namespace {

QColor label_colour(VideoStatus s) {
  switch (s) {
    case VideoStatus::live:
      return QColor(240, 240, 240);
    case VideoStatus::stale:
      return QColor(255, 191, 0);  // amber
    case VideoStatus::very_stale:
    case VideoStatus::none:
      return QColor(255, 80, 80);
  }
  return Qt::white;
}

}  // namespace

ThumbnailView::ThumbnailView(QWidget* parent) : QWidget(parent), timer_(new QTimer(this)) {
  setObjectName(QStringLiteral("thumbnailView"));
  setMinimumSize(160, 120);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  connect(timer_, &QTimer::timeout, this, &ThumbnailView::refresh);
  timer_->start(kRefreshMs);
}

ThumbnailView::~ThumbnailView() = default;

void ThumbnailView::setCamera(const QString& camera) {
  if (camera == camera_) return;
  camera_ = camera;
  if (has_frame_ && !camera_.isEmpty() && QString::fromStdString(frame_.info.camera) != camera_)
    clear();
}

void ThumbnailView::showThumbnail(const gslink::ThumbnailFrame& frame) {
  const QString camera = QString::fromStdString(frame.info.camera);
  if (!camera_.isEmpty() && camera != camera_) return;
  // Another camera's frames (camera "" = any) do not make one rate.
  if (has_frame_ && QString::fromStdString(frame_.info.camera) != camera) rate_.clear();
  frame_ = frame;
  has_frame_ = true;
  scaled_stale_ = true;
  ++shown_;
  rate_.add(frame.arrived_ns);
  update();
}

void ThumbnailView::clear() {
  has_frame_ = false;
  frame_ = {};
  scaled_ = {};
  scaled_stale_ = true;
  shown_ = 0;
  rate_.clear();
  update();
}

void ThumbnailView::addOverlay(std::unique_ptr<FrameOverlay> overlay) {
  overlays_.push_back(std::move(overlay));
  update();
}

void ThumbnailView::refresh() {
  if (link::steady_now_ns() - last_paint_ns_ < std::int64_t{kRefreshMs} * 1'000'000) return;
  update();
}

FrameMapping ThumbnailView::mapping() const {
  if (!has_frame_) return {};
  return FrameMapping(QSizeF(size()), QSizeF(frame_.image.size()),
                      QSizeF(frame_.info.full_width, frame_.info.full_height));
}

double ThumbnailView::rateHz() {
  return rate_.rate_hz(link::steady_now_ns());
}

double ThumbnailView::ageMs() const {
  if (!has_frame_) return -1;
  return video_age_ms(link::steady_now_ns(), frame_.arrived_ns, frame_.info.encode_us,
                      frame_.rtt_ms);
}

VideoStatus ThumbnailView::status() const {
  return has_frame_ ? classify_age(ageMs()) : VideoStatus::none;
}

QString ThumbnailView::overlayText() {
  if (!has_frame_) return camera_.isEmpty() ? tr("no video") : camera_ + ": " + tr("no video");
  const auto& i = frame_.info;
  const double age = ageMs();
  QString text = QStringLiteral("%1 %2x%3 (%4x%5) | %6 fps | age %7")
                     .arg(QString::fromStdString(i.camera))
                     .arg(i.full_width)
                     .arg(i.full_height)
                     .arg(i.width)
                     .arg(i.height)
                     .arg(rateHz(), 0, 'f', 1)
                     .arg(age < 10000 ? QString::number(age, 'f', 0) + " ms"
                                      : QString::number(age / 1000, 'f', 0) + " s");
  if (const VideoStatus s = classify_age(age); s != VideoStatus::live)
    text += QStringLiteral(" | ") + tr(to_string(s));
  return text;
}

void ThumbnailView::paintEvent(QPaintEvent*) {
  last_paint_ns_ = link::steady_now_ns();
  QPainter p(this);
  p.fillRect(rect(), QColor(24, 24, 24));
  const FrameMapping map = mapping();
  if (map.valid()) {
    const QRect target = map.imageRect().toRect();
    if (scaled_stale_ || scaled_.size() != target.size()) {
      // Bilinear, as QPainter::SmoothPixmapTransform draws: QImage::scaled()'s smooth scaling
      // averages areas and costs several times more when enlarging a thumbnail.
      scaled_ = QImage(target.size(), QImage::Format_RGB32);
      QPainter s(&scaled_);
      s.setRenderHint(QPainter::SmoothPixmapTransform);
      s.drawImage(QRect(QPoint(0, 0), target.size()), frame_.image);
      scaled_stale_ = false;
    }
    p.drawImage(target.topLeft(), scaled_);
    p.save();
    p.setClipRect(map.imageRect());
    p.setRenderHint(QPainter::Antialiasing);
    for (const auto& overlay : overlays_) overlay->paint(p, map, frame_);
    p.restore();
  }
  // The label: top-left on a dark band, or centred when there is nothing to show.
  const QString text = overlayText();
  QFont font = p.font();
  font.setBold(true);
  p.setFont(font);
  const QFontMetrics fm(font);
  const QRect text_rect = fm.boundingRect(text).adjusted(-8, -4, 8, 4);
  QRect band = map.valid() ? text_rect.translated(map.imageRect().topLeft().toPoint() -
                                                  text_rect.topLeft() + QPoint(6, 6))
                           : text_rect.translated(rect().center() - text_rect.center());
  p.fillRect(band, QColor(0, 0, 0, 160));
  p.setPen(label_colour(status()));
  p.drawText(band, Qt::AlignCenter, text);
}

}  // namespace vireo::gslive
