/// @file
/// The strip above the live picture: camera (the agent's cameras), thumbnail width
/// (160/320/640/full), JPEG quality and rate. It shows what the agent reports it streams
/// (AgentHealth.thumbnails) and asks for a change when the operator picks one; the request goes
/// out as set_thumbnails and the agent's health shows whether it took. GUI thread only.
#pragma once

#include <QElapsedTimer>
#include <QString>
#include <QWidget>

#include <vector>

#include "protocol/schema.h"

class QComboBox;
class QSpinBox;
class QDoubleSpinBox;

namespace vireo::gslive {

class ThumbnailControls : public QWidget {
  Q_OBJECT
 public:
  /// After a request the strip ignores the agent's reports this long, so the operator's choice
  /// does not flick back before the agent's next health shows it applied (or not).
  static constexpr int kHoldAfterRequestMs = 1500;

  explicit ThumbnailControls(QWidget* parent = nullptr);

  /// The agent's cameras and current settings (each AgentHealth).
  void showAgentSettings(const std::vector<protocol::CameraDesc>& cameras,
                         const protocol::SetThumbnails& current);
  /// What the widgets say now; max_width of "full" is the camera's width.
  protocol::SetThumbnails selection() const;
  /// The agent's settings as last reported.
  const protocol::SetThumbnails& agentSettings() const { return agent_; }

  QComboBox* cameraBox() const { return camera_; }
  QComboBox* widthBox() const { return width_; }
  QSpinBox* qualityBox() const { return quality_; }
  QDoubleSpinBox* rateBox() const { return rate_; }

 signals:
  /// The operator asked for `settings` (different from what the agent reports).
  void requested(const vireo::protocol::SetThumbnails& settings);
  /// The camera shown in the box changed (by the operator or by the agent's report).
  void cameraChanged(const QString& camera);

 private:
  void operatorChanged();
  void setWidthItem(int max_width, int camera_width);
  int cameraWidth(const QString& camera) const;

  QComboBox* camera_ = nullptr;
  QComboBox* width_ = nullptr;
  QSpinBox* quality_ = nullptr;
  QDoubleSpinBox* rate_ = nullptr;
  std::vector<protocol::CameraDesc> cameras_;
  protocol::SetThumbnails agent_;
  QElapsedTimer since_request_;
  QString shown_camera_;
};

}  // namespace vireo::gslive
