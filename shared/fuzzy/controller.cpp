#include "fuzzy/controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "fuzzy/validate.h"

namespace vireo::fuzzy {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Program opcodes (top 3 bits) and payload (low 13 bits).
constexpr std::uint16_t kOpLit = 0, kOpNotLit = 1, kOpAnd = 2, kOpOr = 3, kOpNot = 4;
constexpr std::uint16_t op(std::uint16_t code, std::uint16_t payload) {
  return static_cast<std::uint16_t>(code << 13 | payload);
}
// Flat rules: a literal is a term index, bit 15 set when negated.
constexpr std::uint16_t kNegated = 0x8000;

template <AndOp A>
inline double t_and(double a, double b) {
  if constexpr (A == AndOp::min) {
    return a < b ? a : b;
  } else {
    return a * b;
  }
}
template <OrOp O>
inline double s_or(double a, double b) {
  if constexpr (O == OrOp::max) {
    return a > b ? a : b;
  } else {
    return a + b - a * b;
  }
}

/// AND inside AND and OR inside OR merged (both are associative).
Expr flattened(const Expr& e) {
  if (e.kind == Expr::Kind::is) return e;
  Expr out;
  out.kind = e.kind;
  for (const Expr& o : e.operands) {
    Expr f = flattened(o);
    if (e.kind != Expr::Kind::negation && f.kind == e.kind) {
      for (Expr& g : f.operands) out.operands.push_back(std::move(g));
    } else {
      out.operands.push_back(std::move(f));
    }
  }
  return out;
}

bool is_literal(const Expr& e) {
  return e.kind == Expr::Kind::is ||
         (e.kind == Expr::Kind::negation && e.operands.front().kind == Expr::Kind::is);
}

}  // namespace

std::uint16_t Controller::literal(const Expr& is) const {
  const Expr& base = is.kind == Expr::Kind::is ? is : is.operands.front();
  const std::size_t i = *input_index(base.variable);
  const auto& ts = input_terms_[i];
  std::size_t k = 0;
  while (ts[k].name != base.term) ++k;
  const auto index = static_cast<std::uint16_t>(in_first_[i] + k);
  return is.kind == Expr::Kind::is ? index : static_cast<std::uint16_t>(index | kNegated);
}

void Controller::compile_expr(const Expr& e, std::vector<std::uint16_t>& code) const {
  if (is_literal(e)) {
    const std::uint16_t lit = literal(e);
    code.push_back(lit & kNegated ? op(kOpNotLit, lit & ~kNegated & 0x1FFF) : op(kOpLit, lit));
    return;
  }
  for (const Expr& o : e.operands) compile_expr(o, code);
  const auto n = static_cast<std::uint16_t>(e.operands.size());
  switch (e.kind) {
    case Expr::Kind::all_of:
      code.push_back(op(kOpAnd, n));
      break;
    case Expr::Kind::any_of:
      code.push_back(op(kOpOr, n));
      break;
    case Expr::Kind::negation:
      code.push_back(op(kOpNot, 0));
      break;
    case Expr::Kind::is:
      break;
  }
}

Result<Controller> Controller::compile(Definition definition) {
  Problems problems = validate(definition);
  if (!problems.empty()) return problems;

  Controller c;
  c.definition_ = std::move(definition);
  const Definition& d = c.definition_;
  c.ops_ = d.operators;
  c.rules_ = all_rules(d);

  c.in_first_.push_back(0);
  for (const Variable& v : d.inputs) {
    c.input_terms_.push_back(terms_of(v));
    c.in_min_.push_back(v.min);
    c.in_max_.push_back(v.max);
    for (const Term& t : c.input_terms_.back()) {
      TermData td{t.shape, {}};
      std::copy(t.params.begin(), t.params.end(), td.p.begin());
      c.in_terms_.push_back(td);
    }
    c.in_first_.push_back(static_cast<std::uint16_t>(c.in_terms_.size()));
  }

  // Conclusions per output, for the per-rule piece buffers.
  std::vector<std::size_t> per_output(d.outputs.size(), 0);
  for (const Rule& r : c.rules_) {
    for (const Conclusion& k : r.conclusions) ++per_output[*c.output_index(k.variable)];
  }
  std::size_t piece = 0;
  for (std::size_t j = 0; j < d.outputs.size(); ++j) {
    const OutputVariable& v = d.outputs[j];
    c.output_terms_.push_back(terms_of(v));
    OutputData od{};
    od.min = v.min;
    od.max = v.max;
    od.fallback = v.default_value;
    od.defuzzifier = v.defuzzifier;
    od.mode = v.defuzzifier == Defuzzifier::weighted_average ? Mode::weighted_average
              : d.operators.aggregation == Aggregation::max  ? Mode::merge_max
                                                             : Mode::per_rule;
    od.first_term = static_cast<std::uint16_t>(c.out_terms_.size());
    od.term_count = static_cast<std::uint16_t>(c.output_terms_.back().size());
    od.first_piece = static_cast<std::uint16_t>(piece);
    if (od.mode == Mode::per_rule) piece += per_output[j];
    for (const Term& t : c.output_terms_.back()) {
      TermData td{t.shape, {}};
      std::copy(t.params.begin(), t.params.end(), td.p.begin());
      c.out_terms_.push_back(td);
    }
    c.outs_.push_back(od);
  }

  for (const Rule& r : c.rules_) {
    RuleData rd{};
    rd.weight = r.weight;
    rd.code_begin = static_cast<std::uint32_t>(c.code_.size());
    const Expr e = flattened(r.antecedent);
    const bool flat_all = e.kind == Expr::Kind::all_of &&
                          std::all_of(e.operands.begin(), e.operands.end(), is_literal);
    const bool flat_any = e.kind == Expr::Kind::any_of &&
                          std::all_of(e.operands.begin(), e.operands.end(), is_literal);
    if (is_literal(e)) {
      rd.kind = RuleKind::all_of;
      c.code_.push_back(c.literal(e));
    } else if (flat_all || flat_any) {
      rd.kind = flat_all ? RuleKind::all_of : RuleKind::any_of;
      for (const Expr& o : e.operands) c.code_.push_back(c.literal(o));
    } else {
      rd.kind = RuleKind::program;
      c.compile_expr(e, c.code_);
    }
    rd.code_size = static_cast<std::uint16_t>(c.code_.size() - rd.code_begin);
    rd.conclusion_begin = static_cast<std::uint32_t>(c.conclusions_.size());
    for (const Conclusion& k : r.conclusions) {
      const std::size_t j = *c.output_index(k.variable);
      const auto& ts = c.output_terms_[j];
      std::size_t t = 0;
      while (ts[t].name != k.term) ++t;
      c.conclusions_.push_back(
          {static_cast<std::uint16_t>(j), static_cast<std::uint16_t>(c.outs_[j].first_term + t)});
    }
    rd.conclusion_size = static_cast<std::uint16_t>(r.conclusions.size());
    c.rule_data_.push_back(rd);
  }
  return c;
}

std::optional<std::size_t> Controller::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < definition_.inputs.size(); ++i) {
    if (definition_.inputs[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Controller::output_index(std::string_view name) const {
  for (std::size_t j = 0; j < definition_.outputs.size(); ++j) {
    if (definition_.outputs[j].name == name) return j;
  }
  return std::nullopt;
}

template <AndOp A, OrOp O>
double Controller::antecedent(const RuleData& r, const double* mu) const noexcept {
  const std::uint16_t* code = code_.data() + r.code_begin;
  auto lit = [mu](std::uint16_t l) {
    const double m = mu[l & ~kNegated & 0xFFFF];
    return l & kNegated ? 1.0 - m : m;
  };
  switch (r.kind) {
    case RuleKind::all_of: {
      double v = lit(code[0]);
      for (std::uint16_t k = 1; k < r.code_size; ++k) v = t_and<A>(v, lit(code[k]));
      return v;
    }
    case RuleKind::any_of: {
      double v = lit(code[0]);
      for (std::uint16_t k = 1; k < r.code_size; ++k) v = s_or<O>(v, lit(code[k]));
      return v;
    }
    case RuleKind::program:
      break;
  }
  std::array<double, kMaxRuleNodes> st;
  std::size_t sp = 0;
  for (std::uint16_t k = 0; k < r.code_size; ++k) {
    const std::uint16_t opcode = code[k] >> 13, payload = code[k] & 0x1FFF;
    switch (opcode) {
      case kOpLit:
        st[sp++] = mu[payload];
        break;
      case kOpNotLit:
        st[sp++] = 1.0 - mu[payload];
        break;
      case kOpAnd:
      case kOpOr: {
        const std::size_t base = sp - payload;
        double v = st[base];
        for (std::size_t q = base + 1; q < sp; ++q) {
          v = opcode == kOpAnd ? t_and<A>(v, st[q]) : s_or<O>(v, st[q]);
        }
        sp = base;
        st[sp++] = v;
        break;
      }
      case kOpNot:
        st[sp - 1] = 1.0 - st[sp - 1];
        break;
      default:
        break;
    }
  }
  return st[0];
}

template <AndOp A, OrOp O>
EvaluationReport Controller::run(std::span<const double> inputs, std::span<double> outputs,
                                 Trace* trace) const noexcept {
  assert(inputs.size() == in_min_.size());
  assert(outputs.size() == outs_.size());
  EvaluationReport report;
  std::array<double, kMaxInputs * kMaxTermsPerVariable> mu;
  const std::size_t n_in = in_min_.size();
  for (std::size_t i = 0; i < n_in; ++i) {
    double x = inputs[i];
    if (std::isnan(x)) {
      report.nan_inputs |= 1u << i;
      continue;
    }
    if (x < in_min_[i]) {
      x = in_min_[i];
      report.clamped_inputs |= 1u << i;
    } else if (x > in_max_[i]) {
      x = in_max_[i];
      report.clamped_inputs |= 1u << i;
    }
    for (std::uint16_t t = in_first_[i]; t < in_first_[i + 1]; ++t) {
      mu[t] = membership(in_terms_[t].shape, in_terms_[t].p.data(), x);
    }
    if (trace) trace->inputs[i] = x;
  }
  if (report.nan_inputs) {
    std::fill(outputs.begin(), outputs.end(), kNaN);
    if (trace) trace->outputs.assign(outputs.begin(), outputs.end());
    return report;
  }
  if (trace) {
    for (std::size_t i = 0; i < n_in; ++i) {
      trace->memberships[i].assign(mu.begin() + in_first_[i], mu.begin() + in_first_[i + 1]);
    }
  }

  std::array<double, kMaxOutputs * kMaxTermsPerVariable> act;
  std::fill(act.begin(), act.begin() + static_cast<std::ptrdiff_t>(out_terms_.size()), 0.0);
  std::array<Activation, kMaxConclusions> pieces;
  std::array<std::uint16_t, kMaxOutputs> piece_count{};
  std::array<double, kMaxOutputs> sw{}, swz{};

  for (std::size_t r = 0; r < rule_data_.size(); ++r) {
    const RuleData& rd = rule_data_[r];
    const double degree = rd.weight * antecedent<A, O>(rd, mu.data());
    if (trace) trace->rule_degrees[r] = degree;
    if (!(degree > 0.0)) continue;
    for (std::uint32_t k = rd.conclusion_begin; k < rd.conclusion_begin + rd.conclusion_size; ++k) {
      const ConclusionData& c = conclusions_[k];
      const OutputData& o = outs_[c.output];
      switch (o.mode) {
        case Mode::merge_max:
          act[c.term] = std::max(act[c.term], degree);
          break;
        case Mode::per_rule: {
          const TermData& t = out_terms_[c.term];
          pieces[o.first_piece + piece_count[c.output]++] = {t.shape, t.p.data(), degree};
          break;
        }
        case Mode::weighted_average:
          sw[c.output] += degree;
          swz[c.output] += degree * out_terms_[c.term].p[0];
          break;
      }
    }
  }

  std::array<Activation, kMaxTermsPerVariable> merged;
  for (std::size_t j = 0; j < outs_.size(); ++j) {
    const OutputData& o = outs_[j];
    double value = kNaN;
    bool fired = false;
    std::span<const Activation> acts;
    switch (o.mode) {
      case Mode::weighted_average:
        fired = sw[j] > 0;
        if (fired) value = swz[j] / sw[j];
        break;
      case Mode::merge_max: {
        std::size_t n = 0;
        for (std::uint16_t t = o.first_term; t < o.first_term + o.term_count; ++t) {
          if (act[t] > 0) merged[n++] = {out_terms_[t].shape, out_terms_[t].p.data(), act[t]};
        }
        acts = {merged.data(), n};
        break;
      }
      case Mode::per_rule:
        acts = {pieces.data() + o.first_piece, piece_count[j]};
        break;
    }
    if (o.mode != Mode::weighted_average) {
      fired = !acts.empty();
      if (fired) {
        value = defuzzify(acts, ops_.implication, ops_.aggregation, o.defuzzifier, o.min, o.max);
      }
      if (trace) trace->activations[j].assign(acts.begin(), acts.end());
    }
    if (!fired) {
      value = o.fallback;
      report.silent_outputs |= 1u << j;
    }
    outputs[j] = value;
  }
  if (trace) trace->outputs.assign(outputs.begin(), outputs.end());
  return report;
}

EvaluationReport Controller::evaluate(std::span<const double> inputs,
                                      std::span<double> outputs) const noexcept {
  const bool mn = ops_.and_op == AndOp::min, mx = ops_.or_op == OrOp::max;
  if (mn && mx) return run<AndOp::min, OrOp::max>(inputs, outputs, nullptr);
  if (mn) return run<AndOp::min, OrOp::probabilistic_sum>(inputs, outputs, nullptr);
  if (mx) return run<AndOp::product, OrOp::max>(inputs, outputs, nullptr);
  return run<AndOp::product, OrOp::probabilistic_sum>(inputs, outputs, nullptr);
}

Trace Controller::trace(std::span<const double> inputs) const {
  Trace t;
  t.inputs.assign(inputs.begin(), inputs.end());
  t.memberships.resize(input_count());
  t.rule_degrees.assign(rule_data_.size(), 0.0);
  t.activations.resize(output_count());
  std::vector<double> out(output_count());
  const bool mn = ops_.and_op == AndOp::min, mx = ops_.or_op == OrOp::max;
  if (mn && mx) {
    t.report = run<AndOp::min, OrOp::max>(inputs, out, &t);
  } else if (mn) {
    t.report = run<AndOp::min, OrOp::probabilistic_sum>(inputs, out, &t);
  } else if (mx) {
    t.report = run<AndOp::product, OrOp::max>(inputs, out, &t);
  } else {
    t.report = run<AndOp::product, OrOp::probabilistic_sum>(inputs, out, &t);
  }
  return t;
}

}  // namespace vireo::fuzzy
