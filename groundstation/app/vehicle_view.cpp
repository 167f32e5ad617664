#include "app/vehicle_view.h"

#include <QFont>
#include <QFormLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

namespace vireo::gsapp {

namespace {

QLabel* big_value(QWidget* parent) {
  auto* l = new QLabel(QStringLiteral("-"), parent);
  QFont f = l->font();
  f.setPointSizeF(f.pointSizeF() * 1.4);
  f.setBold(true);
  l->setFont(f);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

/// Sets the text of the cell at (row, column), creating it the first time. Reusing the item keeps
/// an unchanged value free (QTableWidgetItem::setData ignores an equal value); a new item every
/// health message re-laid out the table 10 times a second.
void set_cell(QTableWidget* table, int row, int column, const QString& text, bool number) {
  if (QTableWidgetItem* item = table->item(row, column)) {
    item->setText(text);
    return;
  }
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
  if (number) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  table->setItem(row, column, item);
}

}  // namespace

QString format_uptime(std::uint64_t uptime_ms) {
  const std::uint64_t s = uptime_ms / 1000;
  const QString hms = QStringLiteral("%1:%2:%3")
                          .arg((s / 3600) % 24, 2, 10, QChar('0'))
                          .arg((s / 60) % 60, 2, 10, QChar('0'))
                          .arg(s % 60, 2, 10, QChar('0'));
  return s >= 86400 ? QStringLiteral("%1 d %2").arg(s / 86400).arg(hms) : hms;
}

VehicleView::VehicleView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(12, 12, 12, 12);

  auto* title = new QLabel(tr("<h2>Vehicle</h2>"), this);
  layout->addWidget(title);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);

  auto* health_box = new QGroupBox(tr("Agent health"), this);
  auto* form = new QFormLayout(health_box);
  form->setHorizontalSpacing(24);
  form->setVerticalSpacing(8);
  uptime_ = big_value(health_box);
  cpu_ = big_value(health_box);
  rss_ = big_value(health_box);
  health_rate_ = big_value(health_box);
  commands_ = big_value(health_box);
  form->addRow(tr("Uptime"), uptime_);
  form->addRow(tr("CPU load (100 % = one core)"), cpu_);
  form->addRow(tr("Resident memory"), rss_);
  form->addRow(tr("Health rate"), health_rate_);
  form->addRow(tr("Commands applied"), commands_);
  layout->addWidget(health_box);

  auto* loops_box = new QGroupBox(tr("Loops"), this);
  auto* loops_layout = new QVBoxLayout(loops_box);
  loops_ = new QTableWidget(0, 4, loops_box);
  loops_->setHorizontalHeaderLabels(
      {tr("Loop"), tr("Rate Hz"), tr("Period max ms"), tr("Overruns")});
  loops_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  loops_->verticalHeader()->setVisible(false);
  loops_->setSelectionMode(QAbstractItemView::NoSelection);
  loops_->setMinimumHeight(120);
  loops_layout->addWidget(loops_);
  layout->addWidget(loops_box, 1);

  age_timer_ = new QTimer(this);
  age_timer_->setInterval(250);
  connect(age_timer_, &QTimer::timeout, this, &VehicleView::updateAge);
  clear();
}

void VehicleView::clear() {
  since_health_.invalidate();
  age_timer_->stop();
  status_->setText(tr("No health received from an agent yet."));
  for (QLabel* l : {uptime_, cpu_, rss_, health_rate_, commands_}) {
    l->setText(QStringLiteral("-"));
    l->setEnabled(true);
  }
  loops_->setRowCount(0);
  loops_->setEnabled(true);
}

void VehicleView::showHealth(const protocol::AgentHealth& h) {
  since_health_.start();
  if (!age_timer_->isActive()) age_timer_->start();
  uptime_->setText(format_uptime(h.uptime_ms));
  cpu_->setText(QString::number(h.cpu_load_pct, 'f', 1) + " %");
  rss_->setText(QString::number(static_cast<double>(h.rss_bytes) / (1024.0 * 1024.0), 'f', 1) +
                " MB");
  health_rate_->setText(QString::number(h.health_rate_hz, 'f', 1) + " Hz");
  commands_->setText(QString::number(h.commands_applied));
  if (loops_->rowCount() != static_cast<int>(h.loops.size()))
    loops_->setRowCount(static_cast<int>(h.loops.size()));
  int row = 0;
  for (const protocol::LoopStat& loop : h.loops) {
    set_cell(loops_, row, 0, QString::fromStdString(loop.name), false);
    set_cell(loops_, row, 1, QString::number(loop.rate_hz, 'f', 1), true);
    set_cell(loops_, row, 2, QString::number(loop.period_max_ms, 'f', 1), true);
    set_cell(loops_, row, 3, QString::number(loop.overruns), true);
    ++row;
  }
  updateAge();
}

void VehicleView::updateAge() {
  if (!since_health_.isValid()) return;
  const qint64 age_ms = since_health_.elapsed();
  const bool stale = age_ms > kStaleAfterMs;
  status_->setText(stale
                       ? tr("<span style='color:#c62828'><b>Stale:</b> last health %1 s ago</span>")
                             .arg(QString::number(static_cast<double>(age_ms) / 1000.0, 'f', 1))
                       : tr("Live: health received %1 s ago")
                             .arg(QString::number(static_cast<double>(age_ms) / 1000.0, 'f', 1)));
  for (QLabel* l : {uptime_, cpu_, rss_, health_rate_, commands_}) l->setEnabled(!stale);
  loops_->setEnabled(!stale);
}

QString VehicleView::commandsAppliedText() const {
  return commands_->text();
}
QString VehicleView::healthRateText() const {
  return health_rate_->text();
}
int VehicleView::loopRows() const {
  return loops_->rowCount();
}

}  // namespace vireo::gsapp
