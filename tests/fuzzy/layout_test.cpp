// Term layouts: peak positions, the important sector, and the partition of unity.
#include <gtest/gtest.h>

#include <random>

#include "fuzzy/definition.h"
#include "fuzzy/layout.h"

namespace vireo::fuzzy {
namespace {

TEST(Layout, UniformSectorSpacesPeaksEvenly) {
  Layout l;  // 7 triangles, sector 1/3, 1 term per side inside it
  const auto peaks = layout_peaks(l, -300, 300);
  const std::vector<double> want = {-300, -200, -100, 0, 100, 200, 300};
  ASSERT_EQ(peaks.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(peaks[i], want[i], 1e-12);
  EXPECT_DOUBLE_EQ(uniform_sector(7, 1), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(uniform_sector(7, 2), 2.0 / 3.0);
}

TEST(Layout, ImportantSectorPacksPeaksNearTheMiddle) {
  Layout l;
  l.sector = 0.3;
  l.sector_terms = 2;
  const auto p = layout_peaks(l, -20, 20);
  // NS, PS at ±3 and NM, PM at ±6 (inside ±0.3·20); NB, PB at the ends.
  const std::vector<double> want = {-20, -6, -3, 0, 3, 6, 20};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(p[i], want[i], 1e-12) << i;
  // An off-centre range keeps the layout symmetric about its middle.
  const auto q = layout_peaks(l, 0, 40);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(q[i], want[i] + 20, 1e-12) << i;
}

TEST(Layout, TrianglesMeetAtNeighbouringPeaksWithShouldersAtTheEnds) {
  Layout l;
  const auto t = expand_layout(l, -3, 3);
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t[0].name, "NB");
  EXPECT_EQ(t[6].name, "PB");
  EXPECT_EQ(t[0].params, (std::vector<double>{-3, -3, -2}));
  EXPECT_EQ(t[3].params, (std::vector<double>{-1, 0, 1}));
  EXPECT_EQ(t[6].params, (std::vector<double>{2, 3, 3}));
}

TEST(Layout, TrapezoidPlateausAndAFlatZeroRegion) {
  Layout l;
  l.shape = Shape::trapezoid;
  l.plateau = 0.2;
  l.zero_plateau = 0.5;
  const auto t = expand_layout(l, -300, 300);
  // ZE is flat on ±50 (half way to the ±100 peaks), NS/PS flat 20 % of the way to neighbours.
  EXPECT_EQ(t[3].shape, Shape::trapezoid);
  EXPECT_NEAR(t[3].params[0], -80, 1e-9);
  EXPECT_NEAR(t[3].params[1], -50, 1e-9);
  EXPECT_NEAR(t[3].params[2], 50, 1e-9);
  EXPECT_NEAR(t[3].params[3], 80, 1e-9);
  EXPECT_NEAR(t[4].params[0], 50, 1e-9);
  EXPECT_NEAR(t[4].params[1], 80, 1e-9);
  EXPECT_NEAR(t[4].params[2], 120, 1e-9);
  EXPECT_NEAR(t[6].params[2], 300, 1e-9);
  EXPECT_NEAR(t[6].params[3], 300, 1e-9);
}

TEST(Layout, EveryValidLayoutIsAPartitionOfUnity) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    Layout l;
    l.shape = trial % 2 ? Shape::trapezoid : Shape::triangle;
    l.count = 3 + 2 * static_cast<int>(rng() % 6);
    const int m = (l.count - 1) / 2;
    if (m >= 2) {
      l.sector_terms = 1 + static_cast<int>(rng() % static_cast<unsigned>(m - 1));
      l.sector = 0.05 + 0.9 * u(rng);
    }
    if (l.shape == Shape::trapezoid) {
      l.plateau = 0.49 * u(rng);
      l.zero_plateau = (1.0 - l.plateau) * 0.99 * u(rng);
    }
    ASSERT_TRUE(validate_layout(l, "x").empty());
    const double lo = -100 * u(rng), hi = lo + 1 + 200 * u(rng);
    const auto terms = expand_layout(l, lo, hi);
    ASSERT_EQ(terms.size(), static_cast<std::size_t>(l.count));
    for (int k = 0; k <= 200; ++k) {
      const double x = std::min(hi, lo + (hi - lo) * k / 200.0);
      double sum = 0;
      for (const Term& t : terms) sum += membership(t.shape, t.params.data(), x);
      ASSERT_NEAR(sum, 1.0, 1e-9) << "trial " << trial << " x " << x;
    }
  }
}

TEST(Layout, DefaultNames) {
  EXPECT_EQ(default_term_names(3), (std::vector<std::string>{"N", "ZE", "P"}));
  EXPECT_EQ(default_term_names(5), (std::vector<std::string>{"NB", "NS", "ZE", "PS", "PB"}));
  EXPECT_EQ(default_term_names(9).front(), "N4");
  EXPECT_EQ(default_term_names(9)[4], "ZE");
}

TEST(Layout, ValidationNamesEachBadField) {
  auto fields = [](const Layout& l) {
    std::vector<std::string> f;
    for (const Problem& p : validate_layout(l, "inputs[0].layout")) {
      EXPECT_EQ(p.code, ProblemCode::layout_invalid);
      f.push_back(p.field);
    }
    return f;
  };
  Layout even;
  even.count = 6;
  EXPECT_EQ(fields(even), (std::vector<std::string>{"inputs[0].layout.count"}));
  Layout sector;
  sector.sector = 1.2;
  sector.sector_terms = 3;
  EXPECT_EQ(fields(sector),
            (std::vector<std::string>{"inputs[0].layout.sector_terms", "inputs[0].layout.sector"}));
  Layout trap;
  trap.shape = Shape::trapezoid;
  trap.plateau = 0.6;
  trap.zero_plateau = 0.7;
  EXPECT_EQ(fields(trap), (std::vector<std::string>{"inputs[0].layout.plateau",
                                                    "inputs[0].layout.zero_plateau"}));
  Layout tri;
  tri.plateau = 0.1;
  tri.names = {"a", "b"};
  tri.shape = Shape::gaussian;
  EXPECT_EQ(fields(tri),
            (std::vector<std::string>{"inputs[0].layout.shape", "inputs[0].layout.plateau",
                                      "inputs[0].layout.names"}));
}

}  // namespace
}  // namespace vireo::fuzzy
