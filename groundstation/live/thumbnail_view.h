/// @file
/// The live picture: the newest thumbnail of the chosen camera, scaled to fit with its aspect,
/// with an overlay label (camera, frame size, measured rate, age; amber when stale, red when very
/// stale, "no video" when there is none) and the overlays added to it. GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <cstdint>
#include <memory>
#include <vector>

#include "link/thumbnail_frame.h"
#include "live/frame_mapping.h"
#include "live/frame_overlay.h"
#include "live/video_status.h"

class QTimer;

namespace vireo::gslive {

class ThumbnailView : public QWidget {
  Q_OBJECT
 public:
  /// The label (rate, age, colour) and the overlays are repainted at least this often, by the
  /// frames themselves while they come, else by refresh().
  static constexpr int kRefreshMs = 200;

  explicit ThumbnailView(QWidget* parent = nullptr);
  ~ThumbnailView() override;

  /// Shows only thumbnails of `camera` from now on ("" = any). A picture of another camera is
  /// dropped: "no video" until the new camera's first thumbnail.
  void setCamera(const QString& camera);
  QString camera() const { return camera_; }
  /// Takes a decoded thumbnail (LinkWorker::thumbnailReceived); ignored if of another camera.
  void showThumbnail(const gslink::ThumbnailFrame& frame);
  /// Forgets the picture and the rate (new connection, disconnect).
  void clear();
  /// Draws `overlay` over every picture, after those added before.
  void addOverlay(std::unique_ptr<FrameOverlay> overlay);
  /// Repaints unless a repaint happened within the last kRefreshMs: called every kRefreshMs by
  /// the view's own timer (and by overlays that change between frames), it keeps the label's age
  /// and the overlays fresh without adding paints while 10 fps thumbnails repaint anyway.
  void refresh();

  /// The mapping between this widget's coordinates and the shown frame's full-resolution pixels
  /// at the widget's current size; invalid when there is no picture.
  FrameMapping mapping() const;

  bool hasFrame() const { return has_frame_; }
  /// Precondition: hasFrame().
  const gslink::ThumbnailFrame& frame() const { return frame_; }
  /// Thumbnails shown since the last clear().
  std::uint64_t framesShown() const { return shown_; }
  /// Measured over the last RateMeter window (2 s), now.
  double rateHz();
  /// video_age_ms() of the picture now; -1 without one.
  double ageMs() const;
  VideoStatus status() const;
  /// The label as it reads now ("cam_omni 640x480 (320x240) | 10.0 fps | age 62 ms").
  QString overlayText();

  QSize sizeHint() const override { return {640, 480}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QTimer* timer_ = nullptr;
  QString camera_;
  bool has_frame_ = false;
  gslink::ThumbnailFrame frame_;
  std::uint64_t shown_ = 0;
  RateMeter rate_;
  std::vector<std::unique_ptr<FrameOverlay>> overlays_;
  /// frame_.image smoothly scaled to the size it is drawn at: scaled once per frame (or resize),
  /// so the repaints between frames (label, overlays) are plain copies.
  QImage scaled_;
  bool scaled_stale_ = true;
  std::int64_t last_paint_ns_ = 0;  ///< steady clock
};

}  // namespace vireo::gslive
