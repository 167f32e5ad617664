// Operators and defuzzifiers on hand-worked cases.
#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy/aggregate.h"
#include "fuzzy/controller.h"
#include "fuzzy/rule_text.h"

namespace vireo::fuzzy {
namespace {

constexpr double kTol = 1e-12;

double run(std::initializer_list<Activation> acts, Implication imp, Aggregation agg, Defuzzifier d,
           double lo, double hi) {
  return defuzzify(std::span<const Activation>(acts.begin(), acts.size()), imp, agg, d, lo, hi);
}

const double kRightTriangle[] = {0, 0, 3};  // 1 at 0 falling to 0 at 3
const double kT1[] = {0, 1, 2};
const double kT2[] = {1, 2, 3};

TEST(Defuzzify, OneFullTermCentroidAndBisector) {
  const Activation a{Shape::triangle, kRightTriangle, 1.0};
  EXPECT_NEAR(run({a}, Implication::min, Aggregation::max, Defuzzifier::centroid, 0, 3), 1.0, kTol);
  // ∫0^x (1 - t/3) dt = 3/4  ->  x = 3 - sqrt(4.5)
  EXPECT_NEAR(run({a}, Implication::min, Aggregation::max, Defuzzifier::bisector, 0, 3),
              3 - std::sqrt(4.5), kTol);
  EXPECT_NEAR(run({a}, Implication::min, Aggregation::max, Defuzzifier::smallest_of_maximum, 0, 3),
              0.0, kTol);
}

TEST(Defuzzify, MinImplicationClipsAndProductScales) {
  const Activation a{Shape::triangle, kRightTriangle, 0.5};
  // Clipped: 0.5 on [0, 1.5], then down to 0 at 3: area 9/8, moment 21/16, centroid 7/6.
  EXPECT_NEAR(run({a}, Implication::min, Aggregation::max, Defuzzifier::centroid, 0, 3), 7.0 / 6,
              kTol);
  // Its maximum is the plateau [0, 1.5].
  EXPECT_NEAR(run({a}, Implication::min, Aggregation::max, Defuzzifier::mean_of_maximum, 0, 3),
              0.75, kTol);
  EXPECT_NEAR(run({a}, Implication::min, Aggregation::max, Defuzzifier::largest_of_maximum, 0, 3),
              1.5, kTol);
  // Scaled: same shape, same centroid and bisector as the full term.
  EXPECT_NEAR(run({a}, Implication::product, Aggregation::max, Defuzzifier::centroid, 0, 3), 1.0,
              kTol);
  EXPECT_NEAR(run({a}, Implication::product, Aggregation::max, Defuzzifier::bisector, 0, 3),
              3 - std::sqrt(4.5), kTol);
  EXPECT_NEAR(
      run({a}, Implication::product, Aggregation::max, Defuzzifier::largest_of_maximum, 0, 3), 0.0,
      kTol);
}

// T1 = (0, 1, 2) at 1 and T2 = (1, 2, 3) at 0.5, min implication, over [0, 3].
TEST(Defuzzify, MaxAggregationOfTwoOverlappingTerms) {
  const Activation a{Shape::triangle, kT1, 1.0}, b{Shape::triangle, kT2, 0.5};
  // x on [0,1]; 2-x on [1,1.5]; 0.5 on [1.5,2.5]; 3-x on [2.5,3]: area 3/2, moment 17/8.
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::max, Defuzzifier::centroid, 0, 3),
              17.0 / 12, kTol);
  // Half the area (3/4) is reached on [1, 1.5]: 2x - x^2/2 = 7/4.
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::max, Defuzzifier::bisector, 0, 3),
              2 - std::sqrt(0.5), kTol);
  for (Defuzzifier d : {Defuzzifier::mean_of_maximum, Defuzzifier::smallest_of_maximum,
                        Defuzzifier::largest_of_maximum}) {
    EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::max, d, 0, 3), 1.0, kTol);
  }
}

TEST(Defuzzify, BoundedSumAggregationOfTwoOverlappingTerms) {
  const Activation a{Shape::triangle, kT1, 1.0}, b{Shape::triangle, kT2, 0.5};
  // x; 1 on [1,1.5]; 2.5-x on [1.5,2]; 0.5 on [2,2.5]; 3-x: area 7/4, moment 5/2.
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::bounded_sum, Defuzzifier::centroid, 0, 3),
              10.0 / 7, kTol);
  EXPECT_NEAR(
      run({a, b}, Implication::min, Aggregation::bounded_sum, Defuzzifier::mean_of_maximum, 0, 3),
      1.25, kTol);
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::bounded_sum,
                  Defuzzifier::smallest_of_maximum, 0, 3),
              1.0, kTol);
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::bounded_sum,
                  Defuzzifier::largest_of_maximum, 0, 3),
              1.5, kTol);
  // Half of 7/4 is reached on [1, 1.5] where the aggregate is 1: 0.5 + (x - 1) = 7/8.
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::bounded_sum, Defuzzifier::bisector, 0, 3),
              1.375, kTol);
}

TEST(Defuzzify, BoundedSumSaturatesAtOne) {
  const Activation a{Shape::triangle, kT1, 1.0}, b{Shape::triangle, kT1, 1.0};
  // 2·T1 capped at 1: a trapezoid (0, 0.5, 1.5, 2); symmetric, centroid 1.
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::bounded_sum, Defuzzifier::centroid, 0, 3),
              1.0, kTol);
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::bounded_sum,
                  Defuzzifier::largest_of_maximum, 0, 3),
              1.5, kTol);
  EXPECT_DOUBLE_EQ(aggregate_membership(std::vector<Activation>{a, b}, Implication::min,
                                        Aggregation::bounded_sum, 0.25),
                   0.5);
}

TEST(Defuzzify, SingletonsArePointMasses) {
  const double v1[] = {1}, v2[] = {2}, v4[] = {4};
  const Activation a{Shape::singleton, v1, 0.5}, b{Shape::singleton, v2, 1.0},
      c{Shape::singleton, v4, 0.5};
  for (Defuzzifier d : {Defuzzifier::centroid, Defuzzifier::weighted_average}) {
    EXPECT_NEAR(run({a, b, c}, Implication::min, Aggregation::max, d, 0, 5), 2.25, kTol);
  }
  EXPECT_NEAR(run({a, b, c}, Implication::min, Aggregation::max, Defuzzifier::bisector, 0, 5), 2.0,
              kTol);
  EXPECT_NEAR(
      run({a, b, c}, Implication::min, Aggregation::max, Defuzzifier::mean_of_maximum, 0, 5), 2.0,
      kTol);
  // Two equal maxima: the weighted median sits between them, the maximum set is both.
  const Activation d{Shape::singleton, v1, 1.0}, e{Shape::singleton, v4, 1.0};
  EXPECT_NEAR(run({d, e}, Implication::min, Aggregation::max, Defuzzifier::bisector, 0, 5), 2.5,
              kTol);
  EXPECT_NEAR(run({d, e}, Implication::min, Aggregation::max, Defuzzifier::mean_of_maximum, 0, 5),
              2.5, kTol);
  EXPECT_NEAR(
      run({d, e}, Implication::min, Aggregation::max, Defuzzifier::smallest_of_maximum, 0, 5), 1,
      kTol);
  EXPECT_NEAR(
      run({d, e}, Implication::min, Aggregation::max, Defuzzifier::largest_of_maximum, 0, 5), 4,
      kTol);
  // The same point twice: merged by the aggregation for the centroid, counted per rule by the
  // weighted average.
  const Activation b2{Shape::singleton, v2, 0.5};
  EXPECT_NEAR(run({a, b2, b2}, Implication::min, Aggregation::max, Defuzzifier::centroid, 0, 5),
              1.5, kTol);
  EXPECT_NEAR(
      run({a, b2, b2}, Implication::min, Aggregation::max, Defuzzifier::weighted_average, 0, 5),
      (0.5 * 1 + 0.5 * 2 + 0.5 * 2) / 1.5, kTol);
  EXPECT_NEAR(
      run({a, b2, b2}, Implication::min, Aggregation::bounded_sum, Defuzzifier::centroid, 0, 5),
      (0.5 * 1 + 1.0 * 2) / 1.5, kTol);
}

TEST(Defuzzify, NothingFiredIsNaN) {
  EXPECT_TRUE(
      std::isnan(defuzzify({}, Implication::min, Aggregation::max, Defuzzifier::centroid, 0, 1)));
}

TEST(Defuzzify, TwoSeparateEqualLumpsBisectInTheGap) {
  const double left[] = {0, 1, 2}, right[] = {8, 9, 10};
  const Activation a{Shape::triangle, left, 1.0}, b{Shape::triangle, right, 1.0};
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::max, Defuzzifier::bisector, 0, 10), 5.0,
              1e-9);
  EXPECT_NEAR(run({a, b}, Implication::min, Aggregation::max, Defuzzifier::mean_of_maximum, 0, 10),
              5.0, 1e-9);
}

// x, y in [0, 10]: low = (0, 0, 10), high = (0, 10, 10). At x = 2, y = 7: x low 0.8, high 0.2;
// y low 0.3, high 0.7.
Definition two_inputs(AndOp and_op, OrOp or_op) {
  Definition d;
  d.name = "ops";
  d.operators.and_op = and_op;
  d.operators.or_op = or_op;
  for (const char* n : {"x", "y"}) {
    Variable v;
    v.name = n;
    v.min = 0;
    v.max = 10;
    v.terms = {{"low", Shape::triangle, {0, 0, 10}}, {"high", Shape::triangle, {0, 10, 10}}};
    d.inputs.push_back(v);
  }
  OutputVariable o;
  o.name = "z";
  o.min = 0;
  o.max = 1;
  o.terms = {{"one", Shape::singleton, {1}}};
  o.defuzzifier = Defuzzifier::weighted_average;
  d.outputs.push_back(o);
  for (const char* text :
       {"if x is low and y is high then z is one", "if x is low or y is low then z is one",
        "if x is not high then z is one", "if not (x is low and y is low) then z is one with 0.5",
        "if (x is low or y is high) and not y is low then z is one"}) {
    d.rules.push_back(*parse_rule(text));
  }
  return d;
}

TEST(Operators, AndOrNotAndWeightsOnAHandWorkedCase) {
  const double in[] = {2, 7};
  {
    const auto c = Controller::compile(two_inputs(AndOp::min, OrOp::max));
    ASSERT_TRUE(c.ok());
    const Trace t = c->trace(in);
    ASSERT_EQ(t.rule_degrees.size(), 5u);
    EXPECT_NEAR(t.rule_degrees[0], 0.7, kTol);
    EXPECT_NEAR(t.rule_degrees[1], 0.8, kTol);
    EXPECT_NEAR(t.rule_degrees[2], 0.8, kTol);
    EXPECT_NEAR(t.rule_degrees[3], 0.5 * (1 - 0.3), kTol);
    EXPECT_NEAR(t.rule_degrees[4], std::min(std::max(0.8, 0.7), 0.7), kTol);
  }
  {
    const auto c = Controller::compile(two_inputs(AndOp::product, OrOp::probabilistic_sum));
    ASSERT_TRUE(c.ok());
    const Trace t = c->trace(in);
    EXPECT_NEAR(t.rule_degrees[0], 0.8 * 0.7, kTol);
    EXPECT_NEAR(t.rule_degrees[1], 0.8 + 0.3 - 0.8 * 0.3, kTol);
    EXPECT_NEAR(t.rule_degrees[2], 0.8, kTol);
    EXPECT_NEAR(t.rule_degrees[3], 0.5 * (1 - 0.8 * 0.3), kTol);
    EXPECT_NEAR(t.rule_degrees[4], (0.8 + 0.7 - 0.8 * 0.7) * 0.7, kTol);
  }
}

}  // namespace
}  // namespace vireo::fuzzy
