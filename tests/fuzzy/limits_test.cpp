// Bad input never crashes a reader: every controller reader's bounds (docs/fuzzy.md "Limits"),
// each with the exact problem it reports beyond them.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "fuzzy_io/formats.h"

namespace vireo::fuzzy_io {
namespace {

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

/// Every problem of a refused read, one "field: message [code]" a line.
template <class R>
std::string refusal(const R& r) {
  EXPECT_FALSE(r.ok());
  if (r.ok()) return {};
  std::string out;
  for (const Problem& p : r.problems()) out += fuzzy::to_string(p) + "\n";
  return out;
}

// ---- Rules nested too deep (the recursive rule parser overflowed the stack) -----------------

const std::string kDeepRule =
    "if " + repeat("(", 100'000) + "x is a" + repeat(")", 100'000) + " then y is b";

TEST(Limits, JsonRuleNestedTooDeepIsAProblemOfThatRule) {
  const std::string text = R"({"schema_version": 1, "name": "deep", "version": 1,
    "inputs": [{"name": "x", "range": [0, 1], "terms": [{"name": "a", "shape": "triangle",
                "params": [0, 0.5, 1]}]}],
    "outputs": [{"name": "y", "range": [0, 1], "terms": [{"name": "b", "shape": "triangle",
                 "params": [0, 0.5, 1]}]}],
    "rules": ["if x is a then y is b", ")" +
                           kDeepRule + "\"]}";
  EXPECT_EQ(refusal(from_json(text)),
            "rules[1]: column 68: nested 65 deep, at most 64 [limit_exceeded]\n");
}

TEST(Limits, FllRuleNestedTooDeepIsAProblemOfItsLine) {
  const std::string text =
      "Engine: e\nInputVariable: x\n  range: 0 1\n  lock-range: true\n  term: a Triangle 0 0.5 1\n"
      "OutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 100\n  term: b Triangle 0 0.5 1\n"
      "RuleBlock: r\n  rule: " +
      kDeepRule + "\n";
  EXPECT_EQ(refusal(from_fll(text)),
            "line 11: column 68: nested 65 deep, at most 64 [limit_exceeded]\n");
}

}  // namespace
}  // namespace vireo::fuzzy_io
