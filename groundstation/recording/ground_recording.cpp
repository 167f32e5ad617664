#include "recording/ground_recording.h"

#include <QDir>

#include <chrono>

#include "recorder/log_paths.h"

namespace vireo::gsrecording {

using gslink::CommandReport;
using recorder::LogEvent;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

const char* status_name(CommandReport::Status s) {
  switch (s) {
    case CommandReport::Status::not_sent:
      return "not_sent";
    case CommandReport::Status::sent:
      return "sent";
    case CommandReport::Status::applied:
      return "applied";
    case CommandReport::Status::rejected:
      return "rejected";
    case CommandReport::Status::timed_out:
      return "timed_out";
  }
  return "unknown";
}

}  // namespace

GroundRecording::GroundRecording(gslink::LinkWorker& worker, QObject* parent)
    : QObject(parent), worker_(worker) {
  using gslink::LinkWorker;
  connect(&worker_, &LinkWorker::healthReceived, this, [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::vehicleStateReceived, this, [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::attitudeEstimateReceived, this,
          [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::stereoEstimateReceived, this,
          [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::trackingStateReceived, this, [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::recordingStatusReceived, this,
          [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::probationStatusReceived, this,
          [this](const auto& m) { record(m); });
  connect(&worker_, &LinkWorker::thumbnailReceived, this, &GroundRecording::onThumbnail);
  connect(&worker_, &LinkWorker::commandReport, this, &GroundRecording::onCommand);
  connect(&worker_, &LinkWorker::eventLine, this, &GroundRecording::onEventLine);
  connect(&worker_, &LinkWorker::thumbnailDropped, this,
          [this](const QString& why) { onEventLine(QStringLiteral("thumbnail dropped: ") + why); });
}

GroundRecording::~GroundRecording() {
  stop("the ground station closed");
}

QString GroundRecording::start(const QString& folder) {
  stop("a new recording starts");
  const std::filesystem::path dir = folder.toStdString();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return folder + QStringLiteral(": cannot create the folder: ") +
           QString::fromStdString(ec.message());
  const QString agent =
      worker_.agentText().isEmpty() ? QStringLiteral("no-agent") : worker_.agentText();
  const auto file = recorder::dated_log_file(dir, "groundstation", agent.toStdString(),
                                             std::chrono::system_clock::now());
  auto r = recorder::Recorder::open(file, {},
                                    {{"program", "vireo-groundstation"},
                                     {"groundstation_version", VIREO_VERSION},
                                     {"agent", agent.toStdString()}});
  if (!r) return QString::fromStdString(r.error());
  recorder_ = std::move(*r);
  file_ = QString::fromStdString(file.string());
  LogEvent e;
  e.kind = "start";
  e.text = "vireo-groundstation " VIREO_VERSION " recording to " + file.string();
  event(std::move(e));
  emit stateChanged();
  return {};
}

void GroundRecording::stop(const std::string& why) {
  if (!recorder_) return;
  LogEvent e;
  e.kind = "stop";
  e.text = why;
  event(std::move(e));
  recorder_->close();
  recorder_.reset();
  emit stateChanged();
}

recorder::RecorderStats GroundRecording::stats() const {
  return recorder_ ? recorder_->stats() : recorder::RecorderStats{};
}

QString GroundRecording::statusText() const {
  if (!recorder_) return tr("not recording");
  const recorder::RecorderStats s = recorder_->stats();
  if (!s.error.empty()) return tr("REC stopped: %1").arg(QString::fromStdString(s.error));
  return tr("REC %1 MB").arg(static_cast<double>(s.bytes) / 1e6, 0, 'f', 1);
}

void GroundRecording::operatorAction(const QString& what) {
  LogEvent e;
  e.kind = "operator";
  e.text = what.toStdString();
  event(std::move(e));
}

void GroundRecording::record(const protocol::Message& m) {
  if (!recorder_) return;
  recorder_->record(std::string("/") + protocol::to_string(protocol::type_of(m)), wall_ns(), m);
}

void GroundRecording::event(LogEvent e) {
  if (recorder_) recorder_->record_event(wall_ns(), std::move(e));
}

void GroundRecording::onThumbnail(const gslink::ThumbnailFrame& frame) {
  if (!recorder_ || !frame.jpeg) return;
  recorder_->record_image("/thumbnail", wall_ns(), {frame.info.camera, "jpeg", *frame.jpeg});
}

void GroundRecording::onCommand(const CommandReport& report) {
  LogEvent e;
  e.kind = "command";
  e.command_id = report.command_id;
  e.command = protocol::to_string(report.kind);
  e.result = status_name(report.status);
  e.reason = report.reason.toStdString();
  e.text = report.description.toStdString() + ": " + e.result +
           (report.reason.isEmpty() ? std::string() : " (" + e.reason + ")");
  event(std::move(e));
}

void GroundRecording::onEventLine(const QString& line) {
  LogEvent e;
  e.kind = "link_event";
  e.text = line.toStdString();
  event(std::move(e));
}

}  // namespace vireo::gsrecording
