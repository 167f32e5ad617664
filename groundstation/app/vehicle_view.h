/// @file
/// The central "Vehicle" view: the agent's health (uptime, CPU, memory, health rate, commands
/// applied) and its loops (rate, longest period, overruns).
#pragma once

#include <QElapsedTimer>
#include <QString>
#include <QWidget>

#include "protocol/schema.h"

class QLabel;
class QTableWidget;
class QTimer;

namespace vireo::gsapp {

class VehicleView : public QWidget {
  Q_OBJECT
 public:
  /// Health older than this is shown as stale.
  static constexpr int kStaleAfterMs = 2000;

  explicit VehicleView(QWidget* parent = nullptr);

  void showHealth(const protocol::AgentHealth& health);
  /// Forget the last health (new connection).
  void clear();

  /// Last values shown, for tests.
  QString commandsAppliedText() const;
  QString healthRateText() const;
  int loopRows() const;

 private:
  void updateAge();

  QLabel* status_ = nullptr;
  QLabel* uptime_ = nullptr;
  QLabel* cpu_ = nullptr;
  QLabel* rss_ = nullptr;
  QLabel* health_rate_ = nullptr;
  QLabel* commands_ = nullptr;
  QTableWidget* loops_ = nullptr;
  QTimer* age_timer_ = nullptr;
  QElapsedTimer since_health_;
};

/// "1 d 02:03:04" / "02:03:04" from milliseconds.
QString format_uptime(std::uint64_t uptime_ms);

}  // namespace vireo::gsapp
