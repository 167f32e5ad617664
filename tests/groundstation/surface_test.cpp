// The output surface (fuzzyview/surface.h) against direct evaluation by the shared engine, and
// its heat map (fuzzyview/surface_view.h) rendered offscreen.
#include <gtest/gtest.h>

#include <QColor>
#include <QImage>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy_io/formats.h"
#include "fuzzyview/surface.h"
#include "fuzzyview/surface_view.h"

namespace {

using namespace vireo;
using gsfuzzyview::Surface;

fuzzy::Definition pan_definition() {
  auto file = fuzzy_io::read_file(std::string(VIREO_CONTROLLERS_DIR) + "/pan.json");
  EXPECT_TRUE(file.ok());
  return file->definition;
}

fuzzy::Controller compiled(fuzzy::Definition d) {
  auto c = fuzzy::Controller::compile(std::move(d));
  EXPECT_TRUE(c.ok());
  return std::move(*c);
}

double direct(const fuzzy::Controller& c, double x, double y, std::size_t xi = 0,
              std::size_t yi = 1) {
  std::vector<double> in(c.input_count()), out(c.output_count());
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.5 * (c.input(i).min + c.input(i).max);
  in[xi] = x;
  in[yi] = y;
  c.evaluate(in, out);
  return out[0];
}

TEST(Surface, SamplesEqualDirectEvaluationBitwise) {
  const auto pan = compiled(pan_definition());
  for (auto [xi, yi] : {std::pair<std::size_t, std::size_t>{0, 1}, {1, 0}}) {
    const Surface s = gsfuzzyview::compute_surface(pan, 100, xi, yi);
    ASSERT_EQ(s.n, 100);
    ASSERT_EQ(s.z.size(), 10000u);
    EXPECT_EQ(s.x_min, pan.input(xi).min);
    EXPECT_EQ(s.y_max, pan.input(yi).max);
    EXPECT_EQ(s.x_at(0), s.x_min);
    EXPECT_EQ(s.x_at(99), s.x_max);
    EXPECT_NEAR(s.y_at(33), s.y_min + 33 * (s.y_max - s.y_min) / 99, 1e-12);
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < s.n; ++k) {
      for (int i = 0; i < s.n; ++i) {
        const double want = direct(pan, s.x_at(i), s.y_at(k), xi, yi);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(s.at(i, k)), std::bit_cast<std::uint64_t>(want))
            << "i " << i << " k " << k;
        lo = std::min(lo, want);
        hi = std::max(hi, want);
      }
    }
    EXPECT_EQ(s.z_min, lo);
    EXPECT_EQ(s.z_max, hi);
    EXPECT_LT(s.z_min, -30);  // the table's NB corner, defuzzified by centroid
    EXPECT_GT(s.z_max, 30);
  }
}

TEST(Surface, PanIsAntisymmetric) {
  const Surface s = gsfuzzyview::compute_surface(compiled(pan_definition()), 101);
  ASSERT_EQ(s.n, 101);
  for (int k = 0; k < s.n; ++k) {
    for (int i = 0; i < s.n; ++i) {
      ASSERT_EQ(s.x_at(s.n - 1 - i), -s.x_at(i));
      ASSERT_NEAR(s.at(s.n - 1 - i, s.n - 1 - k), -s.at(i, k), 1e-9) << i << " " << k;
    }
  }
  EXPECT_NEAR(s.at(50, 50), 0.0, 1e-9);  // the middle sample is (0, 0)
  EXPECT_NEAR(s.z_max, -s.z_min, 1e-9);
}

TEST(Surface, DifferenceFindsTheLargestChange) {
  const auto running = compiled(pan_definition());
  auto edited_definition = pan_definition();
  edited_definition.outputs[0].layout->sector = 0.6;  // coarser small moves
  edited_definition.version = 2;
  const auto edited = compiled(edited_definition);

  const int n = 60;
  const Surface a = gsfuzzyview::compute_surface(edited, n),
                b = gsfuzzyview::compute_surface(running, n);
  const auto change = gsfuzzyview::difference(a, b);
  ASSERT_TRUE(change.has_value());
  double best = 0, best_x = NAN, best_y = NAN;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      const double x = a.x_at(i), y = a.y_at(k);
      const double d = direct(edited, x, y) - direct(running, x, y);
      EXPECT_EQ(change->diff.at(i, k), d);
      if (std::abs(d) > best) {
        best = std::abs(d);
        best_x = x;
        best_y = y;
      }
    }
  }
  EXPECT_GT(best, 1.0);  // the edit matters
  EXPECT_EQ(change->max_abs_change, best);
  EXPECT_EQ(change->at_x, best_x);
  EXPECT_EQ(change->at_y, best_y);
  EXPECT_EQ(std::max(std::abs(change->diff.z_min), std::abs(change->diff.z_max)), best);

  const auto none = gsfuzzyview::difference(b, b);
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->max_abs_change, 0.0);
  EXPECT_TRUE(std::isnan(none->at_x));  // nothing changed: the marker hides
}

TEST(Surface, MismatchedGridsGiveNullopt) {
  const auto pan = compiled(pan_definition());
  auto wider = pan_definition();
  wider.inputs[0].min = -400;
  wider.inputs[0].max = 400;
  const Surface s = gsfuzzyview::compute_surface(pan, 40);
  EXPECT_TRUE(gsfuzzyview::difference(s, s).has_value());
  EXPECT_FALSE(gsfuzzyview::difference(s, gsfuzzyview::compute_surface(pan, 41)).has_value());
  EXPECT_FALSE(
      gsfuzzyview::difference(s, gsfuzzyview::compute_surface(compiled(wider), 40)).has_value());
  EXPECT_FALSE(gsfuzzyview::difference(s, gsfuzzyview::compute_surface(pan, 40, 1, 0)).has_value());
  EXPECT_FALSE(gsfuzzyview::difference(Surface{}, Surface{}).has_value());
}

TEST(Surface, InvalidArgumentsGiveAnEmptySurface) {
  const auto pan = compiled(pan_definition());
  EXPECT_EQ(gsfuzzyview::compute_surface(pan, 1).n, 0);
  EXPECT_EQ(gsfuzzyview::compute_surface(pan, 10, 0, 0).n, 0);
  EXPECT_EQ(gsfuzzyview::compute_surface(pan, 10, 0, 2).n, 0);
  EXPECT_EQ(gsfuzzyview::compute_surface(pan, 10, 0, 1, 1).n, 0);
  EXPECT_TRUE(gsfuzzyview::compute_surface(pan, 10, 0, 1, 1).z.empty());
}

TEST(SurfaceView, ToWidgetMapsRangeCornersToPlotCorners) {
  gsfuzzyview::SurfaceView view;
  view.resize(400, 300);
  view.setSurface(gsfuzzyview::compute_surface(compiled(pan_definition()), 20), "err_u_px [px]",
                  "derr_u_px_per_frame [px/frame]", "pan_cnt [count/frame]");
  const QRectF plot = view.plotArea();
  EXPECT_GT(plot.width(), 150);
  EXPECT_GT(plot.height(), 150);
  EXPECT_TRUE(QRectF(view.rect()).contains(plot));
  EXPECT_EQ(view.toWidget(-320, -300), plot.bottomLeft());
  EXPECT_EQ(view.toWidget(320, -300), plot.bottomRight());
  EXPECT_EQ(view.toWidget(-320, 300), plot.topLeft());
  EXPECT_EQ(view.toWidget(320, 300), plot.topRight());
  EXPECT_EQ(view.toWidget(0, 0), plot.center());
}

int red_minus_blue(const QImage& image, QPointF at) {
  const QColor c = image.pixelColor(at.toPoint());
  return c.red() - c.blue();
}

TEST(SurfaceView, RenderedMaxIsReddishAndMinBluish) {
  const Surface s = gsfuzzyview::compute_surface(compiled(pan_definition()), 50);
  int i_max = 0, k_max = 0, i_min = 0, k_min = 0;
  for (int k = 0; k < s.n; ++k) {
    for (int i = 0; i < s.n; ++i) {
      if (s.at(i, k) == s.z_max) i_max = i, k_max = k;
      if (s.at(i, k) == s.z_min) i_min = i, k_min = k;
    }
  }
  gsfuzzyview::SurfaceView view;
  view.resize(400, 300);
  view.setSurface(s, "x", "y", "z");
  QImage shown(view.size(), QImage::Format_ARGB32);
  view.render(&shown);
  const QPointF hot = view.toWidget(s.x_at(i_max), s.y_at(k_max));
  const QPointF cold = view.toWidget(s.x_at(i_min), s.y_at(k_min));
  const QPointF middle = view.toWidget(0, 0);
  // Nudge inside the plot area: the extremes of pan lie on its corners, under the frame line.
  auto inside = [&](QPointF p) {
    return p + QPointF(p.x() < middle.x() ? 3 : -3, p.y() < middle.y() ? 3 : -3);
  };
  EXPECT_GT(red_minus_blue(shown, inside(hot)), 100);
  EXPECT_LT(red_minus_blue(shown, inside(cold)), -100);
  const QColor zero = shown.pixelColor(middle.toPoint());
  EXPECT_GT(std::min({zero.red(), zero.green(), zero.blue()}), 240);  // white at 0

  // A fixed scale ten times the surface's: the extremes become pale.
  view.setSymmetricScale(10 * s.z_max);
  EXPECT_EQ(view.scale(), 10 * s.z_max);
  view.render(&shown);
  EXPECT_LT(std::abs(red_minus_blue(shown, inside(hot))), 40);
  EXPECT_GT(red_minus_blue(shown, inside(hot)), 0);
}

TEST(SurfaceView, TrailKeepsItsSecondsAndMarksTheNewestPoint) {
  gsfuzzyview::SurfaceView view;
  view.resize(400, 300);
  view.setSurface(gsfuzzyview::compute_surface(compiled(pan_definition()), 20), "x", "y", "z");
  constexpr std::int64_t kFrame = 1'000'000'000 / 30;
  for (int j = 0; j <= 300; ++j) view.addOperatingPoint(-200 + j, 100, j * kFrame);  // 10 s
  EXPECT_EQ(view.trailSize(), 151u);  // 5 s at 30 Hz, both ends included
  view.setTrailSeconds(1);
  EXPECT_EQ(view.trailSize(), 31u);
  view.setTrailSeconds(60);
  for (int j = 301; j <= 1300; ++j) view.addOperatingPoint(0, 0, j * kFrame);
  EXPECT_EQ(view.trailSize(), gsfuzzyview::SurfaceView::kMaxTrailPoints);
  view.addOperatingPoint(200, 150, 0);  // time went back: a new session, a new trail
  EXPECT_EQ(view.trailSize(), 1u);

  QImage shown(view.size(), QImage::Format_ARGB32);
  view.render(&shown);
  const QColor dot = shown.pixelColor(view.toWidget(200, 150).toPoint());
  EXPECT_LT(std::max({dot.red(), dot.green(), dot.blue()}), 60);  // the bold dark dot
  view.clearTrail();
  EXPECT_EQ(view.trailSize(), 0u);
  view.render(&shown);
  const QColor bare = shown.pixelColor(view.toWidget(200, 150).toPoint());
  EXPECT_GT(bare.red() - bare.blue(), 60);  // the heat map again: (200, 150) is positive in pan
}

}  // namespace
