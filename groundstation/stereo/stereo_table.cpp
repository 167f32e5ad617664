#include "stereo/stereo_table.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace vireo::gsstereo {

namespace {
const QString kStereo = QStringLiteral("stereo");
const QString kOnboard = QStringLiteral("onboard");
const QString kTruth = QStringLiteral("truth");
const QString kNone = QStringLiteral("–");

std::optional<gscharts::ErrorStats> against(const gscharts::TimeChart& chart,
                                            const QString& reference, double t_min_s, bool angle) {
  const gscharts::RollingSeries* estimate = chart.series(kStereo);
  const gscharts::RollingSeries* ref = chart.series(reference);
  if (estimate == nullptr || ref == nullptr) return std::nullopt;
  return gscharts::error_stats(*estimate, *ref, t_min_s, 0.5, angle);
}

QString number(double v) {
  return QString::number(v, 'g', 3);
}
}  // namespace

QuantityErrors quantity_errors(const gscharts::TimeChart& chart, double t_min_s, bool angle) {
  return {against(chart, kOnboard, t_min_s, angle), against(chart, kTruth, t_min_s, angle)};
}

std::optional<double> StereoTable::validPercent() const {
  if (frames == 0) return std::nullopt;
  return 100.0 * static_cast<double>(valid) / static_cast<double>(frames);
}

std::optional<double> StereoTable::motionValidPercent() const {
  if (frames == 0) return std::nullopt;
  return 100.0 * static_cast<double>(motion_valid) / static_cast<double>(frames);
}

std::optional<double> StereoTable::heightRmsePercent(
    const std::optional<gscharts::ErrorStats>& e) const {
  if (!e || !mean_height_m || *mean_height_m <= 0) return std::nullopt;
  return 100.0 * e->rmse / *mean_height_m;
}

ErrorTable::ErrorTable(QWidget* parent)
    : QWidget(parent), table_(new QTableWidget(kRows, kColumns, this)), status_(new QLabel(this)) {
  setObjectName(QStringLiteral("stereoErrorTable"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  table_->setHorizontalHeaderLabels({tr("MSE\nonboard"), tr("RMSE\nonboard"), tr("bias\nonboard"),
                                     tr("MSE\ntruth"), tr("RMSE\ntruth"), tr("bias\ntruth")});
  // MSE in the unit squared (m², deg²), RMSE and bias in the unit.
  table_->setVerticalHeaderLabels({tr("height (m)"), tr("x (m)"), tr("y (m)"), tr("yaw (deg)")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setToolTip(
      tr("Stereo minus reference over the visible window; bias = mean error. Height is compared "
         "with altitude (-down); x, y, yaw with the reference's motion since the first "
         "motion-valid stereo frame, in that moment's level heading frame."));
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      auto* item = new QTableWidgetItem(kNone);
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(r, c, item);
    }
  }
  // As tall as its four rows, so the charts get the rest of the panel.
  table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
  table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  table_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  table_->setFocusPolicy(Qt::NoFocus);
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(table_);
  layout->addWidget(status_);
}

void ErrorTable::setNumbers(const StereoTable& t) {
  const QuantityErrors* rows[kRows] = {&t.height_m, &t.x_m, &t.y_m, &t.yaw_deg};
  bool any_truth = false;
  for (int r = 0; r < kRows; ++r) {
    const auto fill = [&](int first_column, const std::optional<gscharts::ErrorStats>& e) {
      if (!e) {
        for (int c = 0; c < 3; ++c) table_->item(r, first_column + c)->setText(kNone);
        return;
      }
      // Units are in the row and column headers, so the cells stay narrow.
      QString rmse = number(e->rmse);
      if (r == kHeight) {
        if (const auto pct = t.heightRmsePercent(e)) {
          rmse += QStringLiteral(" (%1%)").arg(*pct, 0, 'f', 2);
        }
      }
      table_->item(r, first_column)->setText(number(e->mse));
      table_->item(r, first_column + 1)->setText(rmse);
      table_->item(r, first_column + 2)->setText(number(e->bias));
    };
    fill(kMseOnboard, rows[r]->vs_onboard);
    fill(kMseTruth, rows[r]->vs_truth);
    any_truth = any_truth || rows[r]->vs_truth.has_value();
  }
  // A source without truth (the real vehicle, most datasets): no truth columns at all.
  for (int c = kMseTruth; c <= kBiasTruth; ++c) table_->setColumnHidden(c, !any_truth);

  QStringList parts;
  if (const auto v = t.validPercent()) {
    parts << tr("%1 frames in the window: valid %2 %, motion valid %3 %")
                 .arg(t.frames)
                 .arg(*v, 0, 'f', 1)
                 .arg(*t.motionValidPercent(), 0, 'f', 1);
  } else {
    parts << tr("no stereo frames in the window");
  }
  if (t.have_latest) {
    parts << tr("latest: %1 matches, %2 inliers, residual %3 m%4")
                 .arg(t.latest_matches)
                 .arg(t.latest_inliers)
                 .arg(t.latest_residual_m, 0, 'f', 4)
                 .arg(t.latest_valid ? QString() : tr(", invalid"));
  }
  if (t.last_invalid_t_s) {
    parts << tr("last invalid at %1 s: %2")
                 .arg(*t.last_invalid_t_s, 0, 'f', 1)
                 .arg(t.last_invalid_reason.isEmpty() ? tr("(no reason given)")
                                                      : t.last_invalid_reason);
  }
  status_->setText(parts.join(QStringLiteral(" | ")));
}

}  // namespace vireo::gsstereo
