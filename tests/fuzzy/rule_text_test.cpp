// Rules as text: fuzzylite's language, parsed and written back.
#include <gtest/gtest.h>

#include "fuzzy/rule_text.h"

namespace vireo::fuzzy {
namespace {

TEST(ParseRule, SimpleConjunction) {
  const auto r = parse_rule("if err_px is NB and derr_px is ZE then move_cnt is NB");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->antecedent, Expr::all_of({Expr::is("err_px", "NB"), Expr::is("derr_px", "ZE")}));
  ASSERT_EQ(r->conclusions.size(), 1u);
  EXPECT_EQ(r->conclusions[0].variable, "move_cnt");
  EXPECT_EQ(r->conclusions[0].term, "NB");
  EXPECT_EQ(r->weight, 1.0);
}

TEST(ParseRule, AndBindsTighterThanOrAndParenthesesGroup) {
  const auto r = parse_rule("if a is x or b is y and c is z then o is t");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->antecedent, Expr::any_of({Expr::is("a", "x"),
                                         Expr::all_of({Expr::is("b", "y"), Expr::is("c", "z")})}));
  const auto g = parse_rule("if (a is x or b is y) and c is z then o is t");
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->antecedent, Expr::all_of({Expr::any_of({Expr::is("a", "x"), Expr::is("b", "y")}),
                                         Expr::is("c", "z")}));
}

TEST(ParseRule, NegationWeightAndSeveralConclusions) {
  const auto r =
      parse_rule("if a is not x and not (b is y or c is z) then o is t and p is u with 0.25");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->antecedent,
            Expr::all_of({Expr::negation(Expr::is("a", "x")),
                          Expr::negation(Expr::any_of({Expr::is("b", "y"), Expr::is("c", "z")}))}));
  ASSERT_EQ(r->conclusions.size(), 2u);
  EXPECT_EQ(r->conclusions[1].variable, "p");
  EXPECT_EQ(r->weight, 0.25);
  EXPECT_EQ(parse_rule("if not a is x then o is t")->antecedent,
            Expr::negation(Expr::is("a", "x")));
}

TEST(ParseRule, ErrorsNameTheColumn) {
  auto message = [](const char* text) {
    const auto r = parse_rule(text);
    EXPECT_FALSE(r.ok()) << text;
    if (r.ok()) return std::string();
    EXPECT_EQ(r.problems().front().code, ProblemCode::syntax);
    return r.problems().front().message;
  };
  EXPECT_EQ(message("when a is x then o is t"), "column 1: a rule starts with 'if'");
  EXPECT_EQ(message("if a x then o is t"), "column 6: expected 'is' after 'a'");
  EXPECT_EQ(message("if a is x then o is"), "column 20: expected a term name, got 'end of rule'");
  EXPECT_EQ(message("if (a is x then o is t"), "column 12: expected ')'");
  EXPECT_EQ(message("if a is x then o is t with w"), "column 28: expected a weight after 'with'");
  EXPECT_EQ(message("if a is x then o is t extra"), "column 23: unexpected 'extra'");
  EXPECT_EQ(message("if a is and then o is t"), "column 9: expected a term name, got 'and'");
}

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

/// The one problem of a rule that must not parse, as "code: message".
std::string refusal(const std::string& text) {
  const auto r = parse_rule(text);
  EXPECT_FALSE(r.ok());
  if (r.ok()) return {};
  EXPECT_EQ(r.problems().size(), 1u);
  return std::string(code_name(r.problems().front().code)) + ": " + r.problems().front().message;
}

TEST(ParseRule, NestingBeyond64IsRefusedNotRecursedInto) {
  // 100,000 levels overflowed the stack of the recursive parser (and of the Expr destructor).
  constexpr int kDeep = 100'000;
  EXPECT_EQ(refusal("if " + repeat("(", kDeep) + "x is a" + repeat(")", kDeep) + " then y is b"),
            "limit_exceeded: column 68: nested 65 deep, at most 64");  // the 65th '('
  EXPECT_EQ(refusal("if " + repeat("not ", kDeep) + "x is a then y is b"),
            "limit_exceeded: column 260: nested 65 deep, at most 64");
  EXPECT_EQ(refusal("if x is " + repeat("not ", kDeep) + "a then y is b"),
            "limit_exceeded: column 265: nested 65 deep, at most 64");
  // Parentheses and both kinds of 'not' count together.
  EXPECT_EQ(refusal("if " + repeat("(not ", 32) + "x is not a" + repeat(")", 32) + " then y is b"),
            "limit_exceeded: column 169: nested 65 deep, at most 64");
}

TEST(ParseRule, NestingOf64IsRead) {
  const auto parens = parse_rule("if " + repeat("(", 64) + "x is a" + repeat(")", 64) + " and " +
                                 repeat("(", 64) + "z is c" + repeat(")", 64) + " then y is b");
  ASSERT_TRUE(parens.ok()) << parens.problems().front().message;
  EXPECT_EQ(parens->antecedent, Expr::all_of({Expr::is("x", "a"), Expr::is("z", "c")}));
  const auto nots =
      parse_rule("if " + repeat("not ", 32) + "x is " + repeat("not ", 32) + "a then y is b");
  ASSERT_TRUE(nots.ok()) << nots.problems().front().message;
  int depth = 0;
  for (const Expr* e = &nots->antecedent; e->kind == Expr::Kind::negation; e = &e->operands[0]) {
    ++depth;
  }
  EXPECT_EQ(depth, 64);
}

// What the parser reads, the formatter writes back within the nesting bound: a chain of 'not's
// is written without parentheses (vireo-fuzz-rule found 'not (not (...))', twice as deep).
TEST(FormatRule, NegationsAreWrittenWithoutParenthesesSoTheTextNestsNoDeeper) {
  const auto three = parse_rule("if not not not x is a then y is b");
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(format_rule(*three), "if not not x is not a then y is b");
  const auto deepest =
      parse_rule("if " + repeat("not ", 32) + "x is " + repeat("not ", 32) + "a then y is b");
  ASSERT_TRUE(deepest.ok());
  const std::string text = format_rule(*deepest);
  const auto again = parse_rule(text);
  ASSERT_TRUE(again.ok()) << again.problems().front().message;
  EXPECT_EQ(format_rule(*again), text);
  EXPECT_EQ(again->antecedent, deepest->antecedent);
}

TEST(FormatRule, WritesCanonicalTextThatReadsBack) {
  for (const char* text : {
           "if err_px is NB and derr_px is ZE then move_cnt is NB",
           "if a is x or (b is y and c is z) then o is t",
           "if (a is x or b is y) and c is not z then o is t and p is u with 0.5",
           "if not (a is x and b is y) then o is t",
           "if a is x then o is t with 0.125",
       }) {
    const auto r = parse_rule(text);
    ASSERT_TRUE(r.ok()) << text;
    EXPECT_EQ(format_rule(*r), text);
    EXPECT_EQ(*parse_rule(format_rule(*r)), *r);
  }
  // "not x is T" is written the fuzzylite way.
  EXPECT_EQ(format_rule(*parse_rule("if not a is x then o is t")), "if a is not x then o is t");
}

TEST(Names, IdentifiersThatAreNotKeywords) {
  EXPECT_TRUE(is_valid_name("err_u_px"));
  EXPECT_TRUE(is_valid_name("pan.cnt"));
  EXPECT_TRUE(is_valid_name("_x1"));
  EXPECT_FALSE(is_valid_name(""));
  EXPECT_FALSE(is_valid_name("1x"));
  EXPECT_FALSE(is_valid_name("err px"));
  EXPECT_FALSE(is_valid_name("then"));
  EXPECT_FALSE(is_valid_name("not"));
}

TEST(FormatNumber, ShortestTextThatReadsBack) {
  EXPECT_EQ(format_number(0.5), "0.5");
  EXPECT_EQ(format_number(-320), "-320");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
}

}  // namespace
}  // namespace vireo::fuzzy
