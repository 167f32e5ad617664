// Bad input never crashes a reader: every controller reader's bounds (docs/fuzzy.md "Limits"),
// each with the exact problem it reports beyond them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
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

// ---- FIS counts (cast to int unchecked; NumInputs=1e9 made a billion problem records) ---------

// Line 4 is NumInputs, 5 NumOutputs, 12 [Input1], 15 NumMFs of Input1, 23 the rule.
const std::string kFis =
    "[System]\nName='s'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=1\nAndMethod='min'\n"
    "OrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n"
    "[Input1]\nName='x'\nRange=[0 1]\nNumMFs=1\nMF1='a':'trimf',[0 0 1]\n"
    "[Output1]\nName='y'\nRange=[0 1]\nNumMFs=1\nMF1='b':'trimf',[0 1 1]\n"
    "[Rules]\n1, 1 (1) : 1\n";

std::string fis_with(const std::string& from, const std::string& to) {
  std::string text = kFis;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Limits, FisBaseFileReads) {
  ASSERT_TRUE(from_fis(kFis).ok());
}

TEST(Limits, FisCountsAreIntegersWithinTheEngineLimits) {
  EXPECT_EQ(refusal(from_fis(fis_with("NumInputs=1", "NumInputs=1e9"))),
            "line 4: [System] NumInputs=1e9: expected an integer 0..16 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumInputs=1", "NumInputs=2147483647"))),
            "line 4: [System] NumInputs=2147483647: expected an integer 0..16 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumInputs=1", "NumInputs=1e10"))),
            "line 4: [System] NumInputs=1e10: expected an integer 0..16 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumInputs=1", "NumInputs=17"))),
            "line 4: [System] NumInputs=17: expected an integer 0..16 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumInputs=1", "NumInputs=-1"))),
            "line 4: [System] NumInputs=-1: expected an integer 0..16 [syntax]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumInputs=1", "NumInputs=nan"))),
            "line 4: [System] NumInputs=nan: expected an integer 0..16 [syntax]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumOutputs=1", "NumOutputs=9"))),
            "line 5: [System] NumOutputs=9: expected an integer 0..8 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumRules=1", "NumRules=1e9"))),
            "line 6: [System] NumRules=1e9: expected an integer 0..512 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumMFs=1\nMF1='a'", "NumMFs=1e10\nMF1='a'"))),
            "line 15: [Input1] NumMFs=1e10: expected an integer 0..32 [limit_exceeded]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("NumMFs=1\nMF1='a'", "NumMFs=-1\nMF1='a'"))),
            "line 15: [Input1] NumMFs=-1: expected an integer 0..32 [syntax]\n");
}

TEST(Limits, FisSectionNumbersAreWithinTheEngineLimits) {
  EXPECT_EQ(refusal(from_fis(fis_with("[Input1]", "[Inputnan]"))),
            "line 12: section [Inputnan]: expected [Input1] .. [Input16] [syntax]\n"
            "[Input1]: NumInputs is 1 [missing_field]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("[Input1]", "[Input99999999999]"))),
            "line 12: section [Input99999999999]: expected [Input1] .. [Input16] "
            "[limit_exceeded]\n"
            "[Input1]: NumInputs is 1 [missing_field]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("[Output1]", "[Output1e300]"))),
            "line 17: section [Output1e300]: expected [Output1] .. [Output8] [limit_exceeded]\n"
            "[Output1]: NumOutputs is 1 [missing_field]\n");
}

TEST(Limits, FisRuleIndicesBeyondAnyTermAreUnknownTerms) {
  EXPECT_EQ(refusal(from_fis(fis_with("1, 1 (1)", "1e300, 1 (1)"))),
            "line 23: input 1 has no MF 1e+300 [rule_unknown_term]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("1, 1 (1)", "-inf, 1 (1)"))),
            "line 23: input 1 has no MF inf [rule_unknown_term]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("1, 1 (1)", "1, 4294967297 (1)"))),
            "line 23: output 1 has no MF 4294967297 [rule_unknown_term]\n");
}

// ---- Invalid UTF-8 (vireo-fuzzy convert threw from the JSON writer) --------------------------

const std::string kFll =
    "Engine: e\n  description: plain\nInputVariable: x\n  range: 0 1\n  lock-range: true\n"
    "  term: a Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 100\n"
    "  term: b Triangle 0 0.5 1\nRuleBlock: r\n  rule: if x is a then y is b\n";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Limits, FllRefusesInvalidUtf8NamingTheKeyAndOffset) {
  // Latin-1 "café": the E9 byte is at offset 28 (line 2 starts at 10).
  EXPECT_EQ(refusal(from_fll(with(kFll, "plain", "caf\xE9"))),
            "line 2: description: invalid UTF-8 at byte offset 28 (0xE9) [syntax]\n");
  EXPECT_EQ(refusal(from_fll(with(kFll, "plain", "\xC0\xAF"))),  // an overlong '/'
            "line 2: description: invalid UTF-8 at byte offset 25 (0xC0) [syntax]\n");
  EXPECT_EQ(refusal(from_fll(with(kFll, "plain", "\xED\xA0\x80"))),  // a surrogate
            "line 2: description: invalid UTF-8 at byte offset 25 (0xED) [syntax]\n");
  EXPECT_EQ(refusal(from_fll(with(kFll, "plain", "\xF4\x90\x80\x80"))),  // above U+10FFFF
            "line 2: description: invalid UTF-8 at byte offset 25 (0xF4) [syntax]\n");
  EXPECT_EQ(refusal(from_fll(with(kFll, "plain", "cut \xE2\x82"))),  // cut off at the line end
            "line 2: description: invalid UTF-8 at byte offset 29 (0xE2) [syntax]\n");
  EXPECT_EQ(refusal(from_fll(with(kFll, "description", "descr\xFFiption"))),  // in the key
            "line 2: invalid UTF-8 at byte offset 17 (0xFF) [syntax]\n");
}

TEST(Limits, FisRefusesInvalidUtf8NamingTheSectionKeyAndOffset) {
  EXPECT_EQ(refusal(from_fis(fis_with("Name='s'", "Name='caf\xE9'"))),
            "line 2: [System] Name: invalid UTF-8 at byte offset 18 (0xE9) [syntax]\n");
  EXPECT_EQ(refusal(from_fis(fis_with("MF1='a'", "MF1='\xE9'"))),
            "line 16: [Input1] MF1: invalid UTF-8 at byte offset 200 (0xE9) [syntax]\n"
            "line 12: NumMFs is 1 but there are 0 MF lines [syntax]\n");
}

TEST(Limits, ValidUtf8IsReadAndWrittenToJson) {
  // é (2 bytes), € (3 bytes), U+1F681 helicopter (4 bytes); a Latin-1 comment is dropped.
  const std::string text = with(kFll, "plain", "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x81 # \xE9");
  const auto fll = from_fll(text);
  ASSERT_TRUE(fll.ok()) << refusal(fll);
  EXPECT_EQ(fll->definition.description, "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x81");
  const auto back = from_json(to_json(fll->definition));
  ASSERT_TRUE(back.ok()) << refusal(back);
  EXPECT_EQ(back->description, fll->definition.description);
}

TEST(Limits, JsonRefusesInvalidUtf8WithoutQuotingTheBadBytes) {
  // nlohmann::json's own message quoted the bad byte, so the problem could not be logged as JSON.
  EXPECT_EQ(refusal(from_json("{\"schema_version\": 1,\n \"description\": \"caf\xE9\"}")),
            "line 2: invalid UTF-8 at byte offset 42 (0xE9) [syntax]\n");
}

// ---- JSON integers (narrowed unchecked: "count": 4294967299 read as 3) ------------------------

std::string pan_with_layout(const std::string& layout) {
  return R"({"schema_version": 1, "name": "p", "version": 1,
    "inputs": [{"name": "x", "range": [-1, 1], "layout": )" +
         layout + R"(}],
    "outputs": [{"name": "y", "range": [0, 1], "terms": [{"name": "b", "shape": "triangle",
                 "params": [0, 0.5, 1]}]}],
    "rules": ["if x is ZE then y is b"]})";
}

TEST(Limits, JsonIntegersAreRangeCheckedBeforeNarrowing) {
  ASSERT_TRUE(from_json(pan_with_layout(R"({"count": 3})")).ok());
  EXPECT_EQ(refusal(from_json(pan_with_layout(R"({"count": 4294967299})"))),
            "inputs[0].layout.count: needs an integer from -2147483648 to 2147483647, got "
            "4294967299 [wrong_type]\n");
  EXPECT_EQ(refusal(from_json(pan_with_layout(R"({"count": 3, "sector_terms": -4294967295})"))),
            "inputs[0].layout.sector_terms: needs an integer from -2147483648 to 2147483647, got "
            "-4294967295 [wrong_type]\n");
  EXPECT_EQ(refusal(from_json(R"({"schema_version": 18446744073709551615})")),
            "schema_version: needs an integer from -9223372036854775808 to 9223372036854775807, "
            "got 18446744073709551615 [wrong_type]\n"
            "name: required [missing_field]\nversion: required [missing_field]\n"
            "inputs: required [missing_field]\noutputs: required [missing_field]\n");
  // The version is 64-bit unsigned: its whole range reads; negative numbers do not.
  std::string text = pan_with_layout(R"({"count": 3})");
  const auto top = from_json(with(text, "\"version\": 1", "\"version\": 18446744073709551615"));
  ASSERT_TRUE(top.ok()) << refusal(top);
  EXPECT_EQ(top->version, 18446744073709551615u);
  EXPECT_EQ(refusal(from_json(with(text, "\"version\": 1", "\"version\": -1"))),
            "version: needs a non-negative integer, got -1 [wrong_type]\n");
}

// A number beyond a double was nlohmann's out_of_range.406, which escaped from_json (found by
// vireo-fuzz-json).
TEST(Limits, JsonNumberBeyondADoubleIsASyntaxProblem) {
  std::string text = pan_with_layout(R"({"count": 3})");
  EXPECT_EQ(refusal(from_json(with(text, "\"version\": 1", "\"version\": 1e99999"))),
            "number overflow parsing '1e99999' [syntax]\n");
}

// ---- File size ---------------------------------------------------------------------------------

TEST(Limits, ReadFileRefusesMoreThanOneMiB) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vireo_fuzzy_limits_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // A valid controller padded with spaces to exactly the bound reads; one byte more does not.
  std::string text = pan_with_layout(R"({"count": 3})");
  text.resize(kMaxFileBytes, ' ');
  std::ofstream(dir / "max.json", std::ios::binary) << text;
  EXPECT_TRUE(read_file(dir / "max.json").ok());
  std::ofstream(dir / "big.json", std::ios::binary) << text << ' ';
  EXPECT_EQ(refusal(read_file(dir / "big.json")),
            (dir / "big.json").string() +
                ": more than 1048576 bytes: a controller file is at most 1 MiB [limit_exceeded]\n");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vireo::fuzzy_io
