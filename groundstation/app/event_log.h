/// @file
/// The event log dock: one timestamped line per link event, command and ack.
#pragma once

#include <QPlainTextEdit>
#include <QString>

namespace vireo::gsapp {

class EventLog : public QPlainTextEdit {
  Q_OBJECT
 public:
  /// Lines kept; older ones scroll away.
  static constexpr int kMaxLines = 10000;

  explicit EventLog(QWidget* parent = nullptr);

  /// Appends "hh:mm:ss.zzz  line" (local time) and scrolls to it.
  void addLine(const QString& line);
  /// True if any line contains `text`.
  bool contains(const QString& text) const;
};

}  // namespace vireo::gsapp
