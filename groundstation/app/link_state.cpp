#include "app/link_state.h"

namespace vireo::gsapp {

namespace {
const QColor kGreen(0x2e, 0x7d, 0x32);
const QColor kRed(0xc6, 0x28, 0x28);
const QColor kAmber(0xf9, 0xa8, 0x25);
const QColor kGrey(0x61, 0x61, 0x61);
const QColor kWhite(Qt::white);
const QColor kBlack(Qt::black);

QString seconds(double ms) {
  return QString::number(ms / 1000.0, 'f', 1) + " s";
}
}  // namespace

QColor alive_colour() {
  return kGreen;
}
QColor silent_colour() {
  return kRed;
}

StateView not_connected_view() {
  return {AgentState::not_connected, QStringLiteral("Not connected (Link > Connect...)"), kGrey,
          kWhite};
}

StateView classify(const gslink::LinkSnapshot& s) {
  const link::PeerStatus& a = s.agent;
  const float since_ms = a.stats.counters.since_heard_ms;
  const QString session =
      QStringLiteral("session %1, vehicle %2").arg(a.session_id).arg(a.vehicle_id);
  if (!a.heard || since_ms < 0) {
    if (static_cast<float>(s.running_for_ms) <= kSilentAfterMs) {
      return {AgentState::connecting, "Connecting to " + s.agent_text + "...", kGrey, kWhite};
    }
    return {AgentState::never_heard,
            "Never heard: no answer from " + s.agent_text + " for " +
                seconds(static_cast<double>(s.running_for_ms)),
            kRed, kWhite};
  }
  if (since_ms > kSilentAfterMs) {
    return {
        AgentState::lost,
        "Lost: agent " + s.agent_text + " silent for " + seconds(since_ms) + " (" + session + ")",
        kRed, kWhite};
  }
  if (!a.confirmed) {
    return {
        AgentState::one_way,
        "One-way: hearing agent " + s.agent_text + " (" + session + "), it does not hear us yet",
        kAmber, kBlack};
  }
  return {AgentState::connected, "Connected: agent " + s.agent_text + " (" + session + ")", kGreen,
          kWhite};
}

QString state_name(AgentState state) {
  switch (state) {
    case AgentState::not_connected:
      return QStringLiteral("not connected");
    case AgentState::connecting:
      return QStringLiteral("connecting");
    case AgentState::never_heard:
      return QStringLiteral("never heard");
    case AgentState::one_way:
      return QStringLiteral("one-way");
    case AgentState::connected:
      return QStringLiteral("connected");
    case AgentState::lost:
      return QStringLiteral("lost");
  }
  return QStringLiteral("unknown");
}

}  // namespace vireo::gsapp
