#include "tuning/slot_page.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSplitter>
#include <QTabWidget>
#include <QVBoxLayout>

#include <cmath>

#include "fuzzy/controller.h"
#include "fuzzy_io/formats.h"
#include "fuzzyview/surface_view.h"
#include "fuzzyview/variable_view.h"
#include "tuning/rule_grid.h"
#include "tuning/rules_editor.h"
#include "tuning/term_fields.h"

namespace vireo::gstuning {

SlotPage::SlotPage(SlotTuner& tuner, QWidget* parent) : QWidget(parent), tuner_(tuner) {
  auto* layout = new QVBoxLayout(this);
  auto* header = new QHBoxLayout;
  running_label_ = new QLabel(this);
  running_label_->setObjectName(QStringLiteral("runningLabel"));
  QFont bold = running_label_->font();
  bold.setBold(true);
  running_label_->setFont(bold);
  apply_label_ = new QLabel(this);
  apply_label_->setObjectName(QStringLiteral("applyLabel"));
  apply_label_->setWordWrap(true);
  header->addWidget(running_label_);
  header->addWidget(apply_label_, 1);
  layout->addLayout(header);
  layout->addWidget(buildToolbar());
  layout->addWidget(buildProbation());

  auto* split = new QSplitter(Qt::Horizontal, this);
  auto* scroll = new QScrollArea(split);
  variables_ = new QWidget(scroll);
  new QVBoxLayout(variables_);
  scroll->setWidget(variables_);
  scroll->setWidgetResizable(true);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(360);  // the curves need room to be dragged
  split->addWidget(scroll);

  tabs_ = new QTabWidget(split);
  auto* surface_page = new QWidget(tabs_);
  auto* surface_layout = new QVBoxLayout(surface_page);
  surface_view_ = new gsfuzzyview::SurfaceView(surface_page);
  change_view_ = new gsfuzzyview::SurfaceView(surface_page);
  change_label_ = new QLabel(surface_page);
  surface_layout->addWidget(new QLabel(tr("Output over the two inputs (edited), live trail:")));
  surface_layout->addWidget(surface_view_, 1);
  surface_layout->addWidget(change_label_);
  surface_layout->addWidget(change_view_, 1);
  tabs_->addTab(surface_page, tr("Surface"));
  grid_ = new RuleGrid(tabs_);
  tabs_->addTab(grid_, tr("Rule table"));
  rules_ = new RulesEditor(tabs_);
  tabs_->addTab(rules_, tr("Rules"));
  tabs_->addTab(buildHistory(), tr("History"));
  tabs_->addTab(buildEnvelope(), tr("Envelope"));
  split->addWidget(tabs_);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  split->setSizes({600, 600});  // half each, whatever the size hints say
  layout->addWidget(split, 1);

  problems_label_ = new QLabel(this);
  problems_label_->setObjectName(QStringLiteral("problemsLabel"));
  problems_label_->setStyleSheet(QStringLiteral("color: #b00020"));
  problems_label_->setWordWrap(true);
  layout->addWidget(problems_label_);

  connect(grid_, &RuleGrid::tableEdited, this, [this](const fuzzy::Table& t) {
    fuzzy::Definition d = tuner_.edited();
    d.table = t;
    propose(d, false);
  });
  connect(rules_, &RulesEditor::rulesEdited, this, [this](const std::vector<fuzzy::Rule>& r) {
    fuzzy::Definition d = tuner_.edited();
    d.rules = r;
    propose(d, false);
  });
  connect(&tuner_, &SlotTuner::editedChanged, this, &SlotPage::onEdited);
  connect(&tuner_, &SlotTuner::runningChanged, this, &SlotPage::onRunning);
  connect(&tuner_, &SlotTuner::applyChanged, this, &SlotPage::onApplyState);
  connect(&tuner_, &SlotTuner::liveChanged, this, &SlotPage::onLive);
  onRunning();
  onEdited();
  onApplyState();
}

QWidget* SlotPage::buildToolbar() {
  auto* bar = new QWidget(this);
  auto* row = new QHBoxLayout(bar);
  row->setContentsMargins(0, 0, 0, 0);
  apply_ = new QPushButton(tr("Apply"), bar);
  apply_->setObjectName(QStringLiteral("applyButton"));
  revert_ = new QPushButton(tr("Revert"), bar);
  undo_ = new QPushButton(tr("Undo"), bar);
  redo_ = new QPushButton(tr("Redo"), bar);
  undo_->setShortcut(QKeySequence::Undo);
  redo_->setShortcut(QKeySequence::Redo);
  connect(apply_, &QPushButton::clicked, this, [this] { applyEdits(false); });
  connect(revert_, &QPushButton::clicked, &tuner_, &SlotTuner::revert);
  connect(undo_, &QPushButton::clicked, &tuner_, &SlotTuner::undo);
  connect(redo_, &QPushButton::clicked, &tuner_, &SlotTuner::redo);
  for (QPushButton* b : {apply_, revert_, undo_, redo_}) row->addWidget(b);
  row->addSpacing(12);
  step_field_ = new QComboBox(bar);
  step_field_->setMinimumContentsLength(22);
  step_field_->setToolTip(tr("The field the step buttons change"));
  step_size_ = new QComboBox(bar);
  for (int pct : {1, 5, 10}) step_size_->addItem(QStringLiteral("%1 %").arg(pct), pct);
  step_size_->setCurrentIndex(1);
  auto* minus = new QPushButton(QStringLiteral("−"), bar);
  auto* plus = new QPushButton(QStringLiteral("+"), bar);
  minus->setMaximumWidth(32);
  plus->setMaximumWidth(32);
  connect(minus, &QPushButton::clicked, this, [this] { nudge(-1); });
  connect(plus, &QPushButton::clicked, this, [this] { nudge(+1); });
  row->addWidget(step_field_);
  row->addWidget(step_size_);
  row->addWidget(minus);
  row->addWidget(plus);
  row->addStretch(1);
  auto* open = new QPushButton(tr("Open..."), bar);
  auto* save = new QPushButton(tr("Save as..."), bar);
  open->setToolTip(tr("Vireo JSON, fuzzylite FLL or MATLAB FIS into the editor"));
  save->setToolTip(tr("The edited controller as Vireo JSON, fuzzylite FLL or MATLAB FIS"));
  connect(open, &QPushButton::clicked, this, &SlotPage::openFile);
  connect(save, &QPushButton::clicked, this, &SlotPage::saveFile);
  row->addWidget(open);
  row->addWidget(save);
  return bar;
}

QWidget* SlotPage::buildProbation() {
  auto* box = new QWidget(this);
  auto* row = new QHBoxLayout(box);
  row->setContentsMargins(0, 0, 0, 0);
  auto spin = [box](double lo, double hi, double value, const QString& suffix) {
    auto* s = new QDoubleSpinBox(box);
    s->setRange(lo, hi);
    s->setValue(value);
    s->setSuffix(suffix);
    s->setDecimals(1);
    s->setKeyboardTracking(false);
    return s;
  };
  const ProbationOptions defaults;
  window_s_ = spin(0, 600, defaults.window_s, tr(" s"));
  max_rms_px_ = spin(0, 10000, defaults.max_error_rms_px, tr(" px"));
  max_peak_px_ = spin(0, 10000, defaults.max_error_px, tr(" px"));
  on_target_lost_ = new QCheckBox(tr("target lost"), box);
  on_link_lost_ = new QCheckBox(tr("link lost"), box);
  on_target_lost_->setChecked(defaults.on_target_lost);
  on_link_lost_->setChecked(defaults.on_link_lost);
  confirm_above_ = spin(0, 1e6, 0, QString());
  confirm_above_->setDecimals(3);
  confirm_above_->setToolTip(
      tr("Apply asks first when the surface changes by more than this "
         "(the output's units; 0 = a quarter of its range)"));
  row->addWidget(new QLabel(tr("Probation"), box));
  row->addWidget(window_s_);
  row->addWidget(new QLabel(tr("roll back if error RMS >"), box));
  row->addWidget(max_rms_px_);
  row->addWidget(new QLabel(tr("or |error| >"), box));
  row->addWidget(max_peak_px_);
  row->addWidget(new QLabel(tr("or"), box));
  row->addWidget(on_target_lost_);
  row->addWidget(on_link_lost_);
  row->addSpacing(12);
  row->addWidget(new QLabel(tr("confirm if |change| >"), box));
  row->addWidget(confirm_above_);
  row->addStretch(1);
  return box;
}

QWidget* SlotPage::buildEnvelope() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  layout->addWidget(new QLabel(tr("Bounds an edit cannot leave (the safety envelope):"), page));
  auto* row = new QHBoxLayout;
  bound_field_ = new QComboBox(page);
  bound_lo_ = new QDoubleSpinBox(page);
  bound_hi_ = new QDoubleSpinBox(page);
  for (QDoubleSpinBox* s : {bound_lo_, bound_hi_}) {
    s->setRange(-1e9, 1e9);
    s->setDecimals(4);
  }
  auto* set = new QPushButton(tr("Set"), page);
  auto* clear = new QPushButton(tr("Clear"), page);
  row->addWidget(bound_field_, 1);
  row->addWidget(bound_lo_);
  row->addWidget(new QLabel(QStringLiteral(".."), page));
  row->addWidget(bound_hi_);
  row->addWidget(set);
  row->addWidget(clear);
  layout->addLayout(row);
  bounds_label_ = new QLabel(page);
  bounds_label_->setWordWrap(true);
  layout->addWidget(bounds_label_);
  layout->addStretch(1);
  auto show_bounds = [this] {
    QStringList lines;
    for (const auto& [field, b] : tuner_.bounds()) {
      lines
          << QStringLiteral("%1: %2 .. %3").arg(QString::fromStdString(field)).arg(b.lo).arg(b.hi);
    }
    bounds_label_->setText(lines.isEmpty() ? tr("none") : lines.join('\n'));
  };
  connect(set, &QPushButton::clicked, this, [this, show_bounds] {
    tuner_.setBound(bound_field_->currentText().toStdString(),
                    {bound_lo_->value(), bound_hi_->value()});
    show_bounds();
  });
  connect(clear, &QPushButton::clicked, this, [this, show_bounds] {
    tuner_.clearBound(bound_field_->currentText().toStdString());
    show_bounds();
  });
  connect(bound_field_, &QComboBox::currentTextChanged, this, [this](const QString& field) {
    for (const auto& [name, value] : numeric_fields(tuner_.edited())) {
      if (QString::fromStdString(name) != field) continue;
      auto b = tuner_.bounds().find(name);
      bound_lo_->setValue(b != tuner_.bounds().end() ? b->second.lo : value);
      bound_hi_->setValue(b != tuner_.bounds().end() ? b->second.hi : value);
    }
  });
  show_bounds();
  return page;
}

QWidget* SlotPage::buildHistory() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  history_ = new QListWidget(page);
  history_->setObjectName(QStringLiteral("historyList"));
  layout->addWidget(new QLabel(tr("Versions the agent holds:"), page));
  layout->addWidget(history_, 1);
  auto* row = new QHBoxLayout;
  auto* rollback = new QPushButton(tr("Roll back to"), page);
  auto* load = new QPushButton(tr("Load into editor"), page);
  row->addWidget(rollback);
  row->addWidget(load);
  row->addStretch(1);
  layout->addLayout(row);
  connect(rollback, &QPushButton::clicked, this, &SlotPage::rollbackSelected);
  connect(load, &QPushButton::clicked, this, [this] {
    if (QListWidgetItem* item = history_->currentItem()) {
      tuner_.fetch(item->data(Qt::UserRole).toULongLong());
    }
  });
  return page;
}

ProbationOptions SlotPage::probationOptions() const {
  return {window_s_->value(), max_rms_px_->value(), max_peak_px_->value(),
          on_target_lost_->isChecked(), on_link_lost_->isChecked()};
}

double SlotPage::confirmAbove() const {
  if (confirm_above_->value() > 0) return confirm_above_->value();
  const auto& outs = tuner_.edited().outputs;
  return outs.empty() ? 0 : 0.25 * (outs[0].max - outs[0].min);
}

void SlotPage::applyEdits(bool confirmed) {
  if (!confirmed && change_ && change_->max_abs_change > confirmAbove()) {
    const auto answer = QMessageBox::question(
        this, tr("Apply a large change?"),
        tr("The output changes by up to %1 at (%2, %3), more than %4. Apply it?")
            .arg(change_->max_abs_change, 0, 'g', 4)
            .arg(change_->at_x, 0, 'g', 4)
            .arg(change_->at_y, 0, 'g', 4)
            .arg(confirmAbove(), 0, 'g', 4));
    if (answer != QMessageBox::Yes) return;
  }
  if (auto why = tuner_.apply(probationOptions())) showProblems(*why);
}

void SlotPage::rollbackSelected() {
  if (QListWidgetItem* item = history_->currentItem()) {
    tuner_.rollback(item->data(Qt::UserRole).toULongLong());
  }
}

void SlotPage::propose(const fuzzy::Definition& d, bool merge) {
  refusal_.clear();
  if (auto why = tuner_.edit(d, merge)) {
    onEdited();  // the widgets return to the model's state
    showProblems(*why);
  }
}

void SlotPage::nudge(double sign) {
  const std::string field = step_field_->currentText().toStdString();
  if (auto why = tuner_.nudge(field, sign * step_size_->currentData().toDouble()))
    showProblems(*why);
}

void SlotPage::openFile() {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Open a controller"), {},
                                   tr("Controllers (*.json *.fll *.fis);;Vireo JSON "
                                      "(*.json);;fuzzylite (*.fll);;MATLAB FIS (*.fis)"));
  if (path.isEmpty()) return;
  auto file = fuzzy_io::read_file(path.toStdString());
  if (!file) {
    showProblems(QString::fromStdString(fuzzy::to_string(file.error().front())));
    return;
  }
  if (auto why = tuner_.load(file->definition)) showProblems(*why);
}

void SlotPage::saveFile() {
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Save the controller"), tuner_.slot() + QStringLiteral(".json"),
      tr("Vireo JSON (*.json);;fuzzylite (*.fll);;MATLAB FIS (*.fis)"));
  if (path.isEmpty()) return;
  auto notes = fuzzy_io::write_file(tuner_.edited(), path.toStdString());
  if (!notes) {
    showProblems(QString::fromStdString(fuzzy::to_string(notes.error().front())));
    return;
  }
  showProblems(notes->empty() ? QString() : QString::fromStdString(notes->front()));
}

void SlotPage::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  onLive();
}

}  // namespace vireo::gstuning
