/// @file
/// What is wrong with a controller definition or a controller file: one problem type for the
/// engine's validation and for the file readers, each with a code, the field and a reason
/// ("inputs[0].terms[2].params: term 'NS': triangle needs a <= b <= c, got 10, 0, 20").
#pragma once

#include <cassert>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/result.h"

namespace vireo::fuzzy {

/// Every kind of problem, named. `code_name()` gives the snake_case name used in reports.
enum class ProblemCode : std::uint8_t {
  // Files and text (reported by fuzzy_io and by the rule parser).
  syntax,               ///< text that does not parse (JSON, FLL, FIS, a rule)
  missing_field,        ///< a required field is absent
  unknown_field,        ///< a field this schema does not have (a typo, or a newer file)
  wrong_type,           ///< a field of the wrong JSON type
  schema_version,       ///< missing or newer than this build understands
  unsupported_feature,  ///< a feature of another tool that Vireo lacks (named in the message)
  // Definitions.
  no_inputs,
  no_outputs,
  limit_exceeded,  ///< more inputs, outputs, terms or rules than the engine's fixed limits
  name_invalid,    ///< empty, not an identifier, or a rule keyword
  name_duplicate,
  range_invalid,  ///< min >= max or not finite
  no_terms,
  layout_and_terms,  ///< a variable gives both a layout and explicit terms
  layout_invalid,
  shape_unknown,
  term_param_count,
  term_param_not_finite,
  term_params_not_ordered,
  term_param_outside_range,  ///< Strictness::strict: a vertex, mean, centre, ... beyond the range
  term_outside_range,        ///< a term that is 0 over its variable's whole range: never true
  term_param_not_positive,
  singleton_mixed,                    ///< singleton output terms mixed with other shapes
  weighted_average_needs_singletons,  ///< weighted average over non-singleton output terms
  unsupported_combination,            ///< operators and terms the engine cannot defuzzify exactly
  default_value_invalid,
  rule_empty,  ///< a rule without antecedent or conclusion, or an empty AND/OR/NOT
  rule_unknown_variable,
  rule_unknown_term,
  rule_wrong_role,  ///< an output in an antecedent or an input in a conclusion
  rule_weight_invalid,
  table_unknown_variable,
  table_same_input,
  table_incomplete,
  table_unknown_term,
  no_rules,
  output_unused,      ///< no rule concludes anything about an output
  version_not_newer,  ///< ControllerSlot::install of a version not above the installed ones
  version_unknown,    ///< ControllerSlot::rollback to a version it does not hold
  signal_unknown,     ///< System: a stage input bound to no external or earlier output
};

inline constexpr int kProblemCodeCount = static_cast<int>(ProblemCode::signal_unknown) + 1;

std::string_view code_name(ProblemCode code);

struct Problem {
  ProblemCode code;
  std::string field;    ///< where: "inputs[0].terms[2].params", "rules[4]", "table.cells[3]"
  std::string message;  ///< why, in one line, naming the term or the feature
};

using Problems = std::vector<Problem>;

/// "field: message [code]".
std::string to_string(const Problem& problem);

/// A value or the problems that prevented it (never both, never an empty list of problems):
/// base::Result<T, Problems>, plus what the engine's callers need on top of it, a Result made
/// from one Problem and `problems()` for `error()`.
template <class T>
class Result : public base::Result<T, Problems> {
  using Base = base::Result<T, Problems>;

 public:
  Result(T value) : Base(std::move(value)) {}              // NOLINT: implicit by design
  Result(Problems problems) : Base(std::move(problems)) {  // NOLINT
    assert(!this->error().empty());
  }
  Result(Problem problem) : Base(Problems{std::move(problem)}) {}  // NOLINT
  /// Precondition: !ok().
  const Problems& problems() const { return this->error(); }
};

}  // namespace vireo::fuzzy
