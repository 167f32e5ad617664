/// @file
/// The exact numbers of one fuzzy variable, as fields: its range, whether its terms come from a
/// layout or are given one by one, the layout's numbers or the selected term's name, shape and
/// parameters, and adding and removing terms. The drag editor (gsfuzzyview::VariableView) is for
/// shaping by eye; this is for typing the value. Like it, the fields validate nothing: the caller
/// runs the shared validator on edited() and shows what it finds with setProblems(). GUI thread
/// only.
#pragma once

#include <QStringList>
#include <QWidget>

#include <array>

#include "fuzzy/definition.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QStackedWidget;

namespace vireo::gstuning {

class TermFields : public QWidget {
  Q_OBJECT

 public:
  explicit TermFields(QWidget* parent = nullptr);
  ~TermFields() override;

  /// Shows `v` (an OutputVariable as its Variable part) with explicit term `selected_term`
  /// selected (clamped to the terms; ignored for a layout). No signal.
  void setVariable(const fuzzy::Variable& v, int selected_term);
  const fuzzy::Variable& variable() const { return variable_; }
  int selectedTerm() const { return selected_; }

  /// Problems the validator found for this variable (the caller filters the fields), in red
  /// under the fields; empty hides them.
  void setProblems(const QStringList& problems);

  /// The spin boxes' decimals for a range: 4 significant digits of its width.
  static int decimalsFor(double min, double max);

 signals:
  /// A field was changed (editingFinished, a step, a pick or a button), with the whole variable.
  void edited(const vireo::fuzzy::Variable& v);
  /// The operator picked another explicit term, or Add / Remove term moved the selection (after
  /// their edited()).
  void termSelected(int index);

 private:
  QDoubleSpinBox* addDouble(QFormLayout* form, const QString& label, const char* name);
  QDoubleSpinBox* addFraction(const QString& label, const char* name);  ///< on the layout page
  QSpinBox* addInt(QFormLayout* form, const QString& label, const char* name);
  /// Commits the spin box's value into the field `field(copy)` points to (none: not shown)
  /// when it differs from it beyond the shown decimals, so an untouched field keeps its exact
  /// value.
  template <class Field>
  void watch(QDoubleSpinBox* spin, Field field);
  void refresh();
  void commit(fuzzy::Variable v);
  void switchMode(int index);
  void setTermShape(int index);  ///< of the selected term, keeping its place
  void pickTerm(int index);
  void addTerm();
  void removeTerm();
  void moveSelection(int index);

  fuzzy::Variable variable_;
  int selected_ = -1;
  bool updating_ = false;  ///< refresh() is setting the fields: their signals are no edits

  QDoubleSpinBox* min_;
  QDoubleSpinBox* max_;
  QComboBox* mode_;
  QStackedWidget* pages_;
  QFormLayout* layout_form_;
  QComboBox* layout_shape_;
  QSpinBox* count_;
  QDoubleSpinBox* sector_;
  QSpinBox* sector_terms_;
  QDoubleSpinBox* plateau_;
  QCheckBox* has_zero_plateau_;
  QDoubleSpinBox* zero_plateau_;
  QFormLayout* term_form_;
  QComboBox* term_;
  QLineEdit* name_;
  QComboBox* term_shape_;
  std::array<QDoubleSpinBox*, fuzzy::kMaxParams> params_{};
  QPushButton* add_;
  QPushButton* remove_;
  QLabel* problems_;
};

}  // namespace vireo::gstuning
