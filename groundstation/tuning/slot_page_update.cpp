// SlotPage: what changes when the model does (the edited definition, what runs, the apply in
// flight, the live operating point). The page's construction is in slot_page.cpp.
#include <QComboBox>
#include <QGroupBox>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <cmath>
#include <limits>

#include "fuzzy/controller.h"
#include "fuzzyview/surface_view.h"
#include "fuzzyview/variable_view.h"
#include "tuning/rule_grid.h"
#include "tuning/rules_editor.h"
#include "tuning/slot_page.h"
#include "tuning/term_fields.h"

namespace vireo::gstuning {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

QString axis_label(const fuzzy::Variable& v) {
  return QString::fromStdString(v.name) +
         (v.unit.empty() ? QString() : " (" + QString::fromStdString(v.unit) + ")");
}

QStringList problems_at(const fuzzy::Problems& problems, const std::string& prefix) {
  QStringList out;
  for (const fuzzy::Problem& p : problems) {
    if (p.field.rfind(prefix, 0) == 0) out << QString::fromStdString(fuzzy::to_string(p));
  }
  return out;
}

// The variable `index` of `d` counting inputs then outputs, and its field prefix.
const fuzzy::Variable& variable_at(const fuzzy::Definition& d, std::size_t index,
                                   std::string* prefix) {
  if (index < d.inputs.size()) {
    *prefix = "inputs[" + std::to_string(index) + "]";
    return d.inputs[index];
  }
  const std::size_t j = index - d.inputs.size();
  *prefix = "outputs[" + std::to_string(j) + "]";
  return d.outputs[j];
}

void replace_variable(fuzzy::Definition& d, std::size_t index, const fuzzy::Variable& v) {
  if (index < d.inputs.size()) {
    d.inputs[index] = v;
  } else {
    static_cast<fuzzy::Variable&>(d.outputs[index - d.inputs.size()]) = v;
  }
}

}  // namespace

void SlotPage::rebuildVariables() {
  const fuzzy::Definition& d = tuner_.edited();
  auto* layout = static_cast<QVBoxLayout*>(variables_->layout());
  while (QLayoutItem* item = layout->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  views_.clear();
  fields_.clear();
  shown_inputs_ = d.inputs.size();
  shown_outputs_ = d.outputs.size();
  for (std::size_t k = 0; k < shown_inputs_ + shown_outputs_; ++k) {
    std::string prefix;
    const fuzzy::Variable& v = variable_at(d, k, &prefix);
    auto* box = new QGroupBox((k < shown_inputs_ ? tr("input ") : tr("output ")) + axis_label(v),
                              variables_);
    auto* box_layout = new QVBoxLayout(box);
    auto* view = new gsfuzzyview::VariableView(box);
    view->setMinimumHeight(150);
    auto* fields = new TermFields(box);
    box_layout->addWidget(view);
    box_layout->addWidget(fields);
    layout->addWidget(box);
    views_.push_back(view);
    fields_.push_back(fields);
    connect(view, &gsfuzzyview::VariableView::edited, this, [this, k](const fuzzy::Variable& v) {
      fuzzy::Definition next = tuner_.edited();
      replace_variable(next, k, v);
      propose(next, dragging_);
      dragging_ = true;  // the next moves of this drag merge into one undo step
    });
    connect(view, &gsfuzzyview::VariableView::editFinished, this, [this] { dragging_ = false; });
    connect(fields, &TermFields::edited, this, [this, k](const fuzzy::Variable& v) {
      fuzzy::Definition next = tuner_.edited();
      replace_variable(next, k, v);
      propose(next, false);
    });
    connect(view, &gsfuzzyview::VariableView::termSelected, fields,
            [this, k](int term) { fields_[k]->setVariable(views_[k]->variable(), term); });
    connect(fields, &TermFields::termSelected, view,
            [this, k](int term) { views_[k]->setSelectedTerm(term); });
  }
  layout->addStretch(1);
}

void SlotPage::onEdited() {
  const fuzzy::Definition& d = tuner_.edited();
  if (d.inputs.size() != shown_inputs_ || d.outputs.size() != shown_outputs_) rebuildVariables();
  for (std::size_t k = 0; k < views_.size(); ++k) {
    std::string prefix;
    const fuzzy::Variable& v = variable_at(d, k, &prefix);
    if (!(views_[k]->variable() == v)) views_[k]->setVariable(v);
    fields_[k]->setVariable(v, views_[k]->selectedTerm());
    fields_[k]->setProblems(problems_at(tuner_.problems(), prefix + "."));
  }
  grid_->setDefinition(d);
  grid_->setProblems(tuner_.problems());
  if (!rules_->textEdit()->hasFocus()) rules_->setRules(d.rules);  // not under the typing
  {
    const QSignalBlocker block(step_field_);
    const QSignalBlocker block_bounds(bound_field_);
    const QString step = step_field_->currentText();
    const QString bound = bound_field_->currentText();
    step_field_->clear();
    bound_field_->clear();
    for (const auto& [field, value] : numeric_fields(d)) {
      step_field_->addItem(QString::fromStdString(field));
      bound_field_->addItem(QString::fromStdString(field));
    }
    // Default step field: the output's sector, the usual small change (paper §5.3.1).
    const int at = step.isEmpty()
                       ? step_field_->findText(QStringLiteral("outputs[0].layout.sector"))
                       : step_field_->findText(step);
    step_field_->setCurrentIndex(std::max(0, at));
    bound_field_->setCurrentIndex(std::max(0, bound_field_->findText(bound)));
  }
  undo_->setEnabled(tuner_.canUndo());
  redo_->setEnabled(tuner_.canRedo());
  revert_->setEnabled(tuner_.runningDefinition().has_value() && tuner_.differsFromRunning());
  recomputeSurfaces();
  showProblems(refusal_);
  onApplyState();
}

void SlotPage::recomputeSurfaces() {
  const fuzzy::Definition& d = tuner_.edited();
  change_.reset();
  if (d.inputs.size() < 2 || d.outputs.empty()) return;
  const QString x = axis_label(d.inputs[0]), y = axis_label(d.inputs[1]);
  const QString z = axis_label(d.outputs[0]);
  if (tuner_.problems().empty()) {
    if (auto c = fuzzy::Controller::compile(d)) {
      // The shared engine, the same code the agent runs (never a copy of it).
      edited_surface_ = gsfuzzyview::compute_surface(*c, 100);
      surface_view_->setSurface(edited_surface_, x, y, z);
    }
  }
  if (tuner_.runningDefinition()) {
    if (running_surface_.n == 0) {  // reset when what runs changes
      if (auto r = fuzzy::Controller::compile(*tuner_.runningDefinition())) {
        running_surface_ = gsfuzzyview::compute_surface(*r, 100);
      }
    }
  }
  change_ = gsfuzzyview::difference(edited_surface_, running_surface_);
  if (change_) {
    change_view_->setSurface(change_->diff, x, y, tr("change of ") + z);
    change_view_->setMarker(change_->at_x, change_->at_y);
    change_label_->setText(
        change_->max_abs_change > 0
            ? tr("Change against the running v%1: largest |change| %2 at (%3, %4)")
                  .arg(tuner_.runningVersion())
                  .arg(change_->max_abs_change, 0, 'g', 4)
                  .arg(change_->at_x, 0, 'g', 4)
                  .arg(change_->at_y, 0, 'g', 4)
            : tr("No change against the running v%1").arg(tuner_.runningVersion()));
  } else {
    change_label_->setText(tr("Change against the running version: not known yet"));
  }
}

void SlotPage::onRunning() {
  running_label_->setText(tuner_.slot() + ": " + tuner_.runningText());
  history_->clear();
  for (std::uint64_t v : tuner_.heldVersions()) {
    auto* item = new QListWidgetItem(
        v == tuner_.runningVersion() ? tr("v%1 (running)").arg(v) : tr("v%1").arg(v), history_);
    item->setData(Qt::UserRole, static_cast<qulonglong>(v));
  }
  running_surface_ = {};
  recomputeSurfaces();
  onApplyState();
}

void SlotPage::onApplyState() {
  apply_label_->setText(tuner_.applyText());
  const auto state = tuner_.applyState().state;
  apply_->setEnabled(tuner_.problems().empty() && tuner_.runningVersion() != 0 &&
                     tuner_.differsFromRunning() && state != SlotTuner::Apply::sending);
  const bool bad = state == SlotTuner::Apply::rolled_back || state == SlotTuner::Apply::rejected ||
                   state == SlotTuner::Apply::timed_out;
  apply_label_->setStyleSheet(bad ? QStringLiteral("color: #b00020") : QString());
}

void SlotPage::onLive() {
  if (!isVisible() || views_.empty()) return;
  const LiveSample& s = tuner_.live();
  for (std::size_t k = 0; k < views_.size(); ++k) {
    const double value = !s.valid ? kNaN : k == 0 ? s.x : k == 1 ? s.y : s.output;
    views_[k]->setCursor(value);
  }
  grid_->setStrengths(s.valid ? s.rule_strengths : std::vector<double>{});
  if (s.valid) surface_view_->addOperatingPoint(s.x, s.y, s.stamp_ns);
}

void SlotPage::showProblems(const QString& refusal) {
  refusal_ = refusal;
  QStringList lines;
  if (!refusal.isEmpty()) lines << refusal;
  for (const fuzzy::Problem& p : tuner_.problems()) {
    lines << QString::fromStdString(fuzzy::to_string(p));
  }
  problems_label_->setText(lines.join('\n'));
}

}  // namespace vireo::gstuning
