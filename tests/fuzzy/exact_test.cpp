// The exact defuzzifiers against numeric integration: 100,000-point midpoint sums of the same
// aggregate, over random activations of every kind.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fuzzy/aggregate.h"

namespace vireo::fuzzy {
namespace {

struct Case {
  std::vector<std::vector<double>> params;
  std::vector<Activation> acts;
  Implication imp;
  Aggregation agg;
  double lo, hi;
  int jumps = 0;  ///< vertical edges (shoulders) inside the range
};

Case random_case(std::mt19937_64& rng, bool smooth) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  c.lo = -50 + 100 * u(rng);
  c.hi = c.lo + 1 + 200 * u(rng);
  c.imp = rng() % 2 ? Implication::min : Implication::product;
  c.agg = rng() % 2 ? Aggregation::max : Aggregation::bounded_sum;
  const int n = 1 + static_cast<int>(rng() % 6);
  std::vector<Shape> shapes;
  for (int i = 0; i < n; ++i) {
    const double w = c.hi - c.lo;
    auto at = [&](double f) { return c.lo + f * w; };
    std::vector<double> p;
    Shape s;
    const int pick = static_cast<int>(rng() % (smooth ? 5 : 2));
    if (pick <= 1) {
      s = pick == 0 ? Shape::triangle : Shape::trapezoid;
      const int k = s == Shape::triangle ? 3 : 4;
      do {
        p.clear();
        for (int j = 0; j < k; ++j) p.push_back(at(u(rng)));
        std::sort(p.begin(), p.end());
        if (rng() % 6 == 0) p[0] = p[1];
        if (rng() % 6 == 0) p[static_cast<std::size_t>(k) - 1] = p[static_cast<std::size_t>(k) - 2];
      } while (!(p.front() < p.back()));
      c.jumps += (p[0] == p[1]) +
                 (p[static_cast<std::size_t>(k) - 1] == p[static_cast<std::size_t>(k) - 2]);
    } else if (pick == 2) {
      s = Shape::gaussian;
      p = {at(u(rng)), w * (0.02 + 0.3 * u(rng))};
    } else if (pick == 3) {
      s = Shape::bell;
      p = {at(u(rng)), w * (0.02 + 0.3 * u(rng)), 0.5 + 4 * u(rng)};
    } else {
      s = Shape::sigmoid;
      p = {at(u(rng)), (rng() % 2 ? 1 : -1) * (2 + 30 * u(rng)) / w};
    }
    shapes.push_back(s);
    c.params.push_back(p);
  }
  for (int i = 0; i < n; ++i) {
    const double degree = rng() % 5 == 0 ? 1.0 : 0.01 + 0.99 * u(rng);
    c.acts.push_back({shapes[static_cast<std::size_t>(i)],
                      c.params[static_cast<std::size_t>(i)].data(), degree});
  }
  return c;
}

struct Numeric {
  double centroid, bisector, area;
};

/// Midpoint sums over n cells.
Numeric numeric(const Case& c, int n) {
  const double dx = (c.hi - c.lo) / n;
  std::vector<double> y(static_cast<std::size_t>(n));
  double area = 0, moment = 0;
  for (int i = 0; i < n; ++i) {
    const double x = c.lo + (i + 0.5) * dx;
    y[static_cast<std::size_t>(i)] = aggregate_membership(c.acts, c.imp, c.agg, x);
    area += y[static_cast<std::size_t>(i)];
    moment += y[static_cast<std::size_t>(i)] * x;
  }
  double acc = 0, bisector = c.hi;
  for (int i = 0; i < n; ++i) {
    const double yi = y[static_cast<std::size_t>(i)];
    if (acc + yi >= 0.5 * area) {
      bisector = c.lo + i * dx + (yi > 0 ? (0.5 * area - acc) / yi : 0.5) * dx;
      break;
    }
    acc += yi;
  }
  return {moment / area, bisector, area * dx};
}

void check_integrals(bool smooth, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Case c = random_case(rng, smooth);
    const double w = c.hi - c.lo;
    const Numeric fine = numeric(c, 100'000), coarse = numeric(c, 50'000);
    if (fine.area < 1e-6 * w) continue;  // a sliver: the ratio is meaningless numerically
    // The midpoint rule's own error: about twice the change from 50k to 100k cells where the
    // aggregate is continuous (it shrinks as h^2), plus, at each vertical edge of a shoulder
    // (a jump of at most 1), up to h/2 of area misplaced by at most the range.
    const double h = w / 100'000;
    // Where the 50k and 100k errors happen to agree, the floor: a kink of slope change s costs the
    // midpoint rule up to s h^2 / 8, which for edges wider than 1e-4 of the range is < 1e-7 of it.
    const double centroid_bound =
        std::max(2 * std::abs(fine.centroid - coarse.centroid), 1e-7 * w) +
        c.jumps * 0.5 * h * w / fine.area;
    const double exact = defuzzify(c.acts, c.imp, c.agg, Defuzzifier::centroid, c.lo, c.hi);
    EXPECT_NEAR(exact, fine.centroid, centroid_bound) << "trial " << trial;
    if (!smooth && c.jumps == 0) {
      EXPECT_NEAR(exact, fine.centroid, 1e-7 * w) << "trial " << trial;
    }
    // The numeric bisector is located to a cell (1e-5 of the range) at best.
    const double b = defuzzify(c.acts, c.imp, c.agg, Defuzzifier::bisector, c.lo, c.hi);
    const double bisector_bound = 2 * std::abs(fine.bisector - coarse.bisector) + 2e-5 * w +
                                  c.jumps * 0.5 * h * w / fine.area;
    EXPECT_NEAR(b, fine.bisector, bisector_bound) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 250);
}

TEST(ExactCentroid, PiecewiseLinearAggregatesMatchA100kPointIntegral) {
  check_integrals(false, 11);
}

TEST(ExactCentroid, SmoothAggregatesMatchA100kPointIntegral) {
  check_integrals(true, 12);
}

TEST(ExactCentroid, IsMoreAccurateThanAResolution100Sum) {
  // What fuzzylite does at its default resolution, for scale: a 100-point sum is off by
  // ~1e-4 of the range on a single clipped triangle; the exact value is the closed form.
  const double p[] = {0, 0.3, 1};
  const Activation a{Shape::triangle, p, 0.37};
  Case c;
  c.acts = {a};
  c.imp = Implication::min;
  c.agg = Aggregation::max;
  c.lo = 0;
  c.hi = 1;
  // Closed form of the clipped triangle (0, 0.111, 0.63, 1) at height 0.37.
  const double b = 0.37 * 0.3, cc = 1 - 0.37 * 0.7, h = 0.37;
  const double area = h * (1 + cc - b) / 2;
  const double moment = h * (b * b / 3 + (cc * cc - b * b) / 2 + (1 - cc) * (1 + 2 * cc) / 6);
  const double exact = defuzzify(c.acts, c.imp, c.agg, Defuzzifier::centroid, 0, 1);
  EXPECT_NEAR(exact, moment / area, 1e-14);
  EXPECT_GT(std::abs(numeric(c, 100).centroid - moment / area), 1e-6);
}

TEST(MaximumSet, IsTheHighestAndNothingOutsideItReachesIt) {
  std::mt19937_64 rng(13);
  long on_top = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Case c = random_case(rng, trial % 2 == 1);
    if (trial % 2 == 1) c.agg = Aggregation::max;  // smooth maxima need max aggregation
    const double w = c.hi - c.lo;
    const double som =
        defuzzify(c.acts, c.imp, c.agg, Defuzzifier::smallest_of_maximum, c.lo, c.hi);
    const double lom = defuzzify(c.acts, c.imp, c.agg, Defuzzifier::largest_of_maximum, c.lo, c.hi);
    const double mom = defuzzify(c.acts, c.imp, c.agg, Defuzzifier::mean_of_maximum, c.lo, c.hi);
    const double top = aggregate_membership(c.acts, c.imp, c.agg, som);
    EXPECT_NEAR(aggregate_membership(c.acts, c.imp, c.agg, lom), top, 1e-9) << "trial " << trial;
    EXPECT_LE(som, mom) << "trial " << trial;
    EXPECT_LE(mom, lom) << "trial " << trial;
    // Dense sampling finds nothing higher; and for piecewise-linear aggregates (smooth tops are
    // flat to rounding near their peak), every sample that reaches the top (on a plateau, or a
    // peak hit exactly) lies within [som, lom].
    bool linear = true;
    for (const Activation& a : c.acts) linear = linear && is_piecewise_linear(a.shape);
    const int n = 200'000;
    const double dx = w / n;
    for (int i = 0; i <= n; ++i) {
      const double x = c.lo + dx * i;
      const double y = aggregate_membership(c.acts, c.imp, c.agg, x);
      ASSERT_LE(y, top + 1e-9) << "trial " << trial << " at " << x;
      if (linear && y >= top - 1e-12) {
        ++on_top;
        ASSERT_GE(x, som - dx) << "trial " << trial;
        ASSERT_LE(x, lom + dx) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(on_top, 10'000);  // plateaus were sampled
}

}  // namespace
}  // namespace vireo::fuzzy
