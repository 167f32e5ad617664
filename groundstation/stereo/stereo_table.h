/// @file
/// The stereo panel's live table, like the paper's Table 2: MSE (and RMSE, bias) of stereo height,
/// x, y and yaw against the onboard state and the truth over the visible window, the share of
/// valid frames, the last reason a frame was invalid and the latest frame's plane fit.
/// StereoTable holds the numbers (tests read them); ErrorTable shows them. GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <cstddef>
#include <cstdint>
#include <optional>

#include "charts/error_stats.h"
#include "charts/time_chart.h"

class QLabel;
class QTableWidget;

namespace vireo::gsstereo {

/// One row of the table: the stereo line against the "onboard" and the "truth" lines of a chart.
struct QuantityErrors {
  std::optional<gscharts::ErrorStats> vs_onboard;  ///< nullopt: nothing to compare yet
  std::optional<gscharts::ErrorStats> vs_truth;    ///< nullopt also when the source has no truth
};

/// The "stereo" line of `chart` against its "onboard" and "truth" lines from `t_min_s` on
/// (gscharts::error_stats; `angle` for unwrapped degrees).
QuantityErrors quantity_errors(const gscharts::TimeChart& chart, double t_min_s, bool angle);

struct StereoTable {
  QuantityErrors height_m, x_m, y_m, yaw_deg;
  std::optional<double> mean_height_m;  ///< mean stereo height over the window (for RMSE %)

  std::size_t frames = 0;        ///< stereo frames in the window
  std::size_t valid = 0;         ///< of those, with a valid height (and plotted)
  std::size_t motion_valid = 0;  ///< of those, with x, y, yaw updated (and plotted)

  bool have_latest = false;  ///< a frame arrived since the last clear; then the latest_* hold
  bool latest_valid = false;
  std::uint16_t latest_matches = 0, latest_inliers = 0;
  double latest_residual_m = 0;
  QString last_invalid_reason;             ///< of the newest invalid frame ever seen ("" = none)
  std::optional<double> last_invalid_t_s;  ///< its chart time

  /// 100 * valid / frames; nullopt without frames.
  std::optional<double> validPercent() const;
  std::optional<double> motionValidPercent() const;
  /// Height RMSE as a percentage of mean_height_m.
  std::optional<double> heightRmsePercent(const std::optional<gscharts::ErrorStats>& e) const;
};

class ErrorTable : public QWidget {
  Q_OBJECT
 public:
  enum Row { kHeight = 0, kX, kY, kYaw, kRows };
  enum Column {
    kMseOnboard = 0,
    kRmseOnboard,
    kBiasOnboard,
    kMseTruth,
    kRmseTruth,
    kBiasTruth,
    kColumns
  };

  explicit ErrorTable(QWidget* parent = nullptr);
  void setNumbers(const StereoTable& table);
  QTableWidget* table() const { return table_; }
  QLabel* status() const { return status_; }

 private:
  QTableWidget* table_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace vireo::gsstereo
