/// @file
/// Per-test files: a temporary directory with a fresh key (mode 0600) and a settings file that
/// the ground station uses instead of the user's (VIREO_GS_SETTINGS).
#pragma once

#include <QString>
#include <QTemporaryDir>

#include "protocol/auth.h"

namespace vireo::gstest {

class TestFiles {
 public:
  /// Creates the directory and key, and points VIREO_GS_SETTINGS at `settings.ini` in it.
  TestFiles();
  /// Unsets VIREO_GS_SETTINGS.
  ~TestFiles();

  bool ok() const { return ok_; }
  const QString& error() const { return error_; }
  QString keyFile() const { return key_file_; }
  const protocol::Key& key() const { return key_; }
  QString settingsFile() const;
  QString path(const QString& name) const { return dir_.filePath(name); }

 private:
  QTemporaryDir dir_;
  QString key_file_;
  protocol::Key key_{};
  bool ok_ = false;
  QString error_;
};

}  // namespace vireo::gstest
