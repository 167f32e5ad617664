// Compiled controllers: clamping and its report, NaN inputs, silent outputs, several outputs.
#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy/controller.h"
#include "fuzzy/rule_text.h"

namespace vireo::fuzzy {
namespace {

Definition ramp() {
  Definition d;
  d.name = "ramp";
  d.version = 7;
  Variable x;
  x.name = "x";
  x.min = 0;
  x.max = 10;
  x.terms = {{"low", Shape::triangle, {0, 0, 10}},
             {"high", Shape::triangle, {0, 10, 10}},
             {"mid", Shape::triangle, {4, 5, 6}}};
  d.inputs.push_back(x);
  OutputVariable y;
  y.name = "y";
  y.min = 0;
  y.max = 1;
  y.terms = {{"zero", Shape::singleton, {0}}, {"one", Shape::singleton, {1}}};
  y.defuzzifier = Defuzzifier::weighted_average;
  d.outputs.push_back(y);
  OutputVariable m;
  m.name = "m";
  m.min = -1;
  m.max = 1;
  m.default_value = 0.25;
  m.terms = {{"peak", Shape::triangle, {-1, 0, 1}}};
  d.outputs.push_back(m);
  d.rules = {*parse_rule("if x is low then y is zero"), *parse_rule("if x is high then y is one"),
             *parse_rule("if x is mid then m is peak")};
  return d;
}

TEST(Controller, EvaluatesAndKeepsItsDefinition) {
  const auto c = Controller::compile(ramp());
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->version(), 7u);
  EXPECT_EQ(c->name(), "ramp");
  EXPECT_EQ(c->input_index("x"), 0u);
  EXPECT_EQ(c->output_index("m"), 1u);
  EXPECT_FALSE(c->output_index("nope").has_value());
  EXPECT_EQ(c->rules().size(), 3u);
  const double in[] = {2.5};
  double out[2];
  const EvaluationReport r = c->evaluate(in, out);
  EXPECT_DOUBLE_EQ(out[0], 0.25);  // weighted average of 0 (0.75) and 1 (0.25)
  EXPECT_DOUBLE_EQ(out[1], 0.25);  // no rule fired: the default
  EXPECT_EQ(r.clamped_inputs, 0u);
  EXPECT_EQ(r.nan_inputs, 0u);
  EXPECT_EQ(r.silent_outputs, 0b10u);
  EXPECT_TRUE(r.silent(1));
}

TEST(Controller, ClampsInputsToTheirRangeAndReportsIt) {
  const auto c = Controller::compile(ramp());
  ASSERT_TRUE(c.ok());
  double out[2];
  const double below[] = {-40};
  EvaluationReport r = c->evaluate(below, out);
  EXPECT_TRUE(r.clamped(0));
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  const double above[] = {1e9};
  r = c->evaluate(above, out);
  EXPECT_TRUE(r.clamped(0));
  EXPECT_DOUBLE_EQ(out[0], 1.0);
  const Trace t = c->trace(above);
  EXPECT_DOUBLE_EQ(t.inputs[0], 10.0);
  EXPECT_TRUE(t.report.clamped(0));
}

TEST(Controller, NaNInputGivesNaNOutputsAndIsReported) {
  const auto c = Controller::compile(ramp());
  ASSERT_TRUE(c.ok());
  const double in[] = {std::nan("")};
  double out[2] = {0, 0};
  const EvaluationReport r = c->evaluate(in, out);
  EXPECT_EQ(r.nan_inputs, 1u);
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_TRUE(std::isnan(out[1]));
}

TEST(Controller, OutputWithoutFiredRulesIsNaNByDefault) {
  Definition d = ramp();
  d.outputs[1].default_value = std::nan("");
  const auto c = Controller::compile(d);
  ASSERT_TRUE(c.ok());
  const double in[] = {9};
  double out[2];
  c->evaluate(in, out);
  EXPECT_TRUE(std::isnan(out[1]));
  const double mid[] = {5.5};
  c->evaluate(mid, out);
  EXPECT_NEAR(out[1], 0.0, 1e-12);  // the clipped peak is symmetric about 0
}

TEST(Controller, TraceRecordsMembershipsDegreesAndActivations) {
  const auto c = Controller::compile(ramp());
  ASSERT_TRUE(c.ok());
  const double in[] = {5.5};
  const Trace t = c->trace(in);
  ASSERT_EQ(t.memberships.size(), 1u);
  EXPECT_EQ(t.memberships[0], (std::vector<double>{0.45, 0.55, 0.5}));
  EXPECT_EQ(t.rule_degrees, (std::vector<double>{0.45, 0.55, 0.5}));
  ASSERT_EQ(t.activations[1].size(), 1u);
  EXPECT_DOUBLE_EQ(t.activations[1][0].degree, 0.5);
  double out[2];
  c->evaluate(in, out);
  EXPECT_EQ(t.outputs, (std::vector<double>{out[0], out[1]}));
}

TEST(Controller, CompiledRuleFormsAgreeWithEachOther) {
  // The same antecedent as a flat AND, as nested ANDs (flattened), and through NOT NOT (a program).
  Definition d;
  d.name = "forms";
  for (const char* n : {"a", "b", "c"}) {
    Variable v;
    v.name = n;
    v.min = 0;
    v.max = 1;
    v.terms = {{"lo", Shape::triangle, {0, 0, 1}}, {"hi", Shape::triangle, {0, 1, 1}}};
    d.inputs.push_back(v);
  }
  for (const char* n : {"flat", "nested", "program"}) {
    OutputVariable o;
    o.name = n;
    o.min = 0;
    o.max = 1;
    o.terms = {{"t", Shape::singleton, {1}}, {"f", Shape::singleton, {0}}};
    o.defuzzifier = Defuzzifier::weighted_average;
    d.outputs.push_back(o);
  }
  d.rules = {*parse_rule("if a is lo and b is hi and c is not lo then flat is t"),
             *parse_rule("if a is hi or b is lo or c is lo then flat is f"),
             *parse_rule("if a is lo and (b is hi and c is not lo) then nested is t"),
             *parse_rule("if a is hi or (b is lo or c is lo) then nested is f"),
             *parse_rule("if not not a is lo and b is hi and not c is lo then program is t"),
             *parse_rule("if not (a is lo and b is hi and c is hi) then program is f")};
  for (AndOp a : {AndOp::min, AndOp::product}) {
    d.operators.and_op = a;
    d.operators.or_op = a == AndOp::min ? OrOp::max : OrOp::probabilistic_sum;
    const auto c = Controller::compile(d);
    ASSERT_TRUE(c.ok());
    for (double x : {0.1, 0.35, 0.8}) {
      const double in[] = {x, 1 - x, 0.5 * x};
      double out[3];
      c->evaluate(in, out);
      EXPECT_NEAR(out[0], out[1], 1e-15);
      // NOT (lo and hi and hi) is the De Morgan dual of (hi or lo or lo) for these operators.
      EXPECT_NEAR(out[0], out[2], 1e-12);
    }
  }
}

}  // namespace
}  // namespace vireo::fuzzy
