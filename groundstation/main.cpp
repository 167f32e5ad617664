// vireo-groundstation: parses the command line (no display needed for --help, --version or a bad
// argument) and hands over to gsapp::MainWindow.
#include <QApplication>
#include <QTimer>
#include <QtGlobal>

#include <cstdio>

#include "app/main_window.h"
#include "app/options.h"

int main(int argc, char** argv) {
  using namespace vireo;
  const auto parsed = gsapp::parse_groundstation_options(argc, argv, VIREO_VERSION);
  if (!parsed.options) {
    std::fputs(parsed.text.c_str(), parsed.exit_code ? stderr : stdout);
    return parsed.exit_code;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
      qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    std::fputs(
        "vireo-groundstation: no display (DISPLAY/WAYLAND_DISPLAY unset); run it under "
        "xvfb-run, or with QT_QPA_PLATFORM=offscreen\n",
        stderr);
    return 1;
  }
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("Vireo"));
  QApplication::setApplicationName(QStringLiteral("groundstation"));
  QApplication::setApplicationVersion(QStringLiteral(VIREO_VERSION));

  gsapp::MainWindow window;
  window.setRecording(!parsed.options->no_record,
                      QString::fromStdString(parsed.options->record_dir));
  window.show();
  if (!parsed.options->panel.empty())
    window.showPanel(QString::fromStdString(parsed.options->panel));
  if (!parsed.options->camera.empty()) {
    window.watchCamera(QString::fromStdString(parsed.options->camera));
  }
  const QString agent = QString::fromStdString(parsed.options->agent);
  const QString key = QString::fromStdString(parsed.options->key_file);
  QTimer::singleShot(0, &window, [&window, agent, key] { window.startup(agent, key); });
  int exit_code = 0;
  if (const QString shot = QString::fromStdString(parsed.options->screenshot_file);
      !shot.isEmpty()) {
    const int after_ms = static_cast<int>(parsed.options->screenshot_after_s * 1000);
    QTimer::singleShot(after_ms, &window, [&window, &exit_code, shot] {
      if (window.grab().save(shot, "PNG")) {
        std::fprintf(stderr, "vireo-groundstation: screenshot saved to %s\n", qPrintable(shot));
      } else {
        std::fprintf(stderr, "vireo-groundstation: cannot write %s\n", qPrintable(shot));
        exit_code = 1;
      }
      window.close();
      QApplication::quit();
    });
  }
  const int code = app.exec();
  return exit_code ? exit_code : code;
}
