// The tuner's TermFields on the real widget, offscreen, with the shipped pan controller: a
// layout's numbers, switching to explicit terms and back, adding, removing, renaming and
// reshaping terms, and what each emits.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTest>

#include <string>
#include <vector>

#include "tuning/term_fields.h"
#include "tuning_test_data.h"

namespace vireo::gstuning {
namespace {

using fuzzy::Shape;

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
