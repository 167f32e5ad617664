/// @file
/// One tab of the tuner: a slot's controller as the operator edits it. Header ("running v3 (sha
/// ...)" and the apply in flight); Apply / Revert / Undo / Redo, ±1/5/10 % steps on a chosen field,
/// Open and Save as (Vireo JSON, fuzzylite FLL, MATLAB FIS); the probation's window and limits;
/// the safety envelope; each variable drawn with its terms (drag) and its exact numbers; the rule
/// table as a grid, the IF-THEN rules as text; the control surface with its change against the
/// running version; the versions the agent holds, with rollback. Live (while shown): the inputs'
/// cursors, the output's, the rules' firing strengths and a trail over the surface.
///
/// Everything it shows comes from its SlotTuner; every edit goes through it (the shared validator,
/// the envelope, undo). GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <optional>
#include <vector>

#include "fuzzyview/surface.h"
#include "tuning/slot_tuner.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTabWidget;

namespace vireo::gsfuzzyview {
class SurfaceView;
class VariableView;
}  // namespace vireo::gsfuzzyview

namespace vireo::gstuning {

class RuleGrid;
class RulesEditor;
class TermFields;

class SlotPage : public QWidget {
  Q_OBJECT
 public:
  explicit SlotPage(SlotTuner& tuner, QWidget* parent = nullptr);

  SlotTuner& tuner() { return tuner_; }
  /// The probation the next Apply asks for, as the fields show it.
  ProbationOptions probationOptions() const;
  /// Apply asks for confirmation when the surface changes by more than this (output units).
  double confirmAbove() const;
  /// The change of the edited surface against the running one (nothing until both exist).
  const std::optional<gsfuzzyview::SurfaceChange>& change() const { return change_; }
  const gsfuzzyview::Surface& editedSurface() const { return edited_surface_; }

  // For tests and the screenshots: the real widgets.
  gsfuzzyview::VariableView* variableView(int index) const { return views_.at(index); }
  TermFields* termFields(int index) const { return fields_.at(index); }
  RuleGrid* ruleGrid() const { return grid_; }
  RulesEditor* rulesEditor() const { return rules_; }
  gsfuzzyview::SurfaceView* surfaceView() const { return surface_view_; }
  gsfuzzyview::SurfaceView* changeView() const { return change_view_; }
  QPushButton* applyButton() const { return apply_; }
  QListWidget* historyList() const { return history_; }
  QLabel* runningLabel() const { return running_label_; }
  QLabel* applyLabel() const { return apply_label_; }
  QLabel* problemsLabel() const { return problems_label_; }
  QTabWidget* tabs() const { return tabs_; }

 public slots:
  /// Apply, with the confirmation above confirmAbove(); `confirmed` skips the question.
  void applyEdits(bool confirmed = false);
  /// Roll back to the version selected in the history list.
  void rollbackSelected();

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  QWidget* buildToolbar();
  QWidget* buildProbation();
  QWidget* buildEnvelope();
  QWidget* buildHistory();
  void rebuildVariables();
  void onEdited();
  void onRunning();
  void onApplyState();
  void onLive();
  /// An edit from one of the widgets; a refusal is shown and the widgets return to the model.
  void propose(const fuzzy::Definition& d, bool merge);
  void recomputeSurfaces();
  void showProblems(const QString& refusal = {});
  void openFile();
  void saveFile();
  void nudge(double sign);

  SlotTuner& tuner_;
  QLabel* running_label_ = nullptr;
  QLabel* apply_label_ = nullptr;
  QLabel* problems_label_ = nullptr;
  QPushButton* apply_ = nullptr;
  QPushButton* revert_ = nullptr;
  QPushButton* undo_ = nullptr;
  QPushButton* redo_ = nullptr;
  QComboBox* step_field_ = nullptr;
  QComboBox* step_size_ = nullptr;
  QDoubleSpinBox* window_s_ = nullptr;
  QDoubleSpinBox* max_rms_px_ = nullptr;
  QDoubleSpinBox* max_peak_px_ = nullptr;
  QCheckBox* on_target_lost_ = nullptr;
  QCheckBox* on_link_lost_ = nullptr;
  QDoubleSpinBox* confirm_above_ = nullptr;
  QComboBox* bound_field_ = nullptr;
  QDoubleSpinBox* bound_lo_ = nullptr;
  QDoubleSpinBox* bound_hi_ = nullptr;
  QLabel* bounds_label_ = nullptr;
  QWidget* variables_ = nullptr;
  std::vector<gsfuzzyview::VariableView*> views_;  ///< inputs, then outputs
  std::vector<TermFields*> fields_;
  QTabWidget* tabs_ = nullptr;
  RuleGrid* grid_ = nullptr;
  RulesEditor* rules_ = nullptr;
  gsfuzzyview::SurfaceView* surface_view_ = nullptr;
  gsfuzzyview::SurfaceView* change_view_ = nullptr;
  QLabel* change_label_ = nullptr;
  QListWidget* history_ = nullptr;
  std::size_t shown_inputs_ = 0, shown_outputs_ = 0;
  bool dragging_ = false;
  gsfuzzyview::Surface edited_surface_, running_surface_;
  std::optional<gsfuzzyview::SurfaceChange> change_;
  QString refusal_;
};

}  // namespace vireo::gstuning
