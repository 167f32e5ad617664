// The tuner's editing widgets on the real widgets, offscreen, with the shipped pan controller:
// the rule grid (cells and headers, an edit through its combo box, the heat, problem outlines),
// the rules text (round trip, errors by line, only valid lists handed on) and one variable's
// fields (a layout's numbers, switching to explicit terms, adding, removing, renaming).
#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFocusEvent>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTest>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzzy/rule_text.h"
#include "fuzzy_io/formats.h"
#include "tuning/rule_grid.h"
#include "tuning/rules_editor.h"
#include "tuning/term_fields.h"

namespace vireo::gstuning {
namespace {

using fuzzy::Shape;

fuzzy::Definition pan() {
  std::ifstream in(std::filesystem::path(VIREO_CONTROLLERS_DIR) / "pan.json");
  std::stringstream text;
  text << in.rdbuf();
  auto r = fuzzy_io::from_json(text.str());
  EXPECT_TRUE(r.ok());
  return r.ok() ? *r : fuzzy::Definition{};
}

const QStringList kSeven = {"NB", "NM", "NS", "ZE", "PS", "PM", "PB"};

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

  touched = 0;
  grid.setStrengths(s);  // the same heat: nothing touched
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

template <class W>
W* field(QWidget& parent, const char* name) {
  W* w = parent.findChild<W*>(QString::fromLatin1(name));
  EXPECT_NE(w, nullptr) << name;
  return w;
}

// Selects the field's text, types `text` and presses Return.
void type_into(QWidget* w, const QString& text) {
  QTest::keyClick(w, Qt::Key_A, Qt::ControlModifier);
  QTest::keyClicks(w, text);
  QTest::keyClick(w, Qt::Key_Return);
}

struct Fields {
  Fields() {
    QObject::connect(&fields, &TermFields::edited,
                     [this](const fuzzy::Variable& v) { edits.push_back(v); });
    QObject::connect(&fields, &TermFields::termSelected, [this](int i) { selected.push_back(i); });
    fields.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&fields));
  }
  TermFields fields;
  std::vector<fuzzy::Variable> edits;
  std::vector<int> selected;
};

TEST(TermFields, ALayoutsSectorFieldEditsThatSectorOnly) {
  const fuzzy::Variable v = pan().inputs[0];  // trapezoids, 7 over [-320, 320]
  Fields f;
  f.fields.setVariable(v, -1);
  auto* sector = field<QDoubleSpinBox>(f.fields, "sector");
  auto* min = field<QDoubleSpinBox>(f.fields, "min");
  ASSERT_TRUE(sector && min);
  EXPECT_EQ(field<QComboBox>(f.fields, "mode")->currentIndex(), 0);
  EXPECT_EQ(field<QComboBox>(f.fields, "layout_shape")->currentText(), "trapezoid");
  EXPECT_EQ(field<QSpinBox>(f.fields, "count")->value(), 7);
  EXPECT_EQ(field<QSpinBox>(f.fields, "sector_terms")->value(), 1);
  EXPECT_TRUE(field<QCheckBox>(f.fields, "has_zero_plateau")->isChecked());
  EXPECT_DOUBLE_EQ(field<QDoubleSpinBox>(f.fields, "zero_plateau")->value(), 0.01);
  EXPECT_DOUBLE_EQ(sector->value(), 0.3333);
  EXPECT_EQ(min->decimals(), 1);  // 4 significant digits of a 640-wide range
  EXPECT_DOUBLE_EQ(min->value(), -320.0);
  EXPECT_EQ(TermFields::decimalsFor(-40, 40), 2);
  EXPECT_EQ(TermFields::decimalsFor(0, 1), 3);

  // Leaving a field untouched keeps the exact value the spin box rounds (0.3333...).
  emit sector->editingFinished();
  EXPECT_TRUE(f.edits.empty());

  type_into(sector, "0.25");
  ASSERT_EQ(f.edits.size(), 1u);  // editingFinished and valueChanged: one edit
  fuzzy::Variable expected = v;
  expected.layout->sector = 0.25;
  EXPECT_EQ(f.edits[0], expected);
  EXPECT_EQ(f.fields.variable(), expected);

  type_into(min, "-300");
  ASSERT_EQ(f.edits.size(), 2u);
  expected.min = -300.0;
  EXPECT_EQ(f.edits[1], expected);
  EXPECT_TRUE(f.selected.empty());

  f.fields.setProblems({"inputs[0].layout.sector: needs a fraction", "second"});
  auto* problems = field<QLabel>(f.fields, "problems");
  EXPECT_TRUE(problems->isVisible());
  EXPECT_EQ(problems->text(), "inputs[0].layout.sector: needs a fraction\nsecond");
  f.fields.setProblems({});
  EXPECT_FALSE(problems->isVisible());
}

TEST(TermFields, SwitchingToExplicitTermsGivesTheLayoutsTermsAndBack) {
  const fuzzy::Variable v = pan().inputs[0];
  Fields f;
  f.fields.setVariable(v, -1);
  auto* mode = field<QComboBox>(f.fields, "mode");
  QTest::keyClick(mode, Qt::Key_Down);
  ASSERT_EQ(f.edits.size(), 1u);
  EXPECT_FALSE(f.edits[0].layout);
  EXPECT_EQ(f.edits[0].terms, fuzzy::terms_of(v));
  ASSERT_EQ(f.edits[0].terms.size(), 7u);
  EXPECT_EQ(f.selected, std::vector<int>{0});
  auto* term = field<QComboBox>(f.fields, "term");
  ASSERT_EQ(term->count(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(term->itemText(i), kSeven[i]);
  EXPECT_EQ(field<QLineEdit>(f.fields, "name")->text(), "NB");
  EXPECT_EQ(field<QComboBox>(f.fields, "term_shape")->currentText(), "trapezoid");
  const auto& nb = f.edits[0].terms[0].params;
  EXPECT_DOUBLE_EQ(nb[0], -320.0);
  EXPECT_DOUBLE_EQ(field<QDoubleSpinBox>(f.fields, "param0")->value(), -320.0);
  EXPECT_NEAR(nb[3], -213.3333, 1e-4);
  EXPECT_DOUBLE_EQ(field<QDoubleSpinBox>(f.fields, "param3")->value(), -213.3);  // 1 decimal
  EXPECT_TRUE(field<QDoubleSpinBox>(f.fields, "param3")->isVisible());

  // Back to a layout: the default one with the seven names, which are the defaults.
  QTest::keyClick(mode, Qt::Key_Up);
  ASSERT_EQ(f.edits.size(), 2u);
  ASSERT_TRUE(f.edits[1].layout);
  EXPECT_EQ(*f.edits[1].layout, fuzzy::Layout{});
  EXPECT_TRUE(f.edits[1].terms.empty());

  // Five renamed terms keep their names; four terms give the default seven.
  fuzzy::Variable five = f.edits[0];
  five.terms.resize(5);
  for (int i = 0; i < 5; ++i) five.terms[i].name = "T" + std::to_string(i);
  f.fields.setVariable(five, 0);
  QTest::keyClick(mode, Qt::Key_Up);
  ASSERT_EQ(f.edits.size(), 3u);
  EXPECT_EQ(f.edits[2].layout->count, 5);
  EXPECT_EQ(f.edits[2].layout->names, (std::vector<std::string>{"T0", "T1", "T2", "T3", "T4"}));
  five.terms.resize(4);
  f.fields.setVariable(five, 0);
  QTest::keyClick(mode, Qt::Key_Up);
  ASSERT_EQ(f.edits.size(), 4u);
  EXPECT_EQ(f.edits[3].layout->count, 7);
  EXPECT_TRUE(f.edits[3].layout->names.empty());
}

fuzzy::Variable three_triangles() {
  fuzzy::Variable v;
  v.name = "err_px";
  v.min = -100.0;
  v.max = 100.0;
  v.terms = {{"N", Shape::triangle, {-100, -100, 0}},
             {"Z", Shape::triangle, {-50, 0, 50}},
             {"P", Shape::triangle, {0, 100, 100}}};
  return v;
}

TEST(TermFields, RenamesAddsRemovesAndReshapesExplicitTerms) {
  fuzzy::Variable v = three_triangles();
  Fields f;
  f.fields.setVariable(v, 1);
  auto* name = field<QLineEdit>(f.fields, "name");
  auto* term = field<QComboBox>(f.fields, "term");
  auto* add = field<QPushButton>(f.fields, "add_term");
  auto* remove = field<QPushButton>(f.fields, "remove_term");
  EXPECT_EQ(name->text(), "Z");
  EXPECT_EQ(term->currentIndex(), 1);
  EXPECT_EQ(field<QComboBox>(f.fields, "mode")->currentIndex(), 1);
  EXPECT_FALSE(field<QDoubleSpinBox>(f.fields, "param3")->isVisible());  // a triangle has 3

  type_into(name, "ZE");
  ASSERT_EQ(f.edits.size(), 1u);
  v.terms[1].name = "ZE";
  EXPECT_EQ(f.edits[0], v);
  EXPECT_EQ(term->itemText(1), "ZE");
  type_into(name,
            "not");  // a keyword: the caller's validation reports it, the field does not block
  ASSERT_EQ(f.edits.size(), 2u);
  EXPECT_EQ(f.edits[1].terms[1].name, "not");
  type_into(name, "ZE");
  ASSERT_EQ(f.edits.size(), 3u);

  add->click();
  ASSERT_EQ(f.edits.size(), 4u);
  ASSERT_EQ(f.edits[3].terms.size(), 4u);
  EXPECT_EQ(f.edits[3].terms[2], (fuzzy::Term{"ZE2", Shape::triangle, {-50, 0, 50}}));
  EXPECT_EQ(f.edits[3].terms[3].name, "P");
  EXPECT_EQ(f.selected, std::vector<int>{2});
  EXPECT_EQ(name->text(), "ZE2");
  add->click();  // a copy of ZE2: numbered on from ZE
  ASSERT_EQ(f.edits.size(), 5u);
  EXPECT_EQ(f.edits[4].terms[3].name, "ZE3");
  EXPECT_EQ(f.selected, (std::vector<int>{2, 3}));

  remove->click();
  ASSERT_EQ(f.edits.size(), 6u);
  EXPECT_EQ(f.edits[5], f.edits[3]);
  EXPECT_EQ(f.selected, (std::vector<int>{2, 3, 3}));
  EXPECT_EQ(name->text(), "P");

  // The selected term's parameter and shape.
  QTest::keyClick(term, Qt::Key_Up);
  EXPECT_EQ(f.selected.back(), 2);
  QTest::keyClick(term, Qt::Key_Up);
  EXPECT_EQ(f.selected.back(), 1);
  type_into(field<QDoubleSpinBox>(f.fields, "param1"), "10");
  ASSERT_EQ(f.edits.size(), 7u);
  EXPECT_EQ(f.edits[6].terms[1].params, (std::vector<double>{-50, 10, 50}));
  EXPECT_EQ(f.edits[6].terms[2].params, (std::vector<double>{-50, 0, 50}));
  auto* shape = field<QComboBox>(f.fields, "term_shape");
  EXPECT_EQ(shape->count(), fuzzy::kShapeCount);
  QTest::keyClick(shape, Qt::Key_Down);  // triangle -> trapezoid, over the same support
  ASSERT_EQ(f.edits.size(), 8u);
  EXPECT_EQ(f.edits[7].terms[1], (fuzzy::Term{"ZE", Shape::trapezoid, {-40, -15, 35, 60}}));

  for (int n = 4; n > 0; --n) remove->click();
  EXPECT_TRUE(f.fields.variable().terms.empty());
  EXPECT_EQ(f.selected.back(), -1);
  EXPECT_FALSE(remove->isEnabled());
  add->click();  // from nothing: a triangle over the range
  EXPECT_EQ(f.fields.variable().terms,
            (std::vector<fuzzy::Term>{{"T1", Shape::triangle, {-100, 0, 100}}}));
  EXPECT_EQ(f.selected.back(), 0);
}

}  // namespace
}  // namespace vireo::gstuning
