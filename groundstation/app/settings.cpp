#include "app/settings.h"

#include <QtGlobal>

namespace vireo::gsapp {

namespace {
const QString kAgentKey = QStringLiteral("connection/agent");
const QString kKeyFileKey = QStringLiteral("connection/key_file");
}  // namespace

std::unique_ptr<QSettings> open_settings() {
  const QString file = qEnvironmentVariable(kSettingsFileEnv);
  if (!file.isEmpty()) return std::make_unique<QSettings>(file, QSettings::IniFormat);
  return std::make_unique<QSettings>(QStringLiteral("Vireo"), QStringLiteral("groundstation"));
}

ConnectionSettings load_connection(QSettings& settings) {
  ConnectionSettings c;
  c.agent = settings.value(kAgentKey, c.agent).toString();
  c.key_file = settings.value(kKeyFileKey, c.key_file).toString();
  return c;
}

void save_connection(QSettings& settings, const ConnectionSettings& c) {
  settings.setValue(kAgentKey, c.agent);
  settings.setValue(kKeyFileKey, c.key_file);
}

}  // namespace vireo::gsapp
