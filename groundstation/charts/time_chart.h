/// @file
/// One chart of one quantity against source time: a line per source ("onboard", "truth", later
/// "vision", "stereo", ...), created on the first point of that source and styled by
/// series_style(). Points are buffered in RollingSeries and given to Qt Charts by flush().
/// GUI thread only.
#pragma once

#include <QColor>
#include <QList>
#include <QPointF>
#include <QString>

#include <map>
#include <memory>
#include <vector>

#include "charts/rolling_series.h"

class QChart;
class QChartView;
class QLineSeries;
class QValueAxis;
class QWidget;

namespace vireo::gscharts {

struct SeriesStyle {
  QColor colour;
  Qt::PenStyle pen = Qt::SolidLine;
  double width_px = 1.5;
};
/// onboard: solid blue; truth: dashed black; vision and stereo (the estimates): solid red; any
/// other source: solid, a colour of its own (the same colour for the same source in every chart).
SeriesStyle series_style(const QString& source);

/// An axis range widened to round limits, and its tick count, as QValueAxis::applyNiceNumbers()
/// makes it from (min, max) and the axis's current tick count.
struct NiceRange {
  double min = 0;
  double max = 0;
  int ticks = 0;
};
NiceRange nice_range(double min, double max, int ticks);

/// `points` (increasing x) as drawn `columns` pixels wide over [t_start_s, t_end_s]: the first and
/// last point, and in each pixel column its lowest and highest point, in their order. Unchanged
/// when there are no more than 2 points per column (or no columns). A line drawn from the result
/// covers the same pixels; stroking and painting cost follows the points handed to Qt Charts.
QList<QPointF> decimate_to_columns(const QList<QPointF>& points, double t_start_s, double t_end_s,
                                   int columns);

class TimeChart {
 public:
  /// `angle`: values are degrees and unwrapped (no jumps across +-180); `min_span` is the
  /// smallest y range shown, so a steady value is not zoomed into its noise.
  TimeChart(const QString& title, bool angle, double min_span, QWidget* parent);
  ~TimeChart();
  TimeChart(const TimeChart&) = delete;
  TimeChart& operator=(const TimeChart&) = delete;

  QChartView* view() const { return view_; }
  void addPoint(const QString& source, double t_s, double value);
  /// trim(), then present(): what a visible chart does every flush period.
  void flush(double t_end_s, double window_s);
  /// Drops the points before t_end_s - window_s and recentres angle lines: the buffers only, no
  /// Qt Charts work, so a hidden chart stays bounded and identical to a shown one.
  void trim(double t_end_s, double window_s);
  /// Hands changed lines to Qt Charts with one QXYSeries::replace() each and sets the axes to
  /// [t_end_s - window_s, t_end_s] and the lines' nice value range (each axis only if it moved).
  /// On screen each line is decimate_to_columns() of its points to the plot's width; off screen
  /// (never shown: no plot width) every point is handed over.
  void present(double t_end_s, double window_s);
  void clear();

  /// nullptr for a source that has not given a point.
  const RollingSeries* series(const QString& source) const;
  QLineSeries* lineSeries(const QString& source) const;
  std::vector<QString> sources() const;
  QValueAxis* axisX() const { return axis_x_; }
  QValueAxis* axisY() const { return axis_y_; }

 private:
  struct Line {
    RollingSeries points;
    QLineSeries* series = nullptr;
  };
  Line& line(const QString& source);
  void recentreAngles();

  bool angle_;
  double min_span_;
  QChart* chart_ = nullptr;
  QChartView* view_ = nullptr;
  QValueAxis* axis_x_ = nullptr;
  QValueAxis* axis_y_ = nullptr;
  std::map<QString, std::unique_ptr<Line>> lines_;
  std::vector<QString> order_;  ///< sources in the order they appeared (legend order)
};

}  // namespace vireo::gscharts
