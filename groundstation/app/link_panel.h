/// @file
/// The "Link" dock: the state of the link to the agent, live, and its statistics seen from both
/// ends. Its banner is green while the agent is heard and hears us, red once it has been silent
/// for more than 2 s (kSilentAfterMs).
#pragma once

#include <QColor>
#include <QString>
#include <QWidget>

#include <array>

#include "app/link_state.h"
#include "link/link_snapshot.h"
#include "protocol/schema.h"
#include "protocol/stats.h"

class QLabel;
class QGridLayout;

namespace vireo::gsapp {

class LinkPanel : public QWidget {
  Q_OBJECT
 public:
  explicit LinkPanel(QWidget* parent = nullptr);

  /// Our end's view: state, counters, rates, transport (LinkWorker::snapshotReady, ~5 Hz).
  void showSnapshot(const gslink::LinkSnapshot& snapshot);
  /// The agent's own view of the link (AgentHealth.link).
  void showAgentHealth(const protocol::AgentHealth& health);
  /// No link running: grey banner, values cleared.
  void showNotConnected();

  AgentState state() const { return view_.state; }
  /// The banner's text, e.g. "Connected: agent 127.0.0.1:47800 (session 42, vehicle 1)".
  QString stateText() const { return view_.text; }
  /// The banner's background colour.
  QColor stateColor() const { return view_.background; }

 private:
  /// One column of the statistics table: one end's receive side.
  struct Column {
    QLabel* received = nullptr;
    QLabel* lost = nullptr;
    QLabel* duplicated = nullptr;
    QLabel* reordered = nullptr;
    QLabel* rejected = nullptr;
    QLabel* loss_pct = nullptr;
    QLabel* rtt_ms = nullptr;
    QLabel* since_heard = nullptr;
    QLabel* reasons = nullptr;
  };
  void setBanner(const StateView& view);
  Column makeColumn(QGridLayout* grid, int column);
  static void showCounters(const Column& c, const protocol::LinkCounters& counters,
                           const QString& reasons);
  static void clearColumn(const Column& c);
  void setColumnFresh(const Column& c, bool fresh);

  QLabel* banner_ = nullptr;
  QLabel* address_ = nullptr;
  QLabel* session_ = nullptr;
  QLabel* confirmed_ = nullptr;
  QLabel* our_end_ = nullptr;
  Column ours_;
  Column theirs_;
  std::array<QLabel*, protocol::kMessageTypeSlots> rates_{};
  QLabel* rx_bytes_ = nullptr;
  QLabel* unknown_ = nullptr;
  QLabel* transport_ = nullptr;
  StateView view_;
};

}  // namespace vireo::gsapp
