#include "test_files.h"

#include <QtGlobal>

#include "app/settings.h"

namespace vireo::gstest {

TestFiles::TestFiles() {
  if (!dir_.isValid()) {
    error_ = "cannot make a temporary directory: " + dir_.errorString();
    return;
  }
  key_file_ = dir_.filePath(QStringLiteral("test.key"));
  auto key = protocol::generate_key_file(key_file_.toStdString());
  if (!key) {
    error_ = QString::fromStdString(key.error());
    return;
  }
  key_ = key.value();
  qputenv(gsapp::kSettingsFileEnv, settingsFile().toLocal8Bit());
  ok_ = true;
}

TestFiles::~TestFiles() {
  qunsetenv(gsapp::kSettingsFileEnv);
}

QString TestFiles::settingsFile() const {
  return dir_.filePath(QStringLiteral("settings.ini"));
}

}  // namespace vireo::gstest
