/// @file
/// The real vireo-agent, started as a child process listening on an ephemeral loopback port.
#pragma once

#include <QProcess>
#include <QString>
#include <QStringList>

#include <cstdint>

namespace vireo::gstest {

class AgentProcess {
 public:
  /// Starts `VIREO_AGENT_PATH --key KEY --listen 127.0.0.1:0 EXTRA...` and waits (up to 10 s)
  /// for its "listening on 127.0.0.1:PORT" line. port() is 0 if it did not come up; see output().
  explicit AgentProcess(const QString& key_file, const QStringList& extra_args = {});
  /// SIGTERM, then SIGKILL after 5 s.
  ~AgentProcess();
  AgentProcess(const AgentProcess&) = delete;
  AgentProcess& operator=(const AgentProcess&) = delete;

  std::uint16_t port() const { return port_; }
  /// Everything the agent wrote to stderr so far (for failure messages).
  QString output();

 private:
  QProcess process_;
  QString output_;
  std::uint16_t port_ = 0;
};

}  // namespace vireo::gstest
