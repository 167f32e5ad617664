// The link panel against a live agent: connected (green), lost after more than 2 s of silence
// (red), and connected again by itself when an agent comes back on the same port (a new session).
#include <gtest/gtest.h>

#include <QElapsedTimer>

#include <memory>

#include "app/event_log.h"
#include "app/link_panel.h"
#include "app/link_state.h"
#include "app/main_window.h"
#include "app/vehicle_view.h"
#include "in_process_agent.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using gsapp::AgentState;

TEST(LinkPanel, GoesFromConnectedToLostAndBackWhenTheAgentRestarts) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  auto agent = std::make_unique<InProcessAgent>(files.key(), 0);
  const std::uint16_t port = agent->port();
  const std::uint32_t first_session = agent->session_id();
  const QString address = QStringLiteral("127.0.0.1:%1").arg(port);

  gsapp::MainWindow window;
  window.show();
  ASSERT_EQ(window.connectToAgent(address, files.keyFile()), QString());
  gsapp::LinkPanel& panel = *window.linkPanel();
  gsapp::EventLog& log = *window.eventLog();

  // Connected: green, naming the agent's session; its health reaches the vehicle view.
  ASSERT_TRUE(wait_until([&] { return panel.state() == AgentState::connected; }, 5000))
      << panel.stateText().toStdString();
  EXPECT_EQ(panel.stateColor(), gsapp::alive_colour());
  EXPECT_TRUE(panel.stateText().contains(QString::number(first_session)))
      << panel.stateText().toStdString();
  EXPECT_TRUE(wait_until([&] { return window.vehicleView()->loopRows() == 1; }, 3000));
  EXPECT_TRUE(log.contains("connecting to " + address));
  EXPECT_TRUE(wait_until([&] { return log.contains(" connected (session "); }, 2000))
      << log.toPlainText().toStdString();

  // The agent goes silent: still green for well under 2 s, red once past 2 s.
  agent.reset();
  QElapsedTimer silent;
  silent.start();
  pump_for(1200);
  EXPECT_EQ(panel.state(), AgentState::connected)
      << "turned " << panel.stateText().toStdString() << " after only 1.2 s of silence";
  ASSERT_TRUE(wait_until([&] { return panel.state() == AgentState::lost; }, 4000))
      << panel.stateText().toStdString();
  EXPECT_GE(silent.elapsed(), 1800);  // 2 s since the last datagram, heard at most ~0.1 s before
  EXPECT_EQ(panel.stateColor(), gsapp::silent_colour());
  EXPECT_TRUE(panel.stateText().startsWith("Lost")) << panel.stateText().toStdString();
  EXPECT_TRUE(wait_until([&] { return log.contains(" lost: silent for "); }, 1000))
      << log.toPlainText().toStdString();

  // An agent comes back on the same port: the ground station has kept sending heartbeats, so
  // it reconnects without anyone asking, and says the agent restarted.
  agent = std::make_unique<InProcessAgent>(files.key(), port);
  ASSERT_NE(agent->session_id(), first_session);
  ASSERT_TRUE(wait_until([&] { return panel.state() == AgentState::connected; }, 5000))
      << panel.stateText().toStdString();
  EXPECT_EQ(panel.stateColor(), gsapp::alive_colour());
  EXPECT_TRUE(panel.stateText().contains(QString::number(agent->session_id())))
      << panel.stateText().toStdString();
  EXPECT_TRUE(wait_until([&] { return log.contains("restarted (new session)"); }, 1000))
      << log.toPlainText().toStdString();
}

TEST(LinkPanel, TurnsRedWhenTheAgentIsNeverHeard) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  // A port nobody answers on: bind an agent to learn a free port, then stop it.
  std::uint16_t port = 0;
  { port = InProcessAgent(files.key(), 0).port(); }

  gsapp::MainWindow window;
  ASSERT_EQ(window.connectToAgent(QStringLiteral("127.0.0.1:%1").arg(port), files.keyFile()),
            QString());
  gsapp::LinkPanel& panel = *window.linkPanel();
  ASSERT_TRUE(wait_until([&] { return panel.state() == AgentState::connecting; }, 2000));
  ASSERT_TRUE(wait_until([&] { return panel.state() == AgentState::never_heard; }, 4000))
      << panel.stateText().toStdString();
  EXPECT_EQ(panel.stateColor(), gsapp::silent_colour());
  EXPECT_TRUE(wait_until([&] { return window.eventLog()->contains("no answer from"); }, 3000));

  window.disconnectFromAgent();
  EXPECT_EQ(panel.state(), AgentState::not_connected);
  // Snapshots of the stopped link that were already queued do not bring the banner back.
  pump_for(500);
  EXPECT_EQ(panel.state(), AgentState::not_connected);
  EXPECT_TRUE(window.eventLog()->contains("disconnected from 127.0.0.1:"));
}

}  // namespace
}  // namespace vireo::gstest
