/// @file
/// A fuzzy controller as data: variables with ranges and terms (or a term layout), operators,
/// defuzzifiers, rules as a table or as IF-THEN rules, a version. This is what files hold and what
/// an editor changes; `Controller::compile()` validates it and turns it into something fast.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy/layout.h"
#include "fuzzy/terms.h"

namespace vireo::fuzzy {

enum class AndOp : std::uint8_t { min, product };
enum class OrOp : std::uint8_t { max, probabilistic_sum };  ///< probabilistic: a + b - a b
enum class Implication : std::uint8_t { min, product };
enum class Aggregation : std::uint8_t { max, bounded_sum };  ///< bounded: min(1, a + b)
enum class Defuzzifier : std::uint8_t {
  centroid,             ///< exact for piecewise-linear aggregates
  bisector,             ///< exact for piecewise-linear aggregates
  mean_of_maximum,      ///< mean of the set where the aggregate is highest (its centroid)
  smallest_of_maximum,  ///< smallest x where the aggregate is highest
  largest_of_maximum,   ///< largest x where the aggregate is highest
  weighted_average,     ///< Sugeno: sum(w z) / sum(w) over fired rules, singleton terms
};

std::string_view name_of(AndOp op);
std::string_view name_of(OrOp op);
std::string_view name_of(Implication op);
std::string_view name_of(Aggregation op);
std::string_view name_of(Defuzzifier d);
std::optional<AndOp> and_op_from_name(std::string_view name);
std::optional<OrOp> or_op_from_name(std::string_view name);
std::optional<Implication> implication_from_name(std::string_view name);
std::optional<Aggregation> aggregation_from_name(std::string_view name);
std::optional<Defuzzifier> defuzzifier_from_name(std::string_view name);

struct Operators {
  AndOp and_op = AndOp::min;
  OrOp or_op = OrOp::max;
  Implication implication = Implication::min;
  Aggregation aggregation = Aggregation::max;
  bool operator==(const Operators&) const = default;
};

struct Term {
  std::string name;
  Shape shape = Shape::triangle;
  std::vector<double> params;  ///< param_count(shape) values, in the order of param_names(shape)
  bool operator==(const Term&) const = default;
};

struct Variable {
  std::string name;         ///< an identifier; carries the unit by convention: "err_px"
  std::string unit;         ///< informative: "px", "px/frame", "count", "rad"
  std::string description;  ///< informative
  double min = 0.0;
  double max = 1.0;
  /// When set, the terms are generated from it (see layout.h) and `terms` must be empty.
  std::optional<Layout> layout;
  std::vector<Term> terms;
  bool operator==(const Variable&) const = default;
};

struct OutputVariable : Variable {
  Defuzzifier defuzzifier = Defuzzifier::centroid;
  /// The value when no rule fires (NaN unless set).
  double default_value = std::numeric_limits<double>::quiet_NaN();
  bool operator==(const OutputVariable& o) const {
    return Variable::operator==(o) && defuzzifier == o.defuzzifier &&
           (default_value == o.default_value ||
            (default_value != default_value && o.default_value != o.default_value));
  }
};

/// An antecedent: `variable is term`, or AND / OR over two or more operands, or NOT over one.
struct Expr {
  enum class Kind : std::uint8_t { is, all_of, any_of, negation };
  Kind kind = Kind::is;
  std::string variable;        ///< kind == is
  std::string term;            ///< kind == is
  std::vector<Expr> operands;  ///< all_of / any_of: two or more; negation: one

  static Expr is(std::string variable, std::string term);
  static Expr all_of(std::vector<Expr> operands);
  static Expr any_of(std::vector<Expr> operands);
  static Expr negation(Expr operand);
  bool operator==(const Expr&) const = default;
};

struct Conclusion {
  std::string variable;
  std::string term;
  bool operator==(const Conclusion&) const = default;
};

/// IF antecedent THEN conclusions, its firing degree multiplied by `weight` (in [0, 1]).
struct Rule {
  Expr antecedent;
  std::vector<Conclusion> conclusions;
  double weight = 1.0;
  bool operator==(const Rule&) const = default;
};

/// The full rule table over two inputs: cells[r][c] names the output term concluded when the row
/// input is its r-th term and the column input its c-th term. Every cell must be filled.
struct Table {
  std::string rows;     ///< an input variable
  std::string columns;  ///< another input variable
  std::string output;   ///< an output variable
  std::vector<std::vector<std::string>> cells;
  bool operator==(const Table&) const = default;
};

inline constexpr int kSchemaVersion = 1;  ///< of the JSON files (fuzzy_io)

struct Definition {
  std::string name;  ///< "pan", "tilt", "heading"
  std::string description;
  /// The definition's own version, set by whoever edits it; the agent acks the one it runs.
  std::uint64_t version = 1;
  Operators operators;
  std::vector<Variable> inputs;
  std::vector<OutputVariable> outputs;
  std::optional<Table> table;
  std::vector<Rule> rules;  ///< in addition to the table's
  bool operator==(const Definition&) const = default;
};

/// The terms of a variable: its layout expanded, or its explicit terms.
/// Precondition for layouts: validate_layout() found no problem.
std::vector<Term> terms_of(const Variable& variable);

/// The table's rules (row by row) followed by the explicit rules. Precondition: a valid table.
std::vector<Rule> all_rules(const Definition& definition);

/// A copy with every layout expanded into explicit terms (for formats without layouts).
Definition with_explicit_terms(const Definition& definition);

}  // namespace vireo::fuzzy
