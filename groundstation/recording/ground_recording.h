/// @file
/// The ground station's recording (issue 17, docs/log-format.md): everything the link hands the
/// console and every operator action, into a dated MCAP file through recorder::Recorder (its own
/// thread; the GUI never waits for the disk). The channels are the agent's black box's, so one
/// reader and one review serve both; log time here is the wall clock when the message arrived.
///
/// Thread-safety: GUI thread only (the worker's signals arrive there).
#pragma once

#include <QObject>
#include <QString>

#include <cstdint>
#include <memory>
#include <string>

#include "link/command_report.h"
#include "link/link_worker.h"
#include "protocol/schema.h"
#include "recorder/log_records.h"
#include "recorder/recorder.h"

namespace vireo::gsrecording {

class GroundRecording : public QObject {
  Q_OBJECT
 public:
  /// Records what `worker` reports while recording; `worker` outlives it.
  explicit GroundRecording(gslink::LinkWorker& worker, QObject* parent = nullptr);
  ~GroundRecording() override;

  /// Starts a new dated file in `folder` (made if missing): "" or why not (the file named).
  QString start(const QString& folder);
  /// Ends the file (summary written) with `why` in its stop event; nothing is recorded until
  /// start().
  void stop(const std::string& why = "the operator stopped the recording");
  bool isRecording() const { return recorder_ != nullptr; }
  /// The file being (or last) recorded; "" before any.
  QString file() const { return file_; }
  /// Messages, drops, bytes and the error of the file being recorded (zero when stopped).
  recorder::RecorderStats stats() const;
  /// One line for the status bar: "REC 3.2 MB", "REC stopped: ...", "not recording".
  QString statusText() const;
  /// An operator action that does not pass through the link ("panel tracking shown").
  void operatorAction(const QString& what);

 signals:
  /// Recording started or stopped (a file that fails shows in statusText()).
  void stateChanged();

 private:
  void record(const protocol::Message& m);
  void event(recorder::LogEvent e);
  void onThumbnail(const gslink::ThumbnailFrame& frame);
  void onCommand(const gslink::CommandReport& report);
  void onEventLine(const QString& line);

  gslink::LinkWorker& worker_;
  std::unique_ptr<recorder::Recorder> recorder_;
  QString file_;
};

/// The wall clock in Unix ns.
std::int64_t wall_ns();

}  // namespace vireo::gsrecording
