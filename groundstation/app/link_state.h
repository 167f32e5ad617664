/// @file
/// What the link panel's banner says and how it is coloured, decided from a snapshot alone.
#pragma once

#include <QColor>
#include <QString>

#include "link/link_snapshot.h"

namespace vireo::gsapp {

/// The agent is "silent" (banner red) when nothing authenticated has come from it for this long.
inline constexpr float kSilentAfterMs = 2000;

enum class AgentState {
  not_connected,  ///< no link running
  connecting,     ///< link started less than kSilentAfterMs ago, agent not heard yet
  never_heard,    ///< link running longer than that, agent never heard (red)
  one_way,        ///< we hear the agent but its heartbeats do not carry our session yet
  connected,      ///< we hear it and it hears us (green)
  lost,           ///< heard before, silent for more than kSilentAfterMs (red)
};

struct StateView {
  AgentState state = AgentState::not_connected;
  QString text;
  QColor background;
  QColor foreground;
};

StateView classify(const gslink::LinkSnapshot& snapshot);
/// The banner's background while the agent is heard and hears us (green).
QColor alive_colour();
/// The banner's background once it is silent for more than kSilentAfterMs (red).
QColor silent_colour();
StateView not_connected_view();
/// "connected", "lost", ... (stable words for tests and logs).
QString state_name(AgentState state);

}  // namespace vireo::gsapp
