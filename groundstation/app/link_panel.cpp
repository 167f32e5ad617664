#include "app/link_panel.h"

#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QVBoxLayout>

#include "protocol/codec.h"

namespace vireo::gsapp {

namespace {

using protocol::DropReason;
using protocol::MessageType;

QLabel* value_label(QWidget* parent) {
  auto* l = new QLabel(QStringLiteral("-"), parent);
  l->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

QString count(std::uint64_t n) {
  return QString::number(n);
}

QString ms_or_dash(float ms, int decimals) {
  return ms < 0 ? QStringLiteral("-") : QString::number(ms, 'f', decimals);
}

QString seconds_or_never(float ms) {
  return ms < 0 ? QStringLiteral("never") : QString::number(ms / 1000.0, 'f', 1) + " s ago";
}

/// "bad_tag 3, replayed 1", or "none".
QString reasons_text(const std::vector<protocol::ReasonCount>& reasons) {
  QStringList parts;
  for (const auto& r : reasons) {
    parts << QStringLiteral("%1 %2")
                 .arg(protocol::to_string(static_cast<DropReason>(r.reason)))
                 .arg(r.count);
  }
  return parts.isEmpty() ? QStringLiteral("none") : parts.join(", ");
}

QString reasons_text(const std::array<std::uint64_t, protocol::kDropReasonCount + 1>& by_reason) {
  QStringList parts;
  for (std::size_t i = 1; i < by_reason.size(); ++i) {
    if (by_reason[i]) {
      parts << QStringLiteral("%1 %2")
                   .arg(protocol::to_string(static_cast<DropReason>(i)))
                   .arg(by_reason[i]);
    }
  }
  return parts.isEmpty() ? QStringLiteral("none") : parts.join(", ");
}

QGroupBox* group(const QString& title, QWidget* parent) {
  auto* g = new QGroupBox(title, parent);
  return g;
}

}  // namespace

LinkPanel::LinkPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);

  banner_ = new QLabel(this);
  banner_->setObjectName(QStringLiteral("linkStateBanner"));
  banner_->setWordWrap(true);
  banner_->setMinimumHeight(44);
  banner_->setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
  layout->addWidget(banner_);

  auto* agent_box = group(tr("Agent"), this);
  auto* agent_form = new QFormLayout(agent_box);
  address_ = new QLabel(QStringLiteral("-"), agent_box);
  session_ = new QLabel(QStringLiteral("-"), agent_box);
  confirmed_ = new QLabel(QStringLiteral("-"), agent_box);
  our_end_ = new QLabel(QStringLiteral("-"), agent_box);
  agent_form->addRow(tr("Address"), address_);
  agent_form->addRow(tr("Session"), session_);
  agent_form->addRow(tr("Hears us"), confirmed_);
  agent_form->addRow(tr("Our end"), our_end_);
  layout->addWidget(agent_box);

  auto* stats_box = group(tr("Link statistics"), this);
  auto* grid = new QGridLayout(stats_box);
  grid->setHorizontalSpacing(14);
  auto* ours_header = new QLabel(tr("<b>we receive</b>"), stats_box);
  auto* theirs_header = new QLabel(tr("<b>agent receives</b>"), stats_box);
  ours_header->setAlignment(Qt::AlignRight);
  theirs_header->setAlignment(Qt::AlignRight);
  ours_header->setToolTip(tr("What the ground station receives from the agent"));
  theirs_header->setToolTip(tr("What the agent receives from us (its AgentHealth.link)"));
  grid->addWidget(ours_header, 0, 1);
  grid->addWidget(theirs_header, 0, 2);
  const struct {
    const char* name;
    const char* tip;
  } rows[] = {
      {"Received", "authenticated datagrams accepted"},
      {"Lost", "sequence numbers never received"},
      {"Duplicated", "datagrams received twice (dropped)"},
      {"Reordered", "datagrams that arrived after a later one (accepted)"},
      {"Rejected", "datagrams dropped for any reason other than duplication"},
      {"Loss %", "lost / (received + lost) over the last 10 s"},
      {"RTT ms", "round-trip time from heartbeat echoes, smoothed"},
      {"Last heard", "time since the last accepted datagram"},
      {"Rejected by reason", "rejections split by DropReason"},
  };
  int r = 1;
  for (const auto& row : rows) {
    auto* name = new QLabel(tr(row.name), stats_box);
    name->setToolTip(tr(row.tip));
    grid->addWidget(name, r++, 0);
  }
  ours_ = makeColumn(grid, 1);
  theirs_ = makeColumn(grid, 2);
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(2, 1);
  layout->addWidget(stats_box);

  auto* rates_box = group(tr("Receive rates (last second)"), this);
  auto* rates_form = new QFormLayout(rates_box);
  for (int t = 1; t < protocol::kMessageTypeSlots; ++t) {
    // A ground station never takes commands (they are dropped as wrong_role): no row for them.
    if (static_cast<MessageType>(t) == MessageType::command) continue;
    rates_[t] = value_label(rates_box);
    rates_form->addRow(
        QString::fromLatin1(protocol::to_string(static_cast<MessageType>(t))) + " " + tr("Hz"),
        rates_[t]);
  }
  rx_bytes_ = value_label(rates_box);
  rates_form->addRow(tr("bytes/s"), rx_bytes_);
  layout->addWidget(rates_box);

  auto* other_box = group(tr("Socket"), this);
  auto* other_form = new QFormLayout(other_box);
  transport_ = new QLabel(other_box);
  unknown_ = new QLabel(other_box);
  transport_->setWordWrap(true);
  unknown_->setWordWrap(true);
  unknown_->setToolTip(tr("Datagrams from addresses other than the agent (scans, strays)"));
  other_form->addRow(tr("Datagrams"), transport_);
  other_form->addRow(tr("Other sources"), unknown_);
  layout->addWidget(other_box);

  layout->addStretch(1);
  showNotConnected();
}

LinkPanel::Column LinkPanel::makeColumn(QGridLayout* grid, int column) {
  QWidget* parent = grid->parentWidget();
  Column c;
  QLabel** fields[] = {&c.received, &c.lost,   &c.duplicated,  &c.reordered, &c.rejected,
                       &c.loss_pct, &c.rtt_ms, &c.since_heard, &c.reasons};
  int row = 1;
  for (QLabel** f : fields) {
    *f = value_label(parent);
    grid->addWidget(*f, row++, column);
  }
  c.reasons->setWordWrap(true);
  return c;
}

void LinkPanel::setBanner(const StateView& view) {
  view_ = view;
  banner_->setText(view.text);
  const QString sheet =
      QStringLiteral(
          "QLabel#linkStateBanner { background-color: %1; color: %2; font-weight: bold;"
          " padding: 6px 10px; border-radius: 4px; }")
          .arg(view.background.name(), view.foreground.name());
  // setStyleSheet() repolishes the label even for the same sheet; snapshots come at 5 Hz.
  if (banner_->styleSheet() != sheet) banner_->setStyleSheet(sheet);
}

void LinkPanel::showCounters(const Column& c, const protocol::LinkCounters& k,
                             const QString& reasons) {
  c.received->setText(count(k.received));
  c.lost->setText(count(k.lost));
  c.duplicated->setText(count(k.duplicated));
  c.reordered->setText(count(k.reordered));
  c.rejected->setText(count(k.rejected));
  c.loss_pct->setText(QString::number(k.loss_pct, 'f', 1));
  c.rtt_ms->setText(ms_or_dash(k.rtt_ms, 1));
  c.since_heard->setText(seconds_or_never(k.since_heard_ms));
  c.reasons->setText(reasons);
}

void LinkPanel::clearColumn(const Column& c) {
  for (QLabel* l : {c.received, c.lost, c.duplicated, c.reordered, c.rejected, c.loss_pct, c.rtt_ms,
                    c.since_heard, c.reasons}) {
    l->setText(QStringLiteral("-"));
  }
}

void LinkPanel::setColumnFresh(const Column& c, bool fresh) {
  for (QLabel* l : {c.received, c.lost, c.duplicated, c.reordered, c.rejected, c.loss_pct, c.rtt_ms,
                    c.since_heard, c.reasons}) {
    l->setEnabled(fresh);
  }
}

void LinkPanel::showSnapshot(const gslink::LinkSnapshot& s) {
  setBanner(classify(s));
  const link::PeerStatus& a = s.agent;
  address_->setText(s.agent_text);
  session_->setText(a.heard ? QStringLiteral("%1 (vehicle %2)").arg(a.session_id).arg(a.vehicle_id)
                            : tr("never heard"));
  const bool silent = view_.state == AgentState::lost || view_.state == AgentState::never_heard;
  confirmed_->setText(silent        ? tr("unknown while it is silent")
                      : a.confirmed ? tr("yes (its heartbeats carry our session)")
                                    : tr("not yet"));
  our_end_->setText(tr("UDP port %1, session %2").arg(s.local_port).arg(s.own_session_id));
  showCounters(ours_, a.stats.counters, reasons_text(a.stats.rejected_by_reason));
  const bool live = view_.state == AgentState::connected || view_.state == AgentState::one_way;
  setColumnFresh(theirs_, live);
  for (int t = 1; t < protocol::kMessageTypeSlots; ++t) {
    if (rates_[t]) rates_[t]->setText(QString::number(a.stats.rate_hz[t], 'f', 1));
  }
  rx_bytes_->setText(QString::number(a.stats.rx_bytes_per_s, 'f', 0));
  transport_->setText(tr("sent %1, send failed %2, received %3, oversized %4")
                          .arg(s.transport.sent)
                          .arg(s.transport.send_failed)
                          .arg(s.transport.received)
                          .arg(s.transport.oversized));
  unknown_->setText(tr("rejected %1 (%2)")
                        .arg(s.unknown_sources.counters.rejected)
                        .arg(reasons_text(s.unknown_sources.rejected_by_reason)));
}

void LinkPanel::showAgentHealth(const protocol::AgentHealth& h) {
  showCounters(theirs_, h.link, reasons_text(h.link.rejected_by_reason));
}

void LinkPanel::showNotConnected() {
  setBanner(not_connected_view());
  for (QLabel* l : {address_, session_, confirmed_, our_end_, rx_bytes_, transport_, unknown_}) {
    l->setText(QStringLiteral("-"));
  }
  for (QLabel* rate : rates_) {
    if (rate) rate->setText(QStringLiteral("-"));
  }
  clearColumn(ours_);
  clearColumn(theirs_);
}

}  // namespace vireo::gsapp
