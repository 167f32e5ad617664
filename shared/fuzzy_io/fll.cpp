// fuzzylite's FLL: the subset that means the same in Vireo, read and written.
#include <cmath>
#include <set>
#include <sstream>

#include "fuzzy/rule_text.h"
#include "fuzzy_io/formats.h"
#include "fuzzy_io/text_util.h"

namespace vireo::fuzzy_io {

namespace {

using namespace vireo::fuzzy;
using detail::lower;
using detail::to_number;
using detail::trim;
using detail::words;

std::string line_field(std::size_t line) {
  return std::string("line ") + std::to_string(line);
}

struct TermClass {
  std::string_view fll;
  Shape shape;
};
// Vireo's parameter order equals fuzzylite's for all of these.
constexpr TermClass kTermClasses[] = {
    {"Triangle", Shape::triangle}, {"Trapezoid", Shape::trapezoid}, {"Gaussian", Shape::gaussian},
    {"Bell", Shape::bell},         {"Sigmoid", Shape::sigmoid},     {"Constant", Shape::singleton},
};

constexpr std::string_view kHedges[] = {"very", "somewhat", "seldom", "extremely", "any"};

struct PendingVariable {
  std::size_t line = 0;
  bool output = false;
  OutputVariable v;
  bool lock_range = false;
  bool saw_defuzzifier = false;
  std::vector<std::pair<std::size_t, std::string>> constant_terms;  // line, term name
};

struct PendingBlock {
  std::size_t line = 0;
  std::optional<AndOp> and_op;
  std::optional<OrOp> or_op;
  std::optional<Implication> implication;
  std::vector<std::pair<std::size_t, std::string>> rules;
};

class FllReader {
 public:
  Result<Imported> read(std::string_view text) {
    const auto ls = detail::lines(text);
    enum class Section { none, engine, input, output, block } section = Section::none;
    for (std::size_t n = 0; n < ls.size(); ++n) {
      const std::size_t line = n + 1;
      std::string_view s = ls[n];
      if (const auto hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
      s = trim(s);
      if (s.empty()) continue;
      const auto colon = s.find(':');
      if (const std::size_t bad = detail::invalid_utf8_at(s); bad != std::string_view::npos) {
        // Name the key unless the bad byte is in it; either way the line is not read.
        const std::string key = colon != std::string_view::npos && bad > colon
                                    ? std::string(trim(s.substr(0, colon))) + ": "
                                    : std::string();
        add(ProblemCode::syntax, line,
            key +
                detail::invalid_utf8_message(static_cast<std::size_t>(s.data() - text.data()) + bad,
                                             static_cast<unsigned char>(s[bad])));
        continue;
      }
      if (colon == std::string_view::npos) {
        add(ProblemCode::syntax, line,
            std::string("expected 'key: value', got '") + std::string(s) + "'");
        continue;
      }
      const std::string key(trim(s.substr(0, colon)));
      const std::string value(trim(s.substr(colon + 1)));
      if (key == "Engine") {
        section = Section::engine;
        d_.name = value;
      } else if (key == "InputVariable" || key == "OutputVariable") {
        section = key == "InputVariable" ? Section::input : Section::output;
        vars_.emplace_back();
        vars_.back().line = line;
        vars_.back().output = section == Section::output;
        vars_.back().v.name = value;
      } else if (key == "RuleBlock") {
        section = Section::block;
        blocks_.emplace_back();
        blocks_.back().line = line;
      } else if (section == Section::none || section == Section::engine) {
        if (key == "description") {
          d_.description = value;
        } else {
          add(ProblemCode::unsupported_feature, line, std::string("engine property '") + key + "'");
        }
      } else if (section == Section::block) {
        block_property(blocks_.back(), key, value, line);
      } else {
        variable_property(vars_.back(), key, value, line);
      }
    }
    finish();
    if (!problems_.empty()) return std::move(problems_);
    return Imported{std::move(d_), std::move(notes_)};
  }

 private:
  void add(ProblemCode code, std::size_t line, std::string message) {
    problems_.push_back({code, line_field(line), std::move(message)});
  }
  void unsupported(std::size_t line, std::string feature) {
    add(ProblemCode::unsupported_feature, line, std::move(feature) + " is not supported by Vireo");
  }

  static std::optional<bool> boolean(const std::string& v) {
    if (v == "true") return true;
    if (v == "false") return false;
    return std::nullopt;
  }

  void variable_property(PendingVariable& pv, const std::string& key, const std::string& value,
                         std::size_t line) {
    OutputVariable& v = pv.v;
    if (key == "description") {
      v.description = value;
    } else if (key == "enabled") {
      const auto b = boolean(value);
      if (!b) add(ProblemCode::syntax, line, "enabled: true or false");
      if (b && !*b) unsupported(line, std::string("a disabled variable ('") + v.name + "')");
    } else if (key == "range") {
      const auto w = words(value);
      std::optional<double> a, b;
      if (w.size() == 2) {
        a = to_number(w[0]);
        b = to_number(w[1]);
      }
      if (!a || !b) {
        add(ProblemCode::syntax, line, "range: two numbers");
      } else {
        v.min = *a;
        v.max = *b;
      }
    } else if (key == "lock-range") {
      const auto b = boolean(value);
      if (!b) add(ProblemCode::syntax, line, "lock-range: true or false");
      pv.lock_range = b.value_or(false);
    } else if (key == "term") {
      term(pv, value, line);
    } else if (pv.output && (key == "aggregation" || key == "accumulation")) {
      if (value == "Maximum" || value == "none") {
        aggregation(Aggregation::max, line);
      } else if (value == "BoundedSum") {
        aggregation(Aggregation::bounded_sum, line);
      } else {
        unsupported(line, std::string("aggregation '") + value + "'");
      }
    } else if (pv.output && key == "defuzzifier") {
      pv.saw_defuzzifier = true;
      defuzzifier(pv, value, line);
    } else if (pv.output && key == "default") {
      const auto x = to_number(value);
      if (!x) {
        add(ProblemCode::syntax, line, "default: a number or nan");
      } else {
        v.default_value = *x;
      }
    } else if (pv.output && key == "lock-previous") {
      const auto b = boolean(value);
      if (!b) add(ProblemCode::syntax, line, "lock-previous: true or false");
      if (b && *b) {
        unsupported(line, "lock-previous (holding the previous output when no rule fires)");
      }
    } else if (pv.output && key == "lock-valid") {  // fuzzylite 5
      if (value == "true") unsupported(line, "lock-valid");
    } else {
      unsupported(line, std::string("variable property '") + key + "'");
    }
  }

  void term(PendingVariable& pv, const std::string& value, std::size_t line) {
    const auto w = words(value);
    if (w.size() < 2) {
      add(ProblemCode::syntax, line, "term: NAME CLASS PARAMETERS");
      return;
    }
    const TermClass* cls = nullptr;
    for (const TermClass& c : kTermClasses) {
      if (c.fll == w[1]) cls = &c;
    }
    if (!cls) {
      unsupported(line, std::string("term class '") + std::string(w[1]) + "'");
      return;
    }
    Term t;
    t.name = std::string(w[0]);
    t.shape = cls->shape;
    for (std::size_t i = 2; i < w.size(); ++i) {
      const auto x = to_number(w[i]);
      if (!x) {
        add(ProblemCode::syntax, line, std::string("'") + std::string(w[i]) + "' is not a number");
        return;
      }
      t.params.push_back(*x);
    }
    const std::size_t want = static_cast<std::size_t>(param_count(t.shape));
    if (t.params.size() == want + 1) {  // fuzzylite's optional height
      if (t.params.back() != 1.0)
        unsupported(line, std::string("a term height other than 1 ('") + t.name + "')");
      t.params.pop_back();
    }
    if (t.shape == Shape::singleton) pv.constant_terms.emplace_back(line, t.name);
    pv.v.terms.push_back(std::move(t));
  }

  void aggregation(Aggregation a, std::size_t line) {
    if (aggregation_ && *aggregation_ != a) {
      unsupported(line, "outputs with different aggregations");
    }
    aggregation_ = a;
  }

  void defuzzifier(PendingVariable& pv, const std::string& value, std::size_t line) {
    const auto w = words(value);
    if (w.empty()) {
      add(ProblemCode::syntax, line, "defuzzifier: CLASS [RESOLUTION|TYPE]");
      return;
    }
    static const std::pair<std::string_view, Defuzzifier> kIntegral[] = {
        {"Centroid", Defuzzifier::centroid},
        {"Bisector", Defuzzifier::bisector},
        {"MeanOfMaximum", Defuzzifier::mean_of_maximum},
        {"SmallestOfMaximum", Defuzzifier::smallest_of_maximum},
        {"LargestOfMaximum", Defuzzifier::largest_of_maximum},
    };
    for (const auto& [name, d] : kIntegral) {
      if (w[0] == name) {
        pv.v.defuzzifier = d;
        if (w.size() > 1) resolution_ = true;
        return;
      }
    }
    if (w[0] == "WeightedAverage") {
      if (w.size() > 1 && w[1] != "Automatic" && w[1] != "TakagiSugeno") {
        unsupported(line, std::string("weighted average of type '") + std::string(w[1]) + "'");
      }
      pv.v.defuzzifier = Defuzzifier::weighted_average;
      return;
    }
    unsupported(line, std::string("defuzzifier '") + std::string(w[0]) + "'");
  }

  void block_property(PendingBlock& b, const std::string& key, const std::string& value,
                      std::size_t line) {
    if (key == "description") return;
    if (key == "enabled") {
      if (value == "false") unsupported(line, "a disabled rule block");
    } else if (key == "conjunction") {
      if (value == "Minimum" || value == "none") {
        b.and_op = AndOp::min;
      } else if (value == "AlgebraicProduct") {
        b.and_op = AndOp::product;
      } else {
        unsupported(line, std::string("conjunction '") + value + "'");
      }
    } else if (key == "disjunction") {
      if (value == "Maximum" || value == "none") {
        b.or_op = OrOp::max;
      } else if (value == "AlgebraicSum") {
        b.or_op = OrOp::probabilistic_sum;
      } else {
        unsupported(line, std::string("disjunction '") + value + "'");
      }
    } else if (key == "implication" ||
               (key == "activation" && (value == "Minimum" || value == "AlgebraicProduct"))) {
      // fuzzylite 5 called the implication "activation".
      if (value == "Minimum" || value == "none") {
        b.implication = Implication::min;
      } else if (value == "AlgebraicProduct") {
        b.implication = Implication::product;
      } else {
        unsupported(line, std::string("implication '") + value + "'");
      }
    } else if (key == "activation") {
      if (value != "General" && value != "none")
        unsupported(line, std::string("activation '") + value + "'");
    } else if (key == "rule") {
      b.rules.emplace_back(line, value);
    } else {
      unsupported(line, std::string("rule block property '") + key + "'");
    }
  }

  void finish() {
    std::vector<std::string> unlocked;
    std::set<std::string> names;
    for (PendingVariable& pv : vars_) {
      names.insert(pv.v.name);
      for (const Term& t : pv.v.terms) names.insert(t.name);
      if (!pv.output) {
        if (!pv.lock_range) unlocked.push_back(pv.v.name);
        for (const auto& [line, term] : pv.constant_terms) {
          unsupported(line, std::string("a Constant term in an input ('") + term + "')");
        }
        d_.inputs.push_back(static_cast<Variable&>(pv.v));
        continue;
      }
      if (pv.v.defuzzifier != Defuzzifier::weighted_average) {
        for (const auto& [line, term] : pv.constant_terms) {
          unsupported(line, std::string("a Constant term under ") +
                                std::string(name_of(pv.v.defuzzifier)) + " ('" + term +
                                "': fuzzylite's Constant is flat, not a point)");
        }
      }
      if (!pv.saw_defuzzifier) {
        add(ProblemCode::missing_field, pv.line,
            std::string("output '") + pv.v.name + "' has no defuzzifier");
      }
      d_.outputs.push_back(std::move(pv.v));
    }
    if (!unlocked.empty()) {
      std::string list;
      for (const auto& n : unlocked) {
        list += list.empty() ? "" : ", ";
        list += n;
      }
      notes_.push_back(std::string("inputs ") + list +
                       " have lock-range false: Vireo always clamps inputs to their range (and "
                       "reports it), so values outside it evaluate as the nearest end");
    }
    if (resolution_) {
      notes_.push_back(
          "the defuzzifier resolution is not used: Vireo integrates piecewise-linear aggregates "
          "exactly");
    }
    if (aggregation_) d_.operators.aggregation = *aggregation_;
    bool first = true;
    for (const PendingBlock& b : blocks_) {
      const Operators ops{b.and_op.value_or(AndOp::min), b.or_op.value_or(OrOp::max),
                          b.implication.value_or(Implication::min), d_.operators.aggregation};
      if (!first && !(ops == d_.operators)) {
        unsupported(b.line, "several rule blocks with different operators");
      }
      d_.operators = ops;
      first = false;
      for (const auto& [line, text] : b.rules) rule(text, line, names);
    }
  }

  void rule(const std::string& text, std::size_t line, const std::set<std::string>& names) {
    for (std::string_view w : words(text)) {
      while (!w.empty() && (w.front() == '(')) w.remove_prefix(1);
      while (!w.empty() && (w.back() == ')')) w.remove_suffix(1);
      for (std::string_view h : kHedges) {
        if (w == h && !names.count(std::string(w))) {
          unsupported(line, std::string("the hedge '") + std::string(h) + "'");
          return;
        }
      }
    }
    auto r = parse_rule(text);
    if (!r) {
      add(r.problems().front().code, line, r.problems().front().message);
      return;
    }
    d_.rules.push_back(std::move(*r));
  }

  Definition d_;
  std::vector<PendingVariable> vars_;
  std::vector<PendingBlock> blocks_;
  std::optional<Aggregation> aggregation_;
  bool resolution_ = false;
  Problems problems_;
  std::vector<std::string> notes_;
};

// ---- Writing
// --------------------------------------------------------------------------------------

std::string tnorm(AndOp op) {
  return op == AndOp::min ? "Minimum" : "AlgebraicProduct";
}
std::string tnorm(Implication op) {
  return op == Implication::min ? "Minimum" : "AlgebraicProduct";
}

bool dual(const Operators& ops) {
  return (ops.and_op == AndOp::min) == (ops.or_op == OrOp::max);
}

/// The antecedent with NOT pushed down to the propositions (fuzzylite negates propositions only).
std::optional<std::string> fll_expr(const Expr& e, bool negate, const Operators& ops) {
  switch (e.kind) {
    case Expr::Kind::is:
      return e.variable + (negate ? " is not " : " is ") + e.term;
    case Expr::Kind::negation:
      return fll_expr(e.operands.front(), !negate, ops);
    case Expr::Kind::all_of:
    case Expr::Kind::any_of: {
      if (negate && !dual(ops)) return std::nullopt;
      // De Morgan: not (a and b) = (not a) or (not b) when the AND and OR are duals.
      const bool conj = (e.kind == Expr::Kind::all_of) != negate;
      std::string s;
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        auto o = fll_expr(e.operands[i], negate, ops);
        if (!o) return std::nullopt;
        const Expr::Kind k = e.operands[i].kind;
        const bool compound =
            k == Expr::Kind::all_of || k == Expr::Kind::any_of ||
            (k == Expr::Kind::negation && e.operands[i].operands.front().kind != Expr::Kind::is);
        if (i) s += conj ? " and " : " or ";
        s += compound ? std::string("(") + *o + ")" : *o;
      }
      return s;
    }
  }
  return std::nullopt;
}

std::string one_line(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c == '\n' || c == '\r' || c == '#') c = ' ';
  }
  return out;
}

}  // namespace

Result<Imported> from_fll(std::string_view text) {
  return FllReader().read(text);
}

Result<Exported> to_fll(const Definition& original, const FllOptions& options) {
  const Definition d = with_explicit_terms(original);
  Problems problems;
  Exported out;
  std::ostringstream o;
  o << "Engine: " << d.name << "\n";
  if (!d.description.empty()) o << "  description: " << one_line(d.description) << "\n";
  auto term_line = [&](const Term& t, const std::string& field) {
    std::string cls;
    for (const TermClass& c : kTermClasses) {
      if (c.shape == t.shape) cls = std::string(c.fll);
    }
    (void)field;
    o << "  term: " << t.name << " " << cls;
    for (double p : t.params) o << " " << format_number(p);
    o << "\n";
  };
  for (std::size_t i = 0; i < d.inputs.size(); ++i) {
    const Variable& v = d.inputs[i];
    o << "InputVariable: " << v.name << "\n";
    if (!v.description.empty()) o << "  description: " << one_line(v.description) << "\n";
    o << "  enabled: true\n  range: " << format_number(v.min) << " " << format_number(v.max)
      << "\n  lock-range: true\n";
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const Term& t = v.terms[k];
      if (t.shape == Shape::singleton) {
        problems.push_back(
            {ProblemCode::unsupported_feature,
             std::string("inputs[") + std::to_string(i) + "].terms[" + std::to_string(k) + "]",
             std::string("a singleton input term ('") + t.name + "'): fuzzylite has none"});
      }
      term_line(t, "");
    }
  }
  for (std::size_t j = 0; j < d.outputs.size(); ++j) {
    const OutputVariable& v = d.outputs[j];
    const std::string f = std::string("outputs[") + std::to_string(j) + "]";
    o << "OutputVariable: " << v.name << "\n";
    if (!v.description.empty()) o << "  description: " << one_line(v.description) << "\n";
    o << "  enabled: true\n  range: " << format_number(v.min) << " " << format_number(v.max)
      << "\n  lock-range: false\n  aggregation: "
      << (d.operators.aggregation == Aggregation::max ? "Maximum" : "BoundedSum")
      << "\n  defuzzifier: ";
    switch (v.defuzzifier) {
      case Defuzzifier::centroid:
        o << "Centroid " << options.resolution;
        break;
      case Defuzzifier::bisector:
        o << "Bisector " << options.resolution;
        break;
      case Defuzzifier::mean_of_maximum:
        o << "MeanOfMaximum " << options.resolution;
        out.notes.push_back(
            v.name +
            ": fuzzylite's MeanOfMaximum takes the middle of the first maximal plateau; "
            "Vireo's takes the mean of the whole maximum set (they differ only when the "
            "maximum is reached in separate places)");
        break;
      case Defuzzifier::smallest_of_maximum:
        o << "SmallestOfMaximum " << options.resolution;
        break;
      case Defuzzifier::largest_of_maximum:
        o << "LargestOfMaximum " << options.resolution;
        break;
      case Defuzzifier::weighted_average:
        o << "WeightedAverage TakagiSugeno";
        break;
    }
    o << "\n  default: " << format_number(v.default_value) << "\n  lock-previous: false\n";
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const Term& t = v.terms[k];
      if (t.shape == Shape::singleton && v.defuzzifier != Defuzzifier::weighted_average) {
        problems.push_back(
            {ProblemCode::unsupported_feature, f + ".terms[" + std::to_string(k) + "]",
             std::string("singleton terms under ") + std::string(name_of(v.defuzzifier)) + " ('" +
                 t.name + "'): fuzzylite has no point-mass term"});
      }
      term_line(t, "");
    }
  }
  o << "RuleBlock: rules\n  enabled: true\n  conjunction: " << tnorm(d.operators.and_op)
    << "\n  disjunction: " << (d.operators.or_op == OrOp::max ? "Maximum" : "AlgebraicSum")
    << "\n  implication: " << tnorm(d.operators.implication) << "\n  activation: General\n";
  const std::vector<Rule> rules = all_rules(d);
  for (std::size_t k = 0; k < rules.size(); ++k) {
    const Rule& r = rules[k];
    auto ante = fll_expr(r.antecedent, false, d.operators);
    if (!ante) {
      const std::size_t table = rules.size() - d.rules.size();
      problems.push_back(
          {ProblemCode::unsupported_feature,
           std::string("rules[") + std::to_string(k - table) + "]",
           std::string("NOT over an AND/OR expression with ") +
               std::string(name_of(d.operators.and_op)) + " and " +
               std::string(name_of(d.operators.or_op)) +
               ", which are not De Morgan duals: fuzzylite negates propositions only"});
      continue;
    }
    o << "  rule: if " << *ante << " then ";
    for (std::size_t c = 0; c < r.conclusions.size(); ++c) {
      o << (c ? " and " : "") << r.conclusions[c].variable << " is " << r.conclusions[c].term;
    }
    if (r.weight != 1.0) o << " with " << format_number(r.weight);
    o << "\n";
  }
  if (!problems.empty()) return problems;
  out.text = o.str();
  detail::lost_on_export(original, "FLL", out.notes);
  return out;
}

}  // namespace vireo::fuzzy_io
