// Commands end to end against the real vireo-agent: set_health_rate is applied (and the agent's
// health shows the new rate), an out-of-range rate is rejected with the agent's reason, and a
// command without an agent is not sent.
#include <gtest/gtest.h>

#include "agent_process.h"
#include "app/event_log.h"
#include "app/link_panel.h"
#include "app/main_window.h"
#include "app/vehicle_view.h"
#include "link/command_report.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using Status = gslink::CommandReport::Status;

TEST(GroundStationCommands, SetHealthRateIsAppliedAndOutOfRangeIsRejectedWithTheAgentsReason) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  AgentProcess agent(files.keyFile());
  ASSERT_NE(agent.port(), 0) << agent.output().toStdString();

  gsapp::MainWindow window;
  ASSERT_EQ(
      window.connectToAgent(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile()),
      QString());
  ASSERT_TRUE(
      wait_until([&] { return window.linkPanel()->state() == gsapp::AgentState::connected; }, 5000))
      << window.linkPanel()->stateText().toStdString() << "\n"
      << agent.output().toStdString();
  ASSERT_TRUE(wait_until([&] { return window.vehicleView()->healthRateText() == "10.0 Hz"; }, 3000))
      << window.vehicleView()->healthRateText().toStdString();

  window.requestHealthRate(20);
  ASSERT_TRUE(
      wait_until([&] { return window.lastCommandReport().status == Status::applied; }, 5000))
      << window.eventLog()->toPlainText().toStdString();
  EXPECT_EQ(window.lastCommandReport().description, "set_health_rate 20 Hz");
  EXPECT_TRUE(window.eventLog()->contains("> command set_health_rate 20 Hz requested"));
  EXPECT_TRUE(window.eventLog()->contains(": sent"));
  EXPECT_TRUE(window.eventLog()->contains("set_health_rate 20 Hz: applied"))
      << window.eventLog()->toPlainText().toStdString();
  // The agent's own health says it took effect.
  EXPECT_TRUE(wait_until([&] { return window.vehicleView()->healthRateText() == "20.0 Hz"; }, 3000))
      << window.vehicleView()->healthRateText().toStdString();
  EXPECT_TRUE(wait_until([&] { return window.vehicleView()->commandsAppliedText() == "1"; }, 3000));

  window.requestHealthRate(500);
  ASSERT_TRUE(
      wait_until([&] { return window.lastCommandReport().status == Status::rejected; }, 5000))
      << window.eventLog()->toPlainText().toStdString();
  const QString reason = window.lastCommandReport().reason;
  EXPECT_TRUE(reason.contains("outside 1..50")) << reason.toStdString();
  EXPECT_TRUE(
      window.eventLog()->contains("set_health_rate 500 Hz: rejected (1 attempt): " + reason))
      << window.eventLog()->toPlainText().toStdString();
  // Rejected means not applied: the rate stays.
  pump_for(300);
  EXPECT_EQ(window.vehicleView()->healthRateText(), "20.0 Hz");
  EXPECT_EQ(window.vehicleView()->commandsAppliedText(), "1");
}

TEST(GroundStationCommands, IsNotSentWithoutAnAgent) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  gsapp::MainWindow window;
  window.requestHealthRate(20);
  ASSERT_TRUE(wait_until(
      [&] { return window.lastCommandReport().description == "set_health_rate 20 Hz"; }, 2000));
  EXPECT_EQ(window.lastCommandReport().status, Status::not_sent);
  EXPECT_EQ(window.lastCommandReport().reason, "not connected to an agent");
  EXPECT_TRUE(window.eventLog()->contains("set_health_rate 20 Hz: not sent"));
}

}  // namespace
}  // namespace vireo::gstest
