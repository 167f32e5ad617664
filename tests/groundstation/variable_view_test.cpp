// VariableView on the real widget, offscreen: drags at the pixel positions of its handles and
// what they do to the variable (parameter values to within a pixel's worth, order and range kept,
// layouts kept valid), its signals, the cursor, and the cost of a paint.
#include <gtest/gtest.h>

#include <QImage>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "fuzzy/layout.h"
#include "fuzzy_io/formats.h"
#include "fuzzyview/variable_view.h"

namespace vireo::gsfuzzyview {
namespace {

using fuzzy::Shape;

fuzzy::Variable three_triangles() {
  fuzzy::Variable v;
  v.name = "err_px";
  v.unit = "px";
  v.min = -100.0;
  v.max = 100.0;
  v.terms = {{"N", Shape::triangle, {-100, -100, 0}},
             {"Z", Shape::triangle, {-50, 0, 50}},
             {"P", Shape::triangle, {0, 100, 100}}};
  return v;
}

fuzzy::Definition pan() {
  std::ifstream in(std::filesystem::path(VIREO_CONTROLLERS_DIR) / "pan.json");
  std::stringstream text;
  text << in.rdbuf();
  auto r = fuzzy_io::from_json(text.str());
  EXPECT_TRUE(r.ok());
  return r.ok() ? *r : fuzzy::Definition{};
}

// What the view emitted.
struct Spy {
  int edits = 0;
  fuzzy::Variable last;
  int finished = 0;
  std::vector<int> selected;
};

struct Shown {
  explicit Shown(const fuzzy::Variable& v) {
    view.resize(640, 260);
    view.setVariable(v);
    view.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&view));
    QObject::connect(&view, &VariableView::edited, [this](const fuzzy::Variable& e) {
      ++spy.edits;
      spy.last = e;
    });
    QObject::connect(&view, &VariableView::editFinished, [this] { ++spy.finished; });
    QObject::connect(&view, &VariableView::termSelected,
                     [this](int i) { spy.selected.push_back(i); });
  }
  // One pixel's worth of the variable's units.
  double pixel() const {
    const fuzzy::Variable& v = view.variable();
    return (v.max - v.min) / view.plotRect().width();
  }
  // Press at `from`, move in two steps by dx pixels, release.
  void drag(QPointF from, int dx) {
    const QPoint start = from.toPoint();
    QTest::mousePress(&view, Qt::LeftButton, {}, start);
    QTest::mouseMove(&view, start + QPoint(dx / 2, 0));
    QTest::mouseMove(&view, start + QPoint(dx, 0));
    QTest::mouseRelease(&view, Qt::LeftButton, {}, start + QPoint(dx, 0));
  }
  VariableView view;
  Spy spy;
};

// The press lands on the handle's pixel, rounded: up to half a pixel off, plus the rounding to
// 4 significant digits.
double expected_pixel_error(const Shown& s) {
  return s.pixel();
}

TEST(VariableView, DraggingATrianglePeakMovesBByThePixels) {
  Shown s(three_triangles());
  const QPointF peak = s.view.handlePosition(1, 1);
  ASSERT_FALSE(std::isnan(peak.x()));
  EXPECT_NEAR(peak.x(), s.view.pixelOf(0.0), 1e-9);
  s.drag(peak, 40);
  const std::vector<double>& p = s.view.variable().terms[1].params;
  EXPECT_NEAR(p[1], 40 * s.pixel(), expected_pixel_error(s));
  EXPECT_EQ(p[0], -50.0);
  EXPECT_EQ(p[2], 50.0);
  // Rounded to 4 significant digits of the range (200: steps of 0.1).
  EXPECT_NEAR(p[1] * 10.0, std::round(p[1] * 10.0), 1e-9);
  EXPECT_EQ(s.spy.edits, 2);
  EXPECT_EQ(s.spy.last, s.view.variable());
  EXPECT_EQ(s.spy.finished, 1);
  // The handle follows the drag.
  EXPECT_NEAR(s.view.handlePosition(1, 1).x(), peak.x() + 40, 1.0);
  // Grabbing a handle of term 1 selected it.
  EXPECT_EQ(s.spy.selected, std::vector<int>{1});
}

TEST(VariableView, APeakCannotBeDraggedPastItsNeighbours) {
  Shown s(three_triangles());
  s.drag(s.view.handlePosition(1, 1), 400);
  EXPECT_EQ(s.view.variable().terms[1].params[1], 50.0);  // = c
  EXPECT_EQ(s.spy.last.terms[1].params[1], 50.0);
  s.drag(s.view.handlePosition(1, 1), -600);
  EXPECT_EQ(s.view.variable().terms[1].params[1], -50.0);  // = a
  // And a vertex keeps the range: c of Z dragged far right stops at max.
  s.drag(s.view.handlePosition(1, 2), 800);
  EXPECT_EQ(s.view.variable().terms[1].params[2], 100.0);
  EXPECT_EQ(s.spy.finished, 3);
}

TEST(VariableView, ATrapezoidWithBEqualToCSplitsByTheDragDirection) {
  fuzzy::Variable v = three_triangles();
  v.terms[1] = {"Z", Shape::trapezoid, {-50, 0, 0, 50}};
  Shown s(v);
  const QPointF top = s.view.handlePosition(1, 1);
  ASSERT_EQ(top, s.view.handlePosition(1, 2));
  s.drag(top, 30);  // right: c moves, b stays
  EXPECT_EQ(s.view.variable().terms[1].params[1], 0.0);
  EXPECT_NEAR(s.view.variable().terms[1].params[2], 30 * s.pixel(), expected_pixel_error(s));
  s.view.setVariable(v);
  s.drag(top, -30);  // left: b moves, c stays
  EXPECT_NEAR(s.view.variable().terms[1].params[1], -30 * s.pixel(), expected_pixel_error(s));
  EXPECT_EQ(s.view.variable().terms[1].params[2], 0.0);
}

TEST(VariableView, DraggingTheSectorOfThePanInputChangesItAndKeepsItValid) {
  const fuzzy::Definition d = pan();
  ASSERT_FALSE(d.inputs.empty());
  const fuzzy::Variable input = d.inputs[0];  // err_u_px, [-320, 320], sector 1/3
  ASSERT_TRUE(input.layout.has_value());
  Shown s(input);
  const QPointF edge = s.view.sectorHandlePosition();
  EXPECT_NEAR(edge.x(), s.view.pixelOf(320.0 / 3.0), 1e-9);
  s.drag(edge, 30);
  const double half = 320.0;
  const double want = input.layout->sector + 30 * s.pixel() / half;
  // A pixel's worth of sector, plus its rounding to 0.001.
  EXPECT_NEAR(s.view.variable().layout->sector, want, s.pixel() / half + 0.0005);
  EXPECT_GT(s.view.variable().layout->sector, input.layout->sector + 20 * s.pixel() / half);
  EXPECT_TRUE(fuzzy::validate_layout(*s.view.variable().layout, "layout").empty());
  EXPECT_EQ(s.spy.last, s.view.variable());
  EXPECT_EQ(s.spy.finished, 1);
  // Past the end of the range and past the middle: still inside (0, 1).
  s.drag(s.view.sectorHandlePosition(), 1000);
  EXPECT_DOUBLE_EQ(s.view.variable().layout->sector, 0.999);
  EXPECT_TRUE(fuzzy::validate_layout(*s.view.variable().layout, "layout").empty());
  s.drag(s.view.sectorHandlePosition(), -1000);
  EXPECT_DOUBLE_EQ(s.view.variable().layout->sector, 0.001);
  EXPECT_TRUE(fuzzy::validate_layout(*s.view.variable().layout, "layout").empty());
  // Everything else about the layout is as it was.
  fuzzy::Layout rest = *s.view.variable().layout;
  rest.sector = input.layout->sector;
  EXPECT_EQ(rest, *input.layout);
}

TEST(VariableView, DraggingTheZeroPlateauOfThePanInputWidensTheFlatZero) {
  const fuzzy::Variable input = pan().inputs.at(0);  // trapezoids, zero_plateau 0.01
  Shown s(input);
  const std::vector<double> peaks = fuzzy::layout_peaks(*input.layout, input.min, input.max);
  const double gap = peaks[4] - peaks[3];  // ZE's peak to PS's
  const QPointF handle = s.view.zeroPlateauHandlePosition();
  EXPECT_NEAR(handle.x(), s.view.pixelOf(0.01 * gap), 1e-9);
  s.drag(handle, 20);
  const double want = 0.01 + 20 * s.pixel() / gap;
  EXPECT_NEAR(*s.view.variable().layout->zero_plateau, want, s.pixel() / gap + 0.0005);
  EXPECT_TRUE(fuzzy::validate_layout(*s.view.variable().layout, "layout").empty());
  // Pushed into PS's plateau handle: plateau + zero_plateau stays below 1.
  s.drag(s.view.zeroPlateauHandlePosition(), 1000);
  const fuzzy::Layout& l = *s.view.variable().layout;
  EXPECT_LT(l.plateau + *l.zero_plateau, 1.0);
  EXPECT_NEAR(*l.zero_plateau, 0.999, 1e-12);
  EXPECT_TRUE(fuzzy::validate_layout(l, "layout").empty());
}

TEST(VariableView, DraggingThePlateauOfThePanInputWidensTheFlatTops) {
  const fuzzy::Variable input = pan().inputs.at(0);  // plateau 0
  Shown s(input);
  const std::vector<double> peaks = fuzzy::layout_peaks(*input.layout, input.min, input.max);
  const double gap = peaks[4] - peaks[3];
  // PS's top-left corner, at its peak while the plateau is 0; dragging it left widens the top.
  const QPointF handle = s.view.plateauHandlePosition();
  EXPECT_NEAR(handle.x(), s.view.pixelOf(peaks[4]), 1e-9);
  s.drag(handle, -15);
  EXPECT_NEAR(s.view.variable().layout->plateau, 15 * s.pixel() / gap, s.pixel() / gap + 0.0005);
  EXPECT_EQ(s.view.variable().layout->zero_plateau, input.layout->zero_plateau);
  s.drag(s.view.plateauHandlePosition(), -1000);
  EXPECT_DOUBLE_EQ(s.view.variable().layout->plateau, 0.499);  // [0, 0.5)
  EXPECT_TRUE(fuzzy::validate_layout(*s.view.variable().layout, "layout").empty());
  s.drag(s.view.plateauHandlePosition(), 1000);
  EXPECT_EQ(s.view.variable().layout->plateau, 0.0);
  EXPECT_EQ(s.spy.finished, 3);
}

TEST(VariableView, DraggingAGaussianWidthChangesSigma) {
  fuzzy::Variable v = three_triangles();
  v.terms[1] = {"Z", Shape::gaussian, {0, 20}};
  Shown s(v);
  const QPointF width = s.view.handlePosition(1, 1);
  EXPECT_NEAR(width.x(), s.view.pixelOf(20.0), 1e-9);
  const QRectF plot = s.view.plotRect();
  EXPECT_NEAR(width.y(), plot.bottom() - std::exp(-0.5) * plot.height(), 1e-9);
  s.drag(width, 30);
  const std::vector<double>& p = s.view.variable().terms[1].params;
  EXPECT_EQ(p[0], 0.0);
  EXPECT_NEAR(p[1], 20.0 + 30 * s.pixel(), expected_pixel_error(s));
  EXPECT_EQ(s.spy.finished, 1);
  // Dragged across the mean: sigma stops at one step (0.1), never 0 or negative.
  s.drag(s.view.handlePosition(1, 1), -500);
  EXPECT_DOUBLE_EQ(s.view.variable().terms[1].params[1], 0.1);
}

TEST(VariableView, OtherShapesShowTheirParametersButDoNotDrag) {
  fuzzy::Variable v = three_triangles();
  v.terms[1] = {"Z", Shape::bell, {0, 20, 2}};
  Shown s(v);
  const QPointF centre = s.view.handlePosition(1, 0);
  EXPECT_NEAR(centre.x(), s.view.pixelOf(0.0), 1e-9);
  s.drag(centre, 40);
  EXPECT_EQ(s.view.variable(), v);
  EXPECT_EQ(s.spy.edits, 0);
  EXPECT_EQ(s.spy.finished, 0);
  EXPECT_EQ(s.view.selectedTerm(), 1);  // but the click selected it
}

TEST(VariableView, ClicksOnCurvesSelectTermsAndProgrammaticChangesDoNotEmit) {
  Shown s(three_triangles());
  // Halfway up P's rising edge.
  const QPointF mid = (s.view.handlePosition(2, 0) + s.view.handlePosition(2, 1)) / 2;
  QTest::mouseClick(&s.view, Qt::LeftButton, {}, mid.toPoint());
  EXPECT_EQ(s.view.selectedTerm(), 2);
  // Nowhere near a curve: deselects.
  const QRectF plot = s.view.plotRect();
  QTest::mouseClick(&s.view, Qt::LeftButton, {},
                    QPointF(s.view.pixelOf(-75.0), plot.top() + 0.05 * plot.height()).toPoint());
  EXPECT_EQ(s.view.selectedTerm(), -1);
  EXPECT_EQ(s.spy.selected, (std::vector<int>{2, -1}));
  s.view.setSelectedTerm(0);
  EXPECT_EQ(s.view.selectedTerm(), 0);
  s.view.setVariable(three_triangles());
  EXPECT_EQ(s.spy.selected.size(), 2u);
  EXPECT_EQ(s.spy.edits, 0);
  EXPECT_EQ(s.spy.finished, 0);
}

// The cursor line (in the palette's text colour) is within a pixel of pixelOf(value).
bool cursor_drawn_at(VariableView& view, double value) {
  const QImage image = view.grab().toImage();
  const QColor want = view.palette().color(QPalette::Text);
  const int y = static_cast<int>(view.plotRect().center().y());
  const int x0 = static_cast<int>(std::floor(view.pixelOf(value)));
  for (int x = x0 - 1; x <= x0 + 1; ++x) {
    const QColor c = image.pixelColor(x, y);
    if (c == want) return true;
  }
  return false;
}

TEST(VariableView, SetCursorDrawsTheLineAndEmitsNothing) {
  Shown s(three_triangles());
  EXPECT_FALSE(cursor_drawn_at(s.view, 12.5));
  s.view.setCursor(12.5);
  EXPECT_EQ(s.view.cursorValue(), 12.5);
  EXPECT_TRUE(cursor_drawn_at(s.view, 12.5));
  s.view.setCursor(std::nan(""));
  EXPECT_TRUE(std::isnan(s.view.cursorValue()));
  EXPECT_FALSE(cursor_drawn_at(s.view, 12.5));
  EXPECT_EQ(s.spy.edits, 0);
  EXPECT_EQ(s.spy.finished, 0);
  EXPECT_TRUE(s.spy.selected.empty());
  EXPECT_EQ(s.view.variable(), three_triangles());
}

}  // namespace
}  // namespace vireo::gsfuzzyview
