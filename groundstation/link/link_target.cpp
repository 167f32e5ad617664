#include "link/link_target.h"

namespace vireo::gslink {

base::Result<LinkTarget, QString> resolve_target(const QString& agent_text,
                                                 const QString& key_file) {
  const QString agent_trimmed = agent_text.trimmed();
  if (agent_trimmed.isEmpty()) return QStringLiteral("no agent address given (HOST:PORT)");
  auto agent = transport::parse_endpoint(agent_trimmed.toStdString());
  if (!agent) return QString::fromStdString(agent.error());
  if (agent->port() == 0)
    return QStringLiteral("address '%1': port 0 is not an agent's port").arg(agent_trimmed);
  const QString key_trimmed = key_file.trimmed();
  if (key_trimmed.isEmpty()) {
    return QStringLiteral("no key file given (make one with: vireo-agent --gen-key FILE)");
  }
  auto key = protocol::load_key_file(key_trimmed.toStdString());
  if (!key) return QString::fromStdString(key.error());
  return LinkTarget{agent.value(), key.value(), agent_trimmed, key_trimmed};
}

QString endpoint_text(const transport::Endpoint& e) {
  const auto a = e.address();
  const QString host = QString::fromStdString(a.to_string());
  return (a.is_v6() ? "[" + host + "]" : host) + ":" + QString::number(e.port());
}

}  // namespace vireo::gslink
