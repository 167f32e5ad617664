// The tuner's rule widgets on the real widgets, offscreen, with the shipped pan controller: the
// rule grid (cells and headers, an edit through its combo box, the heat, problem outlines) and the
// rules text (round trip, errors by line, only valid lists handed on).
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QFocusEvent>
#include <QImage>
#include <QLabel>
#include <QPlainTextEdit>
#include <QTest>

#include <string>
#include <vector>

#include "fuzzy/rule_text.h"
#include "tuning/rule_grid.h"
#include "tuning/rules_editor.h"
#include "tuning_test_data.h"

namespace vireo::gstuning {
namespace {

TEST(RuleGrid, ShowsThePanTableWithItsTermsAsHeaders) {
  const fuzzy::Definition d = pan();
  ASSERT_TRUE(d.table);
  RuleGrid grid;
  grid.setDefinition(d);
  EXPECT_TRUE(grid.hasTable());
  ASSERT_EQ(grid.rowCount(), 7);
  ASSERT_EQ(grid.columnCount(), 7);
  for (int r = 0; r < 7; ++r) {
    EXPECT_EQ(grid.verticalHeaderItem(r)->text(), kSeven[r]);
    EXPECT_EQ(grid.horizontalHeaderItem(r)->text(), kSeven[r]);
    for (int c = 0; c < 7; ++c) {
      EXPECT_EQ(grid.item(r, c)->text().toStdString(), d.table->cells[r][c]) << r << ", " << c;
    }
  }
  EXPECT_EQ(grid.item(3, 3)->text(), "ZE");
  EXPECT_EQ(grid.item(0, 6)->text(), "ZE");
  EXPECT_EQ(grid.verticalHeaderItem(0)->toolTip(), "err_u_px is NB");
  EXPECT_EQ(grid.horizontalHeaderItem(6)->toolTip(), "derr_u_px_per_frame is PB");
  EXPECT_EQ(grid.toolTip(), "rows: err_u_px, columns: derr_u_px_per_frame, cells: pan_cnt");
  EXPECT_EQ(grid.item(1, 3)->toolTip(),
            "if err_u_px is NM and derr_u_px_per_frame is ZE then pan_cnt is NM");

  fuzzy::Definition no_table = d;
  no_table.table.reset();
  grid.setDefinition(no_table);
  EXPECT_FALSE(grid.hasTable());
  EXPECT_EQ(grid.rowCount(), 0);
  EXPECT_EQ(grid.columnCount(), 0);
}

// The open cell editor: closed ones are hidden until their deferred deletion.
QComboBox* open_editor(RuleGrid& grid) {
  for (auto* combo : grid.viewport()->findChildren<QComboBox*>()) {
    if (combo->isVisible()) return combo;
  }
  return nullptr;
}

TEST(RuleGrid, PickingATermInTheCellEditorEditsExactlyThatCell) {
  const fuzzy::Definition d = pan();
  RuleGrid grid;
  grid.resize(640, 420);
  grid.setDefinition(d);
  grid.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&grid));
  std::vector<fuzzy::Table> edits;
  QObject::connect(&grid, &RuleGrid::tableEdited,
                   [&](const fuzzy::Table& t) { edits.push_back(t); });

  // A double-click opens the output's terms with the cell's own selected.
  const QRect cell = grid.visualRect(grid.model()->index(2, 5));
  QTest::mouseClick(grid.viewport(), Qt::LeftButton, {}, cell.center());
  QTest::mouseDClick(grid.viewport(), Qt::LeftButton, {}, cell.center());
  auto* combo = open_editor(grid);
  ASSERT_NE(combo, nullptr);
  ASSERT_EQ(combo->count(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(combo->itemText(i), kSeven[i]);
  EXPECT_EQ(combo->currentText(), "PS");
  combo->setCurrentIndex(0);
  QTest::keyClick(combo, Qt::Key_Return);
  QApplication::processEvents();  // the delegate commits on Return through a queued call

  ASSERT_EQ(edits.size(), 1u);
  fuzzy::Table expected = *d.table;
  expected.cells[2][5] = "NB";
  EXPECT_EQ(edits[0], expected);
  EXPECT_EQ(grid.item(2, 5)->text(), "NB");
  EXPECT_EQ(grid.table(), expected);
  EXPECT_EQ(grid.item(2, 5)->toolTip(),
            "if err_u_px is NS and derr_u_px_per_frame is PM then pan_cnt is NB");

  // F2 opens it too; Escape leaves the cell and emits nothing.
  QApplication::processEvents();
  grid.setCurrentCell(0, 0);
  grid.setFocus();
  QTest::keyClick(grid.viewport(), Qt::Key_F2);
  combo = open_editor(grid);
  ASSERT_NE(combo, nullptr);
  EXPECT_EQ(combo->currentText(), "NB");
  combo->setCurrentIndex(6);
  QTest::keyClick(combo, Qt::Key_Escape);
  EXPECT_EQ(edits.size(), 1u);
  EXPECT_EQ(grid.item(0, 0)->text(), "NB");

  // Picking the term the cell already has is no edit.
  grid.edit(grid.model()->index(4, 4));
  combo = open_editor(grid);
  ASSERT_NE(combo, nullptr);
  EXPECT_EQ(combo->currentText(), "PM");
  QTest::keyClick(combo, Qt::Key_Return);
  QApplication::processEvents();
  EXPECT_EQ(edits.size(), 1u);
}

TEST(RuleGrid, StrengthsColourTheStrongestCellMostAndTouchOnlyChangedCells) {
  RuleGrid grid;
  grid.setDefinition(pan());
  int touched = 0;
  QObject::connect(grid.model(), &QAbstractItemModel::dataChanged, [&] { ++touched; });

  std::vector<double> s(60, 0.0);  // 11 extra entries: ignored
  s[3 * 7 + 3] = 1.0;
  s[3 * 7 + 4] = 0.5;
  s[1 * 7 + 3] = 0.01;  // under half a level: shown as nothing
  s[55] = 1.0;
  grid.setStrengths(s);
  EXPECT_EQ(grid.item(3, 3)->background().color(), QColor(255, 140, 0));
  EXPECT_EQ(grid.item(3, 4)->background().color(), QColor(255, 198, 128));
  EXPECT_LT(grid.item(3, 3)->background().color().blue(),
            grid.item(3, 4)->background().color().blue());
  EXPECT_FALSE(grid.item(1, 3)->data(Qt::BackgroundRole).isValid());
  EXPECT_FALSE(grid.item(6, 6)->data(Qt::BackgroundRole).isValid());
  int coloured = 0;
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) coloured += grid.item(r, c)->data(Qt::BackgroundRole).isValid();
  }
  EXPECT_EQ(coloured, 2);

  // The view is told of a change (and repaints) only where the shown level changed.
  touched = 0;
  grid.setStrengths(s);
  EXPECT_EQ(touched, 0);
  s[3 * 7 + 4] = 0.51;  // 16.3 of 32: the same level
  grid.setStrengths(s);
  EXPECT_EQ(touched, 0);
  s[3 * 7 + 4] = 0.75;
  grid.setStrengths(s);
  EXPECT_GT(touched, 0);
  EXPECT_EQ(grid.item(3, 4)->background().color(), RuleGrid::heatColor(24));
  EXPECT_EQ(grid.item(3, 3)->background().color(), QColor(255, 140, 0));

  grid.setStrengths({});
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) EXPECT_FALSE(grid.item(r, c)->data(Qt::BackgroundRole).isValid());
  }
}

TEST(RuleGrid, ProblemsOutlineTheirRowOrCellInRedWithTheMessage) {
  RuleGrid grid;
  grid.resize(640, 420);
  grid.setDefinition(pan());
  grid.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&grid));
  const std::string row_message = "6 cells, 'derr_u_px_per_frame' has 7 terms";
  const std::string cell_message = "'pan_cnt' has no term 'XX'";
  grid.setProblems({{fuzzy::ProblemCode::table_incomplete, "table.cells[3]", row_message},
                    {fuzzy::ProblemCode::table_unknown_term, "table.cells[1][2]", cell_message},
                    {fuzzy::ProblemCode::table_unknown_variable, "table.rows", "elsewhere"}});
  for (int c = 0; c < 7; ++c) {
    EXPECT_EQ(grid.item(3, c)->toolTip().toStdString(), row_message);
    EXPECT_NE(grid.item(2, c)->toolTip().toStdString(), row_message);
  }
  EXPECT_EQ(grid.item(1, 2)->toolTip().toStdString(), cell_message);
  EXPECT_EQ(grid.item(1, 3)->toolTip(),
            "if err_u_px is NM and derr_u_px_per_frame is ZE then pan_cnt is NM");

  auto left_edge = [&](int r, int c) {
    const QImage shot = grid.viewport()->grab().toImage();
    const QRect rect = grid.visualRect(grid.model()->index(r, c));
    return QColor(shot.pixel(rect.left() + 1, rect.center().y()));
  };
  const QColor red(220, 0, 0);
  EXPECT_EQ(left_edge(3, 0), red);
  EXPECT_EQ(left_edge(3, 6), red);
  EXPECT_EQ(left_edge(1, 2), red);
  EXPECT_NE(left_edge(1, 3), red);
  EXPECT_NE(left_edge(2, 0), red);

  grid.setProblems({});
  EXPECT_EQ(grid.item(3, 0)->toolTip(),
            "if err_u_px is ZE and derr_u_px_per_frame is NB then pan_cnt is NB");
  EXPECT_NE(left_edge(3, 0), red);
}

void focus_out(QWidget* w) {
  QFocusEvent out(QEvent::FocusOut, Qt::OtherFocusReason);
  QApplication::sendEvent(w, &out);
}

TEST(RulesEditor, RoundTripsReportsBadLinesAndEmitsOnlyValidRules) {
  const std::string first = "if err_u_px is NB then pan_cnt is NB";
  const std::string second =
      "if err_u_px is PB and derr_u_px_per_frame is not ZE then pan_cnt is PB with 0.5";
  const fuzzy::Rule r1 = *fuzzy::parse_rule(first);
  const fuzzy::Rule r2 = *fuzzy::parse_rule(second);
  RulesEditor editor;
  std::vector<std::vector<fuzzy::Rule>> emitted;
  QObject::connect(&editor, &RulesEditor::rulesEdited,
                   [&](const std::vector<fuzzy::Rule>& r) { emitted.push_back(r); });
  editor.setRules({r1, r2});
  QPlainTextEdit* text = editor.textEdit();
  EXPECT_EQ(text->toPlainText().toStdString(), first + "\n" + second + "\n");
  EXPECT_EQ(editor.errors(), "");
  EXPECT_EQ(editor.rules(), (std::vector<fuzzy::Rule>{r1, r2}));
  focus_out(text);
  EXPECT_TRUE(emitted.empty());

  const std::string bad = "if err_u_px is then pan_cnt is NB";
  text->setPlainText(QString::fromStdString(first + "\n" + bad + "\n\n" + second));
  focus_out(text);
  const auto problem = fuzzy::parse_rule(bad);
  ASSERT_FALSE(problem.ok());
  EXPECT_EQ(editor.errors().toStdString(), "line 2: " + problem.problems().front().message);
  EXPECT_TRUE(editor.errors().startsWith("line 2: column "));
  auto* label = editor.findChild<QLabel*>("rules_errors");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->isVisibleTo(&editor));
  EXPECT_EQ(label->text(), editor.errors());
  ASSERT_EQ(text->extraSelections().size(), 1);
  EXPECT_EQ(text->extraSelections()[0].cursor.blockNumber(), 1);
  EXPECT_TRUE(emitted.empty());

  // Fixed, with the second rule's weight changed: handed on whole, blank lines skipped.
  const std::string third = "if derr_u_px_per_frame is NS or err_u_px is NS then pan_cnt is NS";
  text->setPlainText(QString::fromStdString(first + "\n" + third + "\n\n" + second));
  focus_out(text);
  EXPECT_EQ(editor.errors(), "");
  EXPECT_FALSE(label->isVisibleTo(&editor));
  EXPECT_TRUE(text->extraSelections().isEmpty());
  ASSERT_EQ(emitted.size(), 1u);
  ASSERT_EQ(emitted[0].size(), 3u);
  EXPECT_EQ(emitted[0][0], r1);
  EXPECT_EQ(fuzzy::format_rule(emitted[0][1]), third);
  EXPECT_EQ(emitted[0][2], r2);

  // The same rules again (other spacing) are no edit; a bad third line names line 3.
  text->setPlainText(QString::fromStdString(first + "\n" + third + "\n" + second + "\n"));
  focus_out(text);
  EXPECT_EQ(emitted.size(), 1u);
  text->setPlainText(QString::fromStdString(first + "\n" + third + "\nif then"));
  focus_out(text);
  EXPECT_TRUE(editor.errors().startsWith("line 3: column 4: ")) << editor.errors().toStdString();
  EXPECT_EQ(emitted.size(), 1u);
}
}  // namespace
}  // namespace vireo::gstuning
