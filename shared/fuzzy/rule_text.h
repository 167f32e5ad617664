/// @file
/// Rules as text, in fuzzylite's rule language with one extension (NOT over a parenthesised
/// expression):
///
///     if err_px is NB and (derr_px is NS or derr_px is not ZE) then move_cnt is NB with 0.5
///
/// `and` binds tighter than `or`; `x is not T` and `not x is T` are the same; `with W` (W in [0,
/// 1]) weights the rule; several conclusions are joined with `and`. Names are identifiers
/// ([A-Za-z_][A-Za-z0-9_.]*) other than the keywords if, then, is, and, or, not, with.
#pragma once

#include <string>
#include <string_view>

#include "fuzzy/definition.h"
#include "fuzzy/problem.h"

namespace vireo::fuzzy {

bool is_keyword(std::string_view word);
/// A name the rule language can spell: an identifier that is not a keyword.
bool is_valid_name(std::string_view name);

/// How deep a rule may nest: every 'not' and every '(' around a proposition counts one ("not (a
/// is x or b is y)" is 2 deep, "a is not not x" 2, "a is x" 0). Four times the engine's
/// kMaxRuleDepth, so the validator, with its own message, refuses the rules the engine cannot run;
/// small enough that parsing, formatting, validating and destroying a rule recurse a few KiB deep
/// at most, on any thread: rules reach the parser from files and, on the agent's I/O thread, from
/// the link.
inline constexpr int kMaxRuleNesting = 64;

/// The rule, or one problem (field empty, message naming the column): `syntax`, or
/// `limit_exceeded` for a rule nested deeper than kMaxRuleNesting ("column 68: nested 65 deep,
/// at most 64"), found before the parser recurses any deeper.
Result<Rule> parse_rule(std::string_view text);

/// The canonical text of a rule (parse_rule(format_rule(r)) == r for rules in canonical form:
/// AND / OR nodes not directly nested in a node of the same kind).
std::string format_rule(const Rule& rule);
std::string format_expr(const Expr& expr);

/// The shortest text that reads back to exactly `value` ("0.5", "-320", "nan").
std::string format_number(double value);

}  // namespace vireo::fuzzy
