/// @file
/// A controller's rule table as a grid: one row per term of the row input, one column per term of
/// the column input, each cell the output term concluded there, picked from a combo box. Shows the
/// live firing strength of each cell as a heat and the validator's problems as red outlines. The
/// grid edits only the table it was given: the caller validates tableEdited() and may
/// setDefinition() again. GUI thread only.
#pragma once

#include <QColor>
#include <QTableWidget>

#include <vector>

#include "fuzzy/definition.h"
#include "fuzzy/problem.h"

namespace vireo::gstuning {

class RuleGrid : public QTableWidget {
  Q_OBJECT

 public:
  explicit RuleGrid(QWidget* parent = nullptr);
  ~RuleGrid() override;

  /// Shows d.table: rows = the row input's terms (fuzzy::terms_of), columns = the column input's,
  /// each cell its output term; headers are the term names, the variable names in their
  /// tooltips and the grid's. No table: an empty grid and hasTable() false. No signal. Clears
  /// strengths and problems.
  void setDefinition(const fuzzy::Definition& d);
  bool hasTable() const { return has_table_; }
  const fuzzy::Table& table() const { return table_; }

  /// Firing strengths in table order (row by row), 0..1, as TrackingState gives them: each cell's
  /// background is a heat (white 0 .. orange 1). Extra entries are ignored; empty clears. Cheap:
  /// only cells whose shown heat level (quantised to 1/32) changed are touched.
  void setStrengths(const std::vector<double>& strengths);

  /// The cells the validator names ("table.cells[3]": the whole row, "table.cells[3][4]": one
  /// cell) are outlined red with the message as tooltip; other fields are left to the caller.
  void setProblems(const fuzzy::Problems& problems);

  /// The shown heat level of a strength: 0 .. kHeatLevels.
  static int heatLevel(double strength);
  static QColor heatColor(int level);
  static constexpr int kHeatLevels = 32;

 signals:
  /// The operator picked another output term for a cell (double-click or F2 opens the editor).
  void tableEdited(const vireo::fuzzy::Table& table);

 private:
  class Delegate;

  void cellTextChanged(QTableWidgetItem* item);
  void clearProblems();
  QString cellToolTip(int row, int column) const;

  fuzzy::Table table_;
  bool has_table_ = false;
  std::vector<QString> row_terms_, column_terms_;
  QStringList output_terms_;
  std::vector<int> levels_;                ///< the shown heat level per cell, table order
  std::vector<QTableWidgetItem*> marked_;  ///< the cells outlined by setProblems()
};

}  // namespace vireo::gstuning
