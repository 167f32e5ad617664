/// @file
/// The ground station's end of the link: a vireo::link::Link on its own I/O thread, reported to
/// Qt through queued signals.
///
/// Thread-safety rule: a LinkWorker is created, called and destroyed on the thread it lives in
/// (the GUI thread). It owns a boost::asio::io_context running on a std::thread of its own (the
/// io thread); the Link, its UDP transport and its timers are created, called and destroyed only
/// there — public methods post work to the io thread and return at once. Results come back as
/// events queued to the LinkWorker's thread (QMetaObject::invokeMethod, Qt::QueuedConnection), so
/// every signal below is emitted on the GUI thread, in the order the io thread produced it, and a
/// slot connected to it with any connection type runs on the GUI thread. Signals of a link that was
/// replaced or stopped are dropped, never delivered late.
#pragma once

#include <QObject>
#include <QString>

#include <cstdint>
#include <memory>
#include <vector>

#include "link/command_report.h"
#include "link/link_snapshot.h"
#include "link/link_target.h"
#include "link/thumbnail_frame.h"
#include "protocol/chunking.h"
#include "protocol/controller_file.h"
#include "protocol/schema.h"

namespace vireo::gslink {

class LinkWorker : public QObject {
  Q_OBJECT
 public:
  /// Snapshots are sampled at this period (~5 Hz).
  static constexpr int kSnapshotPeriodMs = 200;

  explicit LinkWorker(QObject* parent = nullptr);
  /// Stops the link and joins the io thread.
  ~LinkWorker() override;
  LinkWorker(const LinkWorker&) = delete;
  LinkWorker& operator=(const LinkWorker&) = delete;

  /// Validates with resolve_target() and, if valid, (re)starts the link to that agent. Returns an
  /// empty string when the link was started, else the reason (the text of parse_endpoint or
  /// load_key_file); a running link is left alone then.
  QString connectTo(const QString& agent_text, const QString& key_file);
  /// (Re)starts the link to an already validated target: role ground_station, the agent as the
  /// single fixed peer (heartbeats go to it whether or not it answers, so the link comes back by
  /// itself when the agent restarts), no other peers, a UDP socket on an ephemeral local port.
  void connectTo(const LinkTarget& target);
  /// Stops the link. Emits eventLine("disconnected from HOST:PORT") if one was running.
  void disconnectFromAgent();
  /// Sends a command to the agent, retried until acked; progress comes back as commandReport
  /// (sent or not_sent first, then applied / rejected / timed_out). `description` is what the
  /// operator asked for, carried into the reports.
  void sendCommand(protocol::CommandKind kind, std::vector<std::uint8_t> body,
                   const QString& description);
  /// Sends a controller file for `params.slot` (a controller_json transfer), then set_controller
  /// naming it by its SHA-256 (filled in here, with the transfer id): the agent installs it on
  /// the probation `params` asks for. Reports as sendCommand().
  void sendController(const QByteArray& file, protocol::SetController params,
                      const QString& description);
  /// Zeroes this end's link statistics.
  void resetStats();

  bool isLinkRunning() const { return running_; }
  /// The agent of the running link, as given ("" when none).
  QString agentText() const { return agent_text_; }
  /// Thumbnail transfers that could not be decoded (malformed header, bad JPEG) since this
  /// worker was created; each is also reported through thumbnailDropped.
  std::uint64_t thumbnailsDropped() const { return thumbnails_dropped_; }

 signals:
  /// ~5 Hz while a link runs.
  void snapshotReady(const vireo::gslink::LinkSnapshot& snapshot);
  /// Every AgentHealth message from the agent.
  void healthReceived(const vireo::protocol::AgentHealth& health);
  /// Every VehicleState from the agent (20 Hz by default).
  void vehicleStateReceived(const vireo::protocol::VehicleState& state);
  /// Every AttitudeEstimate (omni camera rate): roll/pitch from the skyline, yaw from the compass,
  /// the skyline ellipse and a sample of its points for the overlay.
  void attitudeEstimateReceived(const vireo::protocol::AttitudeEstimate& estimate);
  /// Every StereoEstimate (stereo rate): height above the ground plane, x, y, yaw.
  void stereoEstimateReceived(const vireo::protocol::StereoEstimate& estimate);
  /// Every TrackingState (tracking camera rate): tracker state, box, controller inputs/outputs.
  void trackingStateReceived(const vireo::protocol::TrackingState& state);
  /// The agent's flight log (with every AgentHealth): recording, its file, size and drops.
  void recordingStatusReceived(const vireo::protocol::RecordingStatus& status);
  /// A controller version's probation on the agent: started, time left, kept, rolled back.
  void probationStatusReceived(const vireo::protocol::ProbationStatus& status);
  /// A controller_file transfer (the answer to get_controller) whose SHA-256 matched its file; a
  /// malformed or mismatched one is reported as an eventLine and not emitted.
  void controllerFileReceived(const vireo::protocol::ControllerFile& file);
  /// Every thumbnail_jpeg transfer that decoded (header and JPEG, both on the io thread).
  void thumbnailReceived(const vireo::gslink::ThumbnailFrame& frame);
  /// A thumbnail transfer that did not decode, with the reason ("thumbnail: jpeg_bytes 5000 but
  /// 4000 follow", "thumbnail: the JPEG does not decode"). The picture shown stays as it was.
  void thumbnailDropped(const QString& reason);
  /// Link events ("agent 127.0.0.1:47800 connected (session 42)", "... restarted (new session)
  /// ...") and the worker's own ("connecting to 127.0.0.1:47800 ...").
  void eventLine(const QString& line);
  void commandReport(const vireo::gslink::CommandReport& report);
  /// The link could not start (no UDP socket); the worker is stopped.
  void linkFailed(const QString& reason);

 private:
  struct Io;
  struct Session;
  /// Runs `f` on the GUI thread unless the link of `generation` has been replaced by then.
  template <class F>
  void to_gui(std::uint64_t generation, F f);
  void report_dropped_thumbnail(std::uint32_t transfer_id, const QString& reason);
  // io thread only:
  void submit_command(protocol::CommandKind kind, const std::vector<std::uint8_t>& body,
                      const QString& description, std::uint64_t generation);
  void receive_controller_file(const protocol::Transfer& transfer, std::uint64_t generation);
  // io thread only:
  void start_session(const LinkTarget& target, std::uint64_t generation);
  void stop_session();
  void schedule_snapshot();
  void take_snapshot();

  std::unique_ptr<Io> io_;
  // GUI thread only:
  std::uint64_t generation_ = 0;
  bool running_ = false;
  QString agent_text_;
  std::uint64_t thumbnails_dropped_ = 0;
  std::int64_t last_drop_line_ns_ = 0;
};

}  // namespace vireo::gslink
