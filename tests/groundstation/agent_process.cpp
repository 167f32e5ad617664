#include "agent_process.h"

#include <QElapsedTimer>
#include <QRegularExpression>

namespace vireo::gstest {

AgentProcess::AgentProcess(const QString& key_file, const QStringList& extra_args) {
  process_.setProgram(QStringLiteral(VIREO_AGENT_PATH));
  process_.setArguments(QStringList{"--key", key_file, "--listen", "127.0.0.1:0"} + extra_args);
  process_.start();
  if (!process_.waitForStarted(5000)) {
    output_ = "cannot start " + process_.program() + ": " + process_.errorString();
    return;
  }
  static const QRegularExpression listening(QStringLiteral("listening on 127\\.0\\.0\\.1:(\\d+)"));
  QElapsedTimer timer;
  timer.start();
  while (timer.elapsed() < 10000 && process_.state() == QProcess::Running) {
    process_.waitForReadyRead(100);
    output_ += QString::fromLocal8Bit(process_.readAllStandardError());
    if (auto m = listening.match(output_); m.hasMatch()) {
      port_ = static_cast<std::uint16_t>(m.captured(1).toUInt());
      return;
    }
  }
}

AgentProcess::~AgentProcess() {
  if (process_.state() == QProcess::NotRunning) return;
  process_.terminate();
  if (!process_.waitForFinished(5000)) {
    process_.kill();
    process_.waitForFinished(2000);
  }
}

QString AgentProcess::output() {
  output_ += QString::fromLocal8Bit(process_.readAllStandardError());
  return output_;
}

}  // namespace vireo::gstest
