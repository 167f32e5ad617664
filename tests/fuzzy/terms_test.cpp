// Every term shape against its formula, and within [0, 1] over random parameters and inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fuzzy/terms.h"

namespace vireo::fuzzy {
namespace {

TEST(Membership, TriangleMatchesItsFormula) {
  const double p[] = {-2.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, -3.0), 0.0);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, -2.0), 0.0);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, -0.5), 0.5);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, p, 9.0), 0.0);
}

TEST(Membership, TriangleShouldersAreFlatOnTheirVerticalSide) {
  const double left[] = {0.0, 0.0, 4.0};
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, left, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, left, 1.0), 0.75);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, left, -1e-9), 0.0);
  const double right[] = {0.0, 4.0, 4.0};
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, right, 4.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::triangle, right, 3.0), 0.75);
}

TEST(Membership, TrapezoidMatchesItsFormula) {
  const double p[] = {0.0, 2.0, 3.0, 7.0};
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, 2.5), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, 6.0), 0.25);
  EXPECT_DOUBLE_EQ(membership(Shape::trapezoid, p, 7.0), 0.0);
}

TEST(Membership, GaussianBellSigmoidSingletonMatchTheirFormulas) {
  const double g[] = {1.0, 2.0};
  EXPECT_DOUBLE_EQ(membership(Shape::gaussian, g, 1.0), 1.0);
  EXPECT_NEAR(membership(Shape::gaussian, g, 3.0), std::exp(-0.5), 1e-15);
  const double b[] = {0.0, 2.0, 3.0};  // center, width, slope
  EXPECT_DOUBLE_EQ(membership(Shape::bell, b, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::bell, b, 2.0), 0.5);
  EXPECT_NEAR(membership(Shape::bell, b, 4.0), 1.0 / (1.0 + std::pow(2.0, 6.0)), 1e-15);
  const double s[] = {1.0, 3.0};  // inflection, slope
  EXPECT_DOUBLE_EQ(membership(Shape::sigmoid, s, 1.0), 0.5);
  EXPECT_NEAR(membership(Shape::sigmoid, s, 2.0), 1.0 / (1.0 + std::exp(-3.0)), 1e-15);
  const double falling[] = {1.0, -3.0};
  EXPECT_NEAR(membership(Shape::sigmoid, falling, 2.0), 1.0 / (1.0 + std::exp(3.0)), 1e-15);
  const double v[] = {0.25};
  EXPECT_DOUBLE_EQ(membership(Shape::singleton, v, 0.25), 1.0);
  EXPECT_DOUBLE_EQ(membership(Shape::singleton, v, 0.2500001), 0.0);
}

/// Random valid parameters for a shape over [-10, 10].
std::vector<double> random_params(Shape shape, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(-10.0, 10.0), pos(0.05, 5.0);
  std::vector<double> p;
  switch (shape) {
    case Shape::triangle:
    case Shape::trapezoid: {
      const int n = shape == Shape::triangle ? 3 : 4;
      do {
        p.clear();
        for (int i = 0; i < n; ++i) p.push_back(x(rng));
        std::sort(p.begin(), p.end());
        // Shoulders now and then.
        if (rng() % 8 == 0) p[1] = p[0];
        if (rng() % 8 == 0) p[n - 2] = p[n - 1];
      } while (!(p.front() < p.back()));
      break;
    }
    case Shape::gaussian:
      p = {x(rng), pos(rng)};
      break;
    case Shape::bell:
      p = {x(rng), pos(rng), pos(rng)};
      break;
    case Shape::sigmoid:
      p = {x(rng), (rng() % 2 ? 1 : -1) * pos(rng)};
      break;
    case Shape::singleton:
      p = {x(rng)};
      break;
  }
  return p;
}

/// The textbook formula, written independently of membership().
double reference(Shape shape, const std::vector<double>& p, double x) {
  switch (shape) {
    case Shape::triangle: {
      if (x < p[0] || x > p[2]) return 0;
      if (x <= p[1]) return p[1] == p[0] ? 1.0 : (x - p[0]) / (p[1] - p[0]);
      return p[2] == p[1] ? 1.0 : (p[2] - x) / (p[2] - p[1]);
    }
    case Shape::trapezoid:
      return std::max(
          0.0, std::min({p[1] == p[0] ? (x >= p[0] ? 1.0 : 0.0) : (x - p[0]) / (p[1] - p[0]), 1.0,
                         p[3] == p[2] ? (x <= p[3] ? 1.0 : 0.0) : (p[3] - x) / (p[3] - p[2])}));
    case Shape::gaussian:
      return std::exp(-(x - p[0]) * (x - p[0]) / (2 * p[1] * p[1]));
    case Shape::bell:
      return 1.0 / (1.0 + std::pow(std::abs((x - p[0]) / p[1]), 2 * p[2]));
    case Shape::sigmoid:
      return 1.0 / (1.0 + std::exp(-p[1] * (x - p[0])));
    case Shape::singleton:
      return x == p[0] ? 1.0 : 0.0;
  }
  return -1;
}

TEST(Membership, EveryShapeMatchesItsFormulaAndStaysInUnitIntervalOverRandomParameters) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> x(-15.0, 15.0);
  for (int s = 0; s < kShapeCount; ++s) {
    const auto shape = static_cast<Shape>(s);
    for (int trial = 0; trial < 2000; ++trial) {
      const std::vector<double> p = random_params(shape, rng);
      ASSERT_EQ(static_cast<int>(p.size()), param_count(shape));
      for (int k = 0; k < 50; ++k) {
        // Random points, and each parameter itself (vertices, centres).
        const double at = k < static_cast<int>(p.size()) ? p[static_cast<std::size_t>(k)] : x(rng);
        const double mu = membership(shape, p.data(), at);
        ASSERT_GE(mu, 0.0) << shape_name(shape) << " at " << at;
        ASSERT_LE(mu, 1.0) << shape_name(shape) << " at " << at;
        ASSERT_NEAR(mu, reference(shape, p, at), 1e-12) << shape_name(shape) << " at " << at;
      }
    }
  }
}

TEST(Shapes, NamesAndParameterNamesRoundTrip) {
  for (int s = 0; s < kShapeCount; ++s) {
    const auto shape = static_cast<Shape>(s);
    EXPECT_EQ(shape_from_name(shape_name(shape)), shape);
    EXPECT_EQ(static_cast<int>(param_names(shape).size()), param_count(shape));
    EXPECT_LE(param_count(shape), kMaxParams);
  }
  EXPECT_FALSE(shape_from_name("Triangle").has_value());
  EXPECT_EQ(param_names(Shape::bell)[1], "width");
}

}  // namespace
}  // namespace vireo::fuzzy
