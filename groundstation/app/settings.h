/// @file
/// Where the ground station keeps what it remembers: the window layout and the last connection.
#pragma once

#include <QSettings>
#include <QString>

#include <memory>

namespace vireo::gsapp {

/// Environment variable naming an INI file to use instead of the user's settings (tests, portable
/// installs): VIREO_GS_SETTINGS=/tmp/gs.ini.
inline constexpr const char* kSettingsFileEnv = "VIREO_GS_SETTINGS";

/// The settings store: the file named by VIREO_GS_SETTINGS if set, else organisation "Vireo",
/// application "groundstation" in the user's scope (~/.config/Vireo/groundstation.conf).
std::unique_ptr<QSettings> open_settings();

/// The last connection that worked, or what the user typed last in the dialog.
struct ConnectionSettings {
  QString agent = QStringLiteral("127.0.0.1:47800");
  QString key_file;
};
ConnectionSettings load_connection(QSettings& settings);
void save_connection(QSettings& settings, const ConnectionSettings& c);

}  // namespace vireo::gsapp
