// The banner's state from a snapshot alone: the 2 s silence rule, one-way, never heard.
#include <gtest/gtest.h>

#include "app/link_state.h"
#include "link/command_text.h"

namespace vireo::gstest {
namespace {

using gsapp::AgentState;
using gsapp::classify;

gslink::LinkSnapshot heard(float since_heard_ms, bool confirmed) {
  gslink::LinkSnapshot s;
  s.agent_text = "127.0.0.1:47800";
  s.running_for_ms = 60'000;
  s.agent.heard = true;
  s.agent.alive = since_heard_ms <= 2000;
  s.agent.confirmed = confirmed;
  s.agent.session_id = 1234;
  s.agent.vehicle_id = 7;
  s.agent.stats.counters.since_heard_ms = since_heard_ms;
  return s;
}

TEST(LinkState, ConnectedIsGreenAndNamesTheSessionAndVehicle) {
  const auto v = classify(heard(100, true));
  EXPECT_EQ(v.state, AgentState::connected);
  EXPECT_EQ(v.background, gsapp::alive_colour());
  EXPECT_TRUE(v.text.contains("session 1234, vehicle 7")) << v.text.toStdString();
}

TEST(LinkState, RedOnlyAfterMoreThanTwoSecondsOfSilence) {
  EXPECT_EQ(classify(heard(2000, true)).state, AgentState::connected);
  const auto lost = classify(heard(2001, true));
  EXPECT_EQ(lost.state, AgentState::lost);
  EXPECT_EQ(lost.background, gsapp::silent_colour());
  EXPECT_TRUE(lost.text.contains("silent for 2.0 s")) << lost.text.toStdString();
}

TEST(LinkState, HeardButNotConfirmedIsOneWay) {
  EXPECT_EQ(classify(heard(100, false)).state, AgentState::one_way);
}

TEST(LinkState, NeverHeardIsGreyAtFirstThenRed) {
  gslink::LinkSnapshot s;
  s.agent_text = "127.0.0.1:47800";
  s.agent.stats.counters.since_heard_ms = -1;
  s.running_for_ms = 500;
  EXPECT_EQ(classify(s).state, AgentState::connecting);
  s.running_for_ms = 2500;
  const auto v = classify(s);
  EXPECT_EQ(v.state, AgentState::never_heard);
  EXPECT_EQ(v.background, gsapp::silent_colour());
}

TEST(CommandText, DescribesOutcomesWithTheAgentsReason) {
  gslink::CommandReport r;
  r.status = gslink::CommandReport::Status::rejected;
  r.command_id = 4;
  r.description = "set_health_rate 500 Hz";
  r.reason = "set_health_rate: rate_hz 500.000000 outside 1..50";
  r.attempts = 1;
  EXPECT_EQ(gslink::describe(r),
            "command 4 set_health_rate 500 Hz: rejected (1 attempt): set_health_rate: rate_hz "
            "500.000000 outside 1..50");
  r.status = gslink::CommandReport::Status::not_sent;
  r.command_id = 0;
  r.reason = "not connected to an agent";
  EXPECT_EQ(gslink::describe(r),
            "command set_health_rate 500 Hz: not sent: not connected to an agent");
}

}  // namespace
}  // namespace vireo::gstest
