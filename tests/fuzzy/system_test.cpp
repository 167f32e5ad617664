// Controllers in parallel and in series.
#include <gtest/gtest.h>

#include "fuzzy/rule_text.h"
#include "fuzzy/system.h"

namespace vireo::fuzzy {
namespace {

/// out = in (identity through two singletons) or its opposite.
std::shared_ptr<const Controller> line(const char* name, const char* in, const char* out,
                                       bool invert) {
  Definition d;
  d.name = name;
  Variable x;
  x.name = in;
  x.min = -1;
  x.max = 1;
  x.terms = {{"neg", Shape::triangle, {-1, -1, 1}}, {"pos", Shape::triangle, {-1, 1, 1}}};
  d.inputs.push_back(x);
  OutputVariable y;
  y.name = out;
  y.min = -1;
  y.max = 1;
  y.terms = {{"lo", Shape::singleton, {-1}}, {"hi", Shape::singleton, {1}}};
  y.defuzzifier = Defuzzifier::weighted_average;
  d.outputs.push_back(y);
  const std::string o(out), i(in);
  d.rules = {*parse_rule("if " + i + " is neg then " + o + (invert ? " is hi" : " is lo")),
             *parse_rule("if " + i + " is pos then " + o + (invert ? " is lo" : " is hi"))};
  auto c = Controller::compile(d);
  EXPECT_TRUE(c.ok());
  return std::make_shared<const Controller>(std::move(*c));
}

TEST(System, ParallelStagesShareExternalSignals) {
  auto s = System::build({"err_px"}, {{"pan", line("pan", "err_px", "cmd", false), {}},
                                      {"heading", line("heading", "err_px", "cmd", true), {}}});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->signal_names(), (std::vector<std::string>{"err_px", "pan.cmd", "heading.cmd"}));
  std::vector<double> sig = {0.5, 0, 0};
  EvaluationReport reports[2];
  s->evaluate(sig, reports);
  EXPECT_NEAR(sig[1], 0.5, 1e-12);
  EXPECT_NEAR(sig[2], -0.5, 1e-12);
  sig[0] = 3;  // out of range: clamped, reported per stage
  s->evaluate(sig, reports);
  EXPECT_TRUE(reports[0].clamped(0));
  EXPECT_TRUE(reports[1].clamped(0));
  EXPECT_NEAR(sig[1], 1, 1e-12);
}

TEST(System, SeriesStageReadsAnEarlierOutput) {
  auto s = System::build({"x"}, {{"first", line("first", "x", "y", true), {}},
                                 {"second", line("second", "v", "w", true), {{"v", "first.y"}}}});
  ASSERT_TRUE(s.ok());
  std::vector<double> sig(s->signal_count());
  sig[0] = 0.25;
  s->evaluate(sig);
  EXPECT_NEAR(sig[*s->signal_index("first.y")], -0.25, 1e-12);
  EXPECT_NEAR(sig[*s->signal_index("second.w")], 0.25, 1e-12);
}

TEST(System, RefusesUnknownSignalsAndDuplicateStages) {
  auto s = System::build({"x"}, {{"a", line("a", "x", "y", false), {}},
                                 {"a", line("b", "q", "y", false), {}},
                                 {"c", line("c", "x", "y", false), {{"nope", "x"}}},
                                 {"d", nullptr, {}}});
  ASSERT_FALSE(s.ok());
  std::vector<std::string> codes;
  for (const Problem& p : s.problems()) codes.emplace_back(code_name(p.code));
  EXPECT_EQ(codes, (std::vector<std::string>{"name_duplicate", "signal_unknown",
                                             "rule_unknown_variable", "missing_field"}));
}

}  // namespace
}  // namespace vireo::fuzzy
