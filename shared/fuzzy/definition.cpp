#include "fuzzy/definition.h"

#include <array>
#include <utility>

namespace vireo::fuzzy {

namespace {

template <class E, std::size_t N>
std::optional<E> find_name(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<E>(i);
  }
  return std::nullopt;
}

constexpr std::array<std::string_view, 2> kAnd = {"min", "product"};
constexpr std::array<std::string_view, 2> kOr = {"max", "probabilistic_sum"};
constexpr std::array<std::string_view, 2> kImplication = {"min", "product"};
constexpr std::array<std::string_view, 2> kAggregation = {"max", "bounded_sum"};
constexpr std::array<std::string_view, 6> kDefuzzifier = {
    "centroid",           "bisector",        "mean_of_maximum", "smallest_of_maximum",
    "largest_of_maximum", "weighted_average"};

}  // namespace

std::string_view name_of(AndOp op) {
  return kAnd[static_cast<std::size_t>(op)];
}
std::string_view name_of(OrOp op) {
  return kOr[static_cast<std::size_t>(op)];
}
std::string_view name_of(Implication op) {
  return kImplication[static_cast<std::size_t>(op)];
}
std::string_view name_of(Aggregation op) {
  return kAggregation[static_cast<std::size_t>(op)];
}
std::string_view name_of(Defuzzifier d) {
  return kDefuzzifier[static_cast<std::size_t>(d)];
}
std::optional<AndOp> and_op_from_name(std::string_view name) {
  return find_name<AndOp>(kAnd, name);
}
std::optional<OrOp> or_op_from_name(std::string_view name) {
  return find_name<OrOp>(kOr, name);
}
std::optional<Implication> implication_from_name(std::string_view name) {
  return find_name<Implication>(kImplication, name);
}
std::optional<Aggregation> aggregation_from_name(std::string_view name) {
  return find_name<Aggregation>(kAggregation, name);
}
std::optional<Defuzzifier> defuzzifier_from_name(std::string_view name) {
  return find_name<Defuzzifier>(kDefuzzifier, name);
}

Expr Expr::is(std::string variable, std::string term) {
  Expr e;
  e.kind = Kind::is;
  e.variable = std::move(variable);
  e.term = std::move(term);
  return e;
}

Expr Expr::all_of(std::vector<Expr> operands) {
  Expr e;
  e.kind = Kind::all_of;
  e.operands = std::move(operands);
  return e;
}

Expr Expr::any_of(std::vector<Expr> operands) {
  Expr e;
  e.kind = Kind::any_of;
  e.operands = std::move(operands);
  return e;
}

Expr Expr::negation(Expr operand) {
  Expr e;
  e.kind = Kind::negation;
  e.operands.push_back(std::move(operand));
  return e;
}

std::vector<Term> terms_of(const Variable& variable) {
  if (variable.layout) return expand_layout(*variable.layout, variable.min, variable.max);
  return variable.terms;
}

std::vector<Rule> all_rules(const Definition& definition) {
  std::vector<Rule> rules;
  if (definition.table) {
    const Table& t = *definition.table;
    const Variable* row = nullptr;
    const Variable* column = nullptr;
    for (const Variable& v : definition.inputs) {
      if (v.name == t.rows) row = &v;
      if (v.name == t.columns) column = &v;
    }
    if (row && column) {
      const std::vector<Term> row_terms = terms_of(*row);
      const std::vector<Term> column_terms = terms_of(*column);
      for (std::size_t r = 0; r < t.cells.size() && r < row_terms.size(); ++r) {
        for (std::size_t c = 0; c < t.cells[r].size() && c < column_terms.size(); ++c) {
          Rule rule;
          rule.antecedent = Expr::all_of(
              {Expr::is(t.rows, row_terms[r].name), Expr::is(t.columns, column_terms[c].name)});
          rule.conclusions.push_back({t.output, t.cells[r][c]});
          rules.push_back(std::move(rule));
        }
      }
    }
  }
  rules.insert(rules.end(), definition.rules.begin(), definition.rules.end());
  return rules;
}

Definition with_explicit_terms(const Definition& definition) {
  Definition out = definition;
  for (Variable& v : out.inputs) {
    v.terms = terms_of(v);
    v.layout.reset();
  }
  for (OutputVariable& v : out.outputs) {
    v.terms = terms_of(v);
    v.layout.reset();
  }
  return out;
}

}  // namespace vireo::fuzzy
