// The main window: layout saved on close and restored on start, the connection remembered, and
// invalid targets refused with the text of parse_endpoint / load_key_file.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QFile>
#include <QSettings>

#include "app/event_log.h"
#include "app/link_panel.h"
#include "app/main_window.h"
#include "app/settings.h"
#include "link/link_worker.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

QDockWidget* dock(gsapp::MainWindow& w, const char* name) {
  return w.findChild<QDockWidget*>(QString::fromLatin1(name));
}

TEST(MainWindow, SavesGeometryAndDockLayoutOnCloseAndRestoresThem) {
  TestFiles files;
  ASSERT_TRUE(files.ok());
  {
    gsapp::MainWindow w;
    w.show();
    w.resize(1000, 700);
    EXPECT_EQ(w.size(), QSize(1000, 700))
        << "a minimum size larger than a 1280x800 laptop screen allows";
    ASSERT_NE(dock(w, "eventLogDock"), nullptr);
    dock(w, "eventLogDock")->hide();
    ASSERT_NE(dock(w, "chartsDock"), nullptr);
    EXPECT_TRUE(dock(w, "chartsDock")->isVisible());
    dock(w, "chartsDock")->hide();
    w.close();
  }
  ASSERT_TRUE(QFile::exists(files.settingsFile()));
  QSettings written(files.settingsFile(), QSettings::IniFormat);
  EXPECT_FALSE(written.value("window/geometry").toByteArray().isEmpty());
  EXPECT_FALSE(written.value("window/state").toByteArray().isEmpty());

  gsapp::MainWindow w;
  w.show();
  EXPECT_EQ(w.size(), QSize(1000, 700));
  EXPECT_FALSE(dock(w, "eventLogDock")->isVisible());
  EXPECT_FALSE(dock(w, "chartsDock")->isVisible());
  EXPECT_TRUE(dock(w, "linkDock")->isVisible());
  ASSERT_NE(dock(w, "vehicleDock"), nullptr);
}

TEST(MainWindow, RemembersTheConnectionThatWasMade) {
  TestFiles files;
  ASSERT_TRUE(files.ok());
  {
    gsapp::MainWindow w;
    ASSERT_EQ(w.connectToAgent("127.0.0.1:47999", files.keyFile()), QString());
    EXPECT_TRUE(w.linkWorker()->isLinkRunning());
  }
  auto settings = gsapp::open_settings();
  const auto c = gsapp::load_connection(*settings);
  EXPECT_EQ(c.agent, "127.0.0.1:47999");
  EXPECT_EQ(c.key_file, files.keyFile());
}

TEST(MainWindow, RefusesBadTargetsWithTheReason) {
  TestFiles files;
  ASSERT_TRUE(files.ok());
  gsapp::MainWindow w;
  EXPECT_EQ(w.connectToAgent("localhost", files.keyFile()),
            "address 'localhost': expected HOST:PORT");
  const QString missing = files.path("missing.key");
  EXPECT_EQ(w.connectToAgent("127.0.0.1:47800", missing),
            "key file " + missing + ": No such file or directory");
  QFile loose(files.path("loose.key"));
  ASSERT_TRUE(loose.open(QIODevice::WriteOnly));
  loose.write(QByteArray(64, 'a'));
  loose.close();
  loose.setPermissions(QFile::ReadOwner | QFile::WriteOwner | QFile::ReadGroup | QFile::ReadOther);
  EXPECT_TRUE(w.connectToAgent("127.0.0.1:47800", loose.fileName())
                  .contains("readable by group or others"));
  EXPECT_FALSE(w.linkWorker()->isLinkRunning());
  EXPECT_EQ(w.linkPanel()->state(), gsapp::AgentState::not_connected);
  EXPECT_TRUE(w.eventLog()->contains("cannot connect: address 'localhost': expected HOST:PORT"));
}

}  // namespace
TEST(MainWindow, ShowPanelRaisesTheNamedDock) {
  TestFiles files;
  ASSERT_TRUE(files.ok());
  gsapp::MainWindow w;
  w.show();
  for (const char* name : {"attitude", "stereo", "tracking", "charts"}) {
    EXPECT_TRUE(w.showPanel(QString::fromLatin1(name))) << name;
    const QString object = QString::fromLatin1(name) + QStringLiteral("Dock");
    QDockWidget* d = w.findChild<QDockWidget*>(object);
    ASSERT_NE(d, nullptr) << name;
    EXPECT_TRUE(d->isVisible()) << name;
    // Tabbed docks: the raised one is the one whose body is visible.
    EXPECT_TRUE(d->widget()->isVisible()) << name;
  }
  EXPECT_FALSE(w.showPanel(QStringLiteral("radar")));
}

}  // namespace vireo::gstest
