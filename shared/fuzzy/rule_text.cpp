#include "fuzzy/rule_text.h"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

#include "fuzzy/validate.h"
#include "text/number.h"

namespace vireo::fuzzy {

// A rule the parser refuses for nesting could never run anyway; the validator, not the parser,
// explains the engine's own (smaller) depth limit.
static_assert(kMaxRuleNesting >= kMaxRuleDepth);

namespace {

constexpr std::array<std::string_view, 7> kKeywords = {"if", "then", "is",  "and",
                                                       "or", "not",  "with"};

bool ident_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}
bool ident_char(char c) {
  return ident_start(c) || (c >= '0' && c <= '9') || c == '.';
}

struct Token {
  enum class Kind { word, number, open, close, end } kind;
  std::string_view text;
  std::size_t column;  // 1-based
};

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) { advance(); }

  Result<Rule> rule() {
    Rule r;
    if (!keyword("if")) return fail("a rule starts with 'if'");
    auto antecedent = or_expr();
    if (!antecedent) return *error_;
    r.antecedent = std::move(*antecedent);
    if (!keyword("then")) return fail("expected 'and', 'or' or 'then'");
    do {
      auto c = conclusion();
      if (!c) return *error_;
      r.conclusions.push_back(std::move(*c));
    } while (keyword("and"));
    if (keyword("with")) {
      if (tok_.kind != Token::Kind::number) return fail("expected a weight after 'with'");
      const auto w = vireo::text::parse_double(tok_.text);
      if (!w) return fail(std::string("bad weight '") + std::string(tok_.text) + "'");
      r.weight = *w;
      advance();
    }
    if (tok_.kind != Token::Kind::end)
      return fail(std::string("unexpected '") + std::string(tok_.text) + "'");
    return r;
  }

 private:
  Problem problem(std::string message) const {
    return {ProblemCode::syntax, "",
            std::string("column ") + std::to_string(tok_.column) + ": " + std::move(message)};
  }
  Problem fail(std::string message) {
    error_ = problem(std::move(message));
    return *error_;
  }

  void advance() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const std::size_t start = pos_;
    if (pos_ >= text_.size()) {
      tok_ = {Token::Kind::end, "end of rule", start + 1};
      return;
    }
    const char c = text_[pos_];
    if (c == '(' || c == ')') {
      ++pos_;
      tok_ = {c == '(' ? Token::Kind::open : Token::Kind::close, text_.substr(start, 1), start + 1};
      return;
    }
    if (ident_start(c)) {
      while (pos_ < text_.size() && ident_char(text_[pos_])) ++pos_;
      tok_ = {Token::Kind::word, text_.substr(start, pos_ - start), start + 1};
      return;
    }
    // Numbers (weights) and anything else up to the next separator.
    while (pos_ < text_.size() && text_[pos_] != ' ' && text_[pos_] != '\t' && text_[pos_] != '(' &&
           text_[pos_] != ')') {
      ++pos_;
    }
    const bool numeric = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+';
    tok_ = {numeric ? Token::Kind::number : Token::Kind::word, text_.substr(start, pos_ - start),
            start + 1};
  }

  bool keyword(std::string_view k) {
    if (tok_.kind == Token::Kind::word && tok_.text == k) {
      advance();
      return true;
    }
    return false;
  }

  std::optional<std::string> name(const char* what) {
    if (tok_.kind != Token::Kind::word || !is_valid_name(tok_.text)) {
      fail(std::string("expected ") + what + ", got '" + std::string(tok_.text) + "'");
      return std::nullopt;
    }
    std::string n(tok_.text);
    advance();
    return n;
  }

  std::optional<Expr> or_expr() {
    std::vector<Expr> ops;
    do {
      auto e = and_expr();
      if (!e) return std::nullopt;
      ops.push_back(std::move(*e));
    } while (keyword("or"));
    if (ops.size() == 1) return std::move(ops.front());
    return Expr::any_of(std::move(ops));
  }

  std::optional<Expr> and_expr() {
    std::vector<Expr> ops;
    for (;;) {
      auto e = unary();
      if (!e) return std::nullopt;
      ops.push_back(std::move(*e));
      // 'and' continues the antecedent, unless it is the 'then ... and ...' of conclusions,
      // which cannot occur here: conclusions come after 'then'.
      if (!keyword("and")) break;
    }
    if (ops.size() == 1) return std::move(ops.front());
    return Expr::all_of(std::move(ops));
  }

  bool at_word(std::string_view k) const {
    return tok_.kind == Token::Kind::word && tok_.text == k;
  }

  /// Enters one level of nesting at the current token (a 'not' or a '('), or fails naming it.
  /// The bound keeps this parser's recursion, and the recursion of everything that walks or
  /// destroys the Expr tree it builds, shallow on any thread's stack.
  bool nest() {
    if (++depth_ <= kMaxRuleNesting) return true;
    fail(std::string("nested ") + std::to_string(depth_) + " deep, at most " +
         std::to_string(kMaxRuleNesting));
    error_->code = ProblemCode::limit_exceeded;
    return false;
  }

  std::optional<Expr> unary() {
    if (at_word("not")) {
      if (!nest()) return std::nullopt;
      advance();
      auto e = unary();
      --depth_;
      if (!e) return std::nullopt;
      return Expr::negation(std::move(*e));
    }
    if (tok_.kind == Token::Kind::open) {
      if (!nest()) return std::nullopt;
      advance();
      auto e = or_expr();
      --depth_;
      if (!e) return std::nullopt;
      if (tok_.kind != Token::Kind::close) {
        fail("expected ')'");
        return std::nullopt;
      }
      advance();
      return e;
    }
    auto variable = name("a variable name");
    if (!variable) return std::nullopt;
    if (!keyword("is")) {
      fail(std::string("expected 'is' after '") + *variable + "'");
      return std::nullopt;
    }
    // 'x is not not T' nests like 'not not x is T'.
    int negations = 0;
    for (; at_word("not"); ++negations) {
      if (!nest()) return std::nullopt;
      advance();
    }
    depth_ -= negations;
    auto term = name("a term name");
    if (!term) return std::nullopt;
    Expr e = Expr::is(std::move(*variable), std::move(*term));
    for (int i = 0; i < negations; ++i) e = Expr::negation(std::move(e));
    return e;
  }

  std::optional<Conclusion> conclusion() {
    auto variable = name("an output variable name");
    if (!variable) return std::nullopt;
    if (!keyword("is")) {
      fail(std::string("expected 'is' after '") + *variable + "'");
      return std::nullopt;
    }
    auto term = name("a term name");
    if (!term) return std::nullopt;
    return Conclusion{std::move(*variable), std::move(*term)};
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  Token tok_{Token::Kind::end, "", 0};
  std::optional<Problem> error_;
  int depth_ = 0;  // 'not's and '('s around the current token
};

std::string operand_text(const Expr& e) {
  const bool compound = e.kind == Expr::Kind::all_of || e.kind == Expr::Kind::any_of;
  return compound ? std::string("(") + format_expr(e) + ")" : format_expr(e);
}

}  // namespace

bool is_keyword(std::string_view word) {
  for (std::string_view k : kKeywords) {
    if (k == word) return true;
  }
  return false;
}

bool is_valid_name(std::string_view name) {
  if (name.empty() || !ident_start(name.front())) return false;
  for (char c : name) {
    if (!ident_char(c)) return false;
  }
  return !is_keyword(name);
}

Result<Rule> parse_rule(std::string_view text) {
  return Parser(text).rule();
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";  // also -0
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::string format_expr(const Expr& e) {
  switch (e.kind) {
    case Expr::Kind::is:
      return e.variable + " is " + e.term;
    case Expr::Kind::negation: {
      if (e.operands.empty()) return "not ()";
      const Expr& inner = e.operands.front();
      if (inner.kind == Expr::Kind::is) return inner.variable + " is not " + inner.term;
      // 'not' binds tighter than 'and'/'or', so a negation needs no parentheses; adding them
      // would nest the text deeper than the rule (kMaxRuleNesting counts both).
      if (inner.kind == Expr::Kind::negation) return "not " + format_expr(inner);
      return std::string("not (") + format_expr(inner) + ")";
    }
    case Expr::Kind::all_of:
    case Expr::Kind::any_of: {
      const char* join = e.kind == Expr::Kind::all_of ? " and " : " or ";
      std::string s;
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        if (i) s += join;
        s += operand_text(e.operands[i]);
      }
      return s;
    }
  }
  return {};
}

std::string format_rule(const Rule& rule) {
  std::string s = std::string("if ") + format_expr(rule.antecedent) + " then ";
  for (std::size_t i = 0; i < rule.conclusions.size(); ++i) {
    if (i) s += " and ";
    s += rule.conclusions[i].variable + " is " + rule.conclusions[i].term;
  }
  if (rule.weight != 1.0) s += std::string(" with ") + format_number(rule.weight);
  return s;
}

}  // namespace vireo::fuzzy
