// MATLAB's FIS (Fuzzy Logic Toolbox): the subset that means the same in Vireo, read and written.
#include <cmath>
#include <map>
#include <sstream>

#include "fuzzy/rule_text.h"
#include "fuzzy/validate.h"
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

/// 'text' -> text.
std::optional<std::string> unquote(std::string_view v) {
  v = trim(v);
  if (v.size() < 2 || v.front() != '\'' || v.back() != '\'') return std::nullopt;
  return std::string(v.substr(1, v.size() - 2));
}

/// [a b c] or [a, b, c] -> numbers.
std::optional<std::vector<double>> vector_of(std::string_view v) {
  v = trim(v);
  if (v.size() < 2 || v.front() != '[' || v.back() != ']') return std::nullopt;
  std::string inner(v.substr(1, v.size() - 2));
  for (char& c : inner) {
    if (c == ',' || c == ';') c = ' ';
  }
  std::vector<double> out;
  for (std::string_view w : words(inner)) {
    auto x = to_number(w);
    if (!x) return std::nullopt;
    out.push_back(*x);
  }
  return out;
}

struct Section {
  std::string name;  // System, Input1, Output2, Rules
  std::size_t line = 0;
  std::vector<std::pair<std::size_t, std::string>> body;  // raw lines
};

class FisReader {
 public:
  Result<Imported> read(std::string_view text) {
    const auto ls = detail::lines(text);
    std::vector<Section> sections;
    for (std::size_t n = 0; n < ls.size(); ++n) {
      std::string_view s = ls[n];
      if (const auto pct = s.find('%'); pct != std::string_view::npos) s = s.substr(0, pct);
      s = trim(s);
      if (s.empty()) continue;
      if (const std::size_t bad = detail::invalid_utf8_at(s); bad != std::string_view::npos) {
        invalid_utf8(sections.empty() ? nullptr : &sections.back(), n + 1, s,
                     static_cast<std::size_t>(s.data() - text.data()), bad);
        continue;
      }
      if (s.front() == '[' && s.back() == ']' && s.find('=') == std::string_view::npos) {
        sections.push_back({std::string(s.substr(1, s.size() - 2)), n + 1, {}});
        continue;
      }
      if (sections.empty()) {
        add(ProblemCode::syntax, n + 1, "text before the [System] section");
        continue;
      }
      sections.back().body.emplace_back(n + 1, std::string(s));
    }
    const Section* system = nullptr;
    const Section* rules = nullptr;
    std::map<int, const Section*> inputs, outputs;
    for (const Section& sec : sections) {
      if (sec.name == "System") {
        system = &sec;
      } else if (sec.name == "Rules") {
        rules = &sec;
      } else if (sec.name.rfind("Input", 0) == 0) {
        if (const auto i = section_number(sec, "Input", kMaxInputs)) inputs[*i] = &sec;
      } else if (sec.name.rfind("Output", 0) == 0) {
        if (const auto j = section_number(sec, "Output", kMaxOutputs)) outputs[*j] = &sec;
      } else {
        add(ProblemCode::unsupported_feature, sec.line, std::string("section [") + sec.name + "]");
      }
    }
    if (!system) {
      problems_.push_back({ProblemCode::missing_field, "[System]", "no [System] section"});
      return std::move(problems_);
    }
    read_system(*system);
    for (int i = 1; i <= num_inputs_; ++i) {
      if (!inputs.count(i)) {
        problems_.push_back({ProblemCode::missing_field,
                             std::string("[Input") + std::to_string(i) + "]",
                             std::string("NumInputs is ") + std::to_string(num_inputs_)});
        continue;
      }
      Variable v;
      read_variable(*inputs[i], v, false);
      d_.inputs.push_back(std::move(v));
    }
    for (int i = 1; i <= num_outputs_; ++i) {
      if (!outputs.count(i)) {
        problems_.push_back({ProblemCode::missing_field,
                             std::string("[Output") + std::to_string(i) + "]",
                             std::string("NumOutputs is ") + std::to_string(num_outputs_)});
        continue;
      }
      OutputVariable v;
      read_variable(*outputs[i], v, true);
      v.defuzzifier = defuzzifier_;
      d_.outputs.push_back(std::move(v));
    }
    if (rules && problems_.empty()) read_rules(*rules);
    if (!problems_.empty()) return std::move(problems_);
    notes_.push_back(
        "when no rule fires MATLAB returns the middle of the output range; Vireo returns the "
        "output's default, nan");
    // Matters more with shoulders beyond the range, whose outer slopes only such inputs reach.
    notes_.push_back(
        "MATLAB evaluates an input outside its range as given (with a warning); Vireo clamps it "
        "to the range and reports it, so the results differ only outside the range");
    return Imported{std::move(d_), std::move(notes_)};
  }

 private:
  void add(ProblemCode code, std::size_t line, std::string message) {
    problems_.push_back({code, line_field(line), std::move(message)});
  }
  void unsupported(std::size_t line, std::string feature) {
    add(ProblemCode::unsupported_feature, line, std::move(feature) + " is not supported by Vireo");
  }

  /// A line (at `offset` in the file) with a bad byte at `bad`: names the section and the key
  /// unless the bad byte is in them. The line is not read.
  void invalid_utf8(const Section* sec, std::size_t line, std::string_view s, std::size_t offset,
                    std::size_t bad) {
    const auto eq = s.find('=');
    std::string where;
    if (sec && eq != std::string_view::npos && bad > eq) {
      where = std::string("[") + sec->name + "] " + std::string(trim(s.substr(0, eq))) + ": ";
    }
    add(ProblemCode::syntax, line,
        where + detail::invalid_utf8_message(offset + bad, static_cast<unsigned char>(s[bad])));
  }

  /// N of [InputN] or [OutputN], 1..most; or nullopt and a problem naming the section.
  std::optional<int> section_number(const Section& sec, std::string_view kind, std::size_t most) {
    const std::string_view digits = std::string_view(sec.name).substr(kind.size());
    const auto n = detail::to_integer(digits);
    if (n && *n >= 1 && *n <= static_cast<long long>(most)) return static_cast<int>(*n);
    add(detail::out_of_range_code(digits, static_cast<long long>(most)), sec.line,
        std::string("section [") + sec.name + "]: expected [" + std::string(kind) + "1] .. [" +
            std::string(kind) + std::to_string(most) + "]");
    return std::nullopt;
  }

  /// The value of a count key (NumInputs=2) in 0..most; or nullopt and a problem naming the
  /// section, key and value. Counts size loops and allocations, so nothing unbounded passes.
  std::optional<int> count(const Section& sec, std::size_t line, const std::string& key,
                           const std::string& value, std::size_t most) {
    const auto n = detail::to_integer(value);
    if (n && *n >= 0 && *n <= static_cast<long long>(most)) return static_cast<int>(*n);
    add(detail::out_of_range_code(value, static_cast<long long>(most)), line,
        std::string("[") + sec.name + "] " + key + "=" + value + ": expected an integer 0.." +
            std::to_string(most));
    return std::nullopt;
  }

  static std::pair<std::string, std::string> key_value(const std::string& s) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) return {};
    return {std::string(trim(std::string_view(s).substr(0, eq))),
            std::string(trim(std::string_view(s).substr(eq + 1)))};
  }

  void read_system(const Section& sec) {
    bool sugeno = false;
    std::string defuzz = "centroid";
    std::size_t defuzz_line = sec.line;
    for (const auto& [line, text] : sec.body) {
      const auto [key, value] = key_value(text);
      const auto q = unquote(value);
      if (key.empty()) {
        add(ProblemCode::syntax, line, "expected Key=Value");
      } else if (key == "Name") {
        d_.name = q.value_or(value);
      } else if (key == "Type") {
        const std::string t = lower(q.value_or(value));
        if (t == "sugeno") {
          sugeno = true;
        } else if (t != "mamdani") {
          unsupported(line, std::string("system type '") + t + "'");
        }
      } else if (key == "Version" || key == "DisableStructuralChecks") {
        // Informative only.
      } else if (key == "NumRules") {
        count(sec, line, key, value, kMaxRules);  // informative, but a count like the others
      } else if (key == "NumInputs") {
        num_inputs_ = count(sec, line, key, value, kMaxInputs).value_or(0);
      } else if (key == "NumOutputs") {
        num_outputs_ = count(sec, line, key, value, kMaxOutputs).value_or(0);
      } else if (key == "AndMethod") {
        const std::string m = q.value_or(value);
        if (m == "min") {
          d_.operators.and_op = AndOp::min;
        } else if (m == "prod") {
          d_.operators.and_op = AndOp::product;
        } else {
          unsupported(line, std::string("AndMethod '") + m + "'");
        }
      } else if (key == "OrMethod") {
        const std::string m = q.value_or(value);
        if (m == "max") {
          d_.operators.or_op = OrOp::max;
        } else if (m == "probor") {
          d_.operators.or_op = OrOp::probabilistic_sum;
        } else {
          unsupported(line, std::string("OrMethod '") + m + "'");
        }
      } else if (key == "ImpMethod") {
        const std::string m = q.value_or(value);
        if (m == "min") {
          d_.operators.implication = Implication::min;
        } else if (m == "prod") {
          d_.operators.implication = Implication::product;
        } else {
          unsupported(line, std::string("ImpMethod '") + m + "'");
        }
      } else if (key == "AggMethod") {
        const std::string m = q.value_or(value);
        if (m == "max") {
          d_.operators.aggregation = Aggregation::max;
        } else if (m == "sum") {
          agg_sum_line_ = line;
        } else {
          unsupported(line, std::string("AggMethod '") + m + "'");
        }
      } else if (key == "DefuzzMethod") {
        defuzz = q.value_or(value);
        defuzz_line = line;
      } else {
        unsupported(line, std::string("the FIS key '") + key + "'");
      }
    }
    static const std::pair<std::string_view, Defuzzifier> kMamdani[] = {
        {"centroid", Defuzzifier::centroid},      {"bisector", Defuzzifier::bisector},
        {"mom", Defuzzifier::mean_of_maximum},    {"som", Defuzzifier::smallest_of_maximum},
        {"lom", Defuzzifier::largest_of_maximum},
    };
    sugeno_ = sugeno;
    if (sugeno) {
      if (defuzz == "wtaver") {
        defuzzifier_ = Defuzzifier::weighted_average;
      } else {
        unsupported(defuzz_line,
                    std::string("DefuzzMethod '") + defuzz + "' (Vireo's Sugeno is wtaver)");
      }
      return;
    }
    if (agg_sum_line_) {
      unsupported(agg_sum_line_, "AggMethod 'sum' (an unbounded sum; Vireo's is bounded)");
    }
    bool found = false;
    for (const auto& [name, d] : kMamdani) {
      if (defuzz == name) {
        defuzzifier_ = d;
        found = true;
      }
    }
    if (!found) unsupported(defuzz_line, std::string("DefuzzMethod '") + defuzz + "'");
  }

  void read_variable(const Section& sec, Variable& v, bool output) {
    int num_mfs = -1;
    for (const auto& [line, text] : sec.body) {
      const auto [key, value] = key_value(text);
      if (key.empty()) {
        add(ProblemCode::syntax, line, "expected Key=Value");
      } else if (key == "Name") {
        v.name = unquote(value).value_or(value);
      } else if (key == "Range") {
        const auto r = vector_of(value);
        if (!r || r->size() != 2) {
          add(ProblemCode::syntax, line, "Range=[min max]");
        } else {
          v.min = (*r)[0];
          v.max = (*r)[1];
        }
      } else if (key == "NumMFs") {
        num_mfs = count(sec, line, key, value, kMaxTermsPerVariable).value_or(-1);
      } else if (key.rfind("MF", 0) == 0) {
        membership_function(line, value, v, output);
      } else {
        unsupported(line, std::string("the FIS key '") + key + "'");
      }
    }
    if (num_mfs >= 0 && static_cast<std::size_t>(num_mfs) != v.terms.size()) {
      add(ProblemCode::syntax, sec.line,
          std::string("NumMFs is ") + std::to_string(num_mfs) + " but there are " +
              std::to_string(v.terms.size()) + " MF lines");
    }
  }

  // 'NB':'trimf',[-1 -0.5 0]
  void membership_function(std::size_t line, const std::string& value, Variable& v, bool output) {
    const auto c1 = value.find(':');
    const auto comma = value.find(',', c1 == std::string::npos ? 0 : c1);
    if (c1 == std::string::npos || comma == std::string::npos) {
      add(ProblemCode::syntax, line, "MF needs 'name':'type',[parameters]");
      return;
    }
    const auto name = unquote(std::string_view(value).substr(0, c1));
    const auto type = unquote(std::string_view(value).substr(c1 + 1, comma - c1 - 1));
    const auto p = vector_of(std::string_view(value).substr(comma + 1));
    if (!name || !type || !p) {
      add(ProblemCode::syntax, line, "MF needs 'name':'type',[parameters]");
      return;
    }
    Term t;
    t.name = *name;
    const std::vector<double>& q = *p;
    auto need = [&](std::size_t n) {
      if (q.size() == n) return true;
      add(ProblemCode::term_param_count, line,
          std::string("'") + *type + "' needs " + std::to_string(n) + " parameters");
      return false;
    };
    if (*type == "trimf") {
      if (!need(3)) return;
      t.shape = Shape::triangle;
      t.params = q;
    } else if (*type == "trapmf") {
      if (!need(4)) return;
      t.shape = Shape::trapezoid;
      t.params = q;
    } else if (*type == "gaussmf") {  // [sigma c]
      if (!need(2)) return;
      t.shape = Shape::gaussian;
      t.params = {q[1], q[0]};
    } else if (*type == "gbellmf") {  // [a b c]: width, slope, center
      if (!need(3)) return;
      t.shape = Shape::bell;
      t.params = {q[2], q[0], q[1]};
    } else if (*type == "sigmf") {  // [a c]: slope, inflection
      if (!need(2)) return;
      t.shape = Shape::sigmoid;
      t.params = {q[1], q[0]};
    } else if (*type == "constant" && output && sugeno_) {
      if (!need(1)) return;
      t.shape = Shape::singleton;
      t.params = q;
    } else if (*type == "linear") {
      unsupported(line, "the 'linear' output function (first-order Sugeno)");
      return;
    } else {
      unsupported(line, std::string("the membership function '") + *type + "'");
      return;
    }
    v.terms.push_back(std::move(t));
  }

  // "1 2, 3 (1) : 1": input MF indices, output MF indices, weight, connection (1 AND, 2 OR).
  void read_rules(const Section& sec) {
    for (const auto& [line, text] : sec.body) {
      const auto comma = text.find(',');
      const auto open = text.find('(');
      const auto close = text.find(')');
      const auto colon = text.find(':');
      if (comma == std::string::npos || open == std::string::npos || close == std::string::npos ||
          colon == std::string::npos || !(comma < open) || !(open < close) || !(close < colon)) {
        add(ProblemCode::syntax, line, "a rule is 'inputs, outputs (weight) : connection'");
        continue;
      }
      std::vector<double> ins, outs;
      bool ok = true;
      for (auto w : words(std::string_view(text).substr(0, comma))) {
        auto x = to_number(w);
        ok = ok && x && *x == std::floor(*x);
        if (x) ins.push_back(*x);
      }
      for (auto w : words(std::string_view(text).substr(comma + 1, open - comma - 1))) {
        auto x = to_number(w);
        ok = ok && x && *x == std::floor(*x);
        if (x) outs.push_back(*x);
      }
      const auto weight = to_number(std::string_view(text).substr(open + 1, close - open - 1));
      const auto connection = to_number(std::string_view(text).substr(colon + 1));
      if (!ok || !weight || !connection || ins.size() != static_cast<std::size_t>(num_inputs_) ||
          outs.size() != static_cast<std::size_t>(num_outputs_)) {
        add(ProblemCode::syntax, line,
            std::string("needs ") + std::to_string(num_inputs_) + " input and " +
                std::to_string(num_outputs_) + " output indices, a weight and a connection");
        continue;
      }
      if (*connection != 1 && *connection != 2) {
        add(ProblemCode::syntax, line, "the connection is 1 (AND) or 2 (OR)");
        continue;
      }
      Rule r;
      r.weight = *weight;
      std::vector<Expr> ops;
      // Indices stay doubles until they are known to name an MF: 1e300 or inf cannot be cast.
      for (std::size_t i = 0; i < ins.size(); ++i) {
        const double k = ins[i];
        if (k == 0) continue;
        const auto& terms = d_.inputs[i].terms;
        if (std::abs(k) > static_cast<double>(terms.size())) {
          add(ProblemCode::rule_unknown_term, line,
              std::string("input ") + std::to_string(i + 1) + " has no MF " +
                  format_number(std::abs(k)));
          ok = false;
          break;
        }
        Expr e = Expr::is(d_.inputs[i].name, terms[static_cast<std::size_t>(std::abs(k)) - 1].name);
        ops.push_back(k < 0 ? Expr::negation(std::move(e)) : std::move(e));
      }
      for (std::size_t j = 0; ok && j < outs.size(); ++j) {
        const double k = outs[j];
        if (k == 0) continue;
        if (k < 0) {
          unsupported(line, "a negated conclusion");
          ok = false;
          break;
        }
        const auto& terms = d_.outputs[j].terms;
        if (k > static_cast<double>(terms.size())) {
          add(ProblemCode::rule_unknown_term, line,
              std::string("output ") + std::to_string(j + 1) + " has no MF " + format_number(k));
          ok = false;
          break;
        }
        r.conclusions.push_back({d_.outputs[j].name, terms[static_cast<std::size_t>(k) - 1].name});
      }
      if (!ok) continue;
      if (ops.empty()) {
        add(ProblemCode::rule_empty, line, "a rule needs at least one input index");
        continue;
      }
      r.antecedent = ops.size() == 1    ? std::move(ops.front())
                     : *connection == 1 ? Expr::all_of(std::move(ops))
                                        : Expr::any_of(std::move(ops));
      d_.rules.push_back(std::move(r));
    }
  }

  Definition d_;
  int num_inputs_ = 0, num_outputs_ = 0;
  bool sugeno_ = false;
  std::size_t agg_sum_line_ = 0;
  Defuzzifier defuzzifier_ = Defuzzifier::centroid;
  Problems problems_;
  std::vector<std::string> notes_;
};

std::string fis_number(double v) {
  return format_number(v);
}

std::string fis_vector(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += i ? " " : "";
    s += fis_number(v[i]);
  }
  return s + "]";
}

std::string_view fis_defuzz(Defuzzifier d) {
  switch (d) {
    case Defuzzifier::centroid:
      return "centroid";
    case Defuzzifier::bisector:
      return "bisector";
    case Defuzzifier::mean_of_maximum:
      return "mom";
    case Defuzzifier::smallest_of_maximum:
      return "som";
    case Defuzzifier::largest_of_maximum:
      return "lom";
    case Defuzzifier::weighted_average:
      return "wtaver";
  }
  return "centroid";
}

}  // namespace

Result<Imported> from_fis(std::string_view text) {
  return FisReader().read(text);
}

Result<Exported> to_fis(const Definition& original) {
  const Definition d = with_explicit_terms(original);
  Problems problems;
  Exported out;
  auto refuse = [&](std::string field, std::string message) {
    problems.push_back({ProblemCode::unsupported_feature, std::move(field), std::move(message)});
  };
  if (d.outputs.empty()) return Problem{ProblemCode::no_outputs, "outputs", "no outputs"};
  const Defuzzifier defuzz = d.outputs.front().defuzzifier;
  const bool sugeno = defuzz == Defuzzifier::weighted_average;
  for (std::size_t j = 0; j < d.outputs.size(); ++j) {
    const OutputVariable& v = d.outputs[j];
    const std::string f = std::string("outputs[") + std::to_string(j) + "]";
    if (v.defuzzifier != defuzz) {
      refuse(f + ".defuzzifier", "outputs with different defuzzifiers (FIS has one per system)");
    }
    if (!std::isnan(v.default_value) && v.default_value != 0.5 * (v.min + v.max)) {
      refuse(f + ".default",
             "a default value (MATLAB returns the middle of the range when no rule fires)");
    }
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      if (v.terms[k].shape == Shape::singleton && !sugeno) {
        refuse(f + ".terms[" + std::to_string(k) + "]",
               "singleton terms in a Mamdani output (MATLAB has no point-mass function)");
      }
    }
  }
  if (d.operators.aggregation == Aggregation::bounded_sum && !sugeno) {
    refuse("operators.aggregation", "bounded-sum aggregation (MATLAB's 'sum' is unbounded)");
  }
  for (std::size_t i = 0; i < d.inputs.size(); ++i) {
    for (std::size_t k = 0; k < d.inputs[i].terms.size(); ++k) {
      if (d.inputs[i].terms[k].shape == Shape::singleton) {
        refuse(std::string("inputs[") + std::to_string(i) + "].terms[" + std::to_string(k) + "]",
               "a singleton input term (MATLAB has none)");
      }
    }
  }
  const std::vector<Rule> rules = all_rules(d);
  const std::size_t table_rules = rules.size() - d.rules.size();
  std::vector<std::string> rule_lines;
  for (std::size_t k = 0; k < rules.size(); ++k) {
    const Rule& r = rules[k];
    const std::string f =
        k < table_rules ? "table" : std::string("rules[") + std::to_string(k - table_rules) + "]";
    std::vector<int> in(d.inputs.size(), 0), outs(d.outputs.size(), 0);
    int connection = 1;
    std::vector<const Expr*> literals;
    const Expr& a = r.antecedent;
    if (a.kind == Expr::Kind::all_of || a.kind == Expr::Kind::any_of) {
      connection = a.kind == Expr::Kind::all_of ? 1 : 2;
      for (const Expr& o : a.operands) literals.push_back(&o);
    } else {
      literals.push_back(&a);
    }
    bool ok = true;
    for (const Expr* e : literals) {
      const bool neg = e->kind == Expr::Kind::negation;
      const Expr* base = neg ? &e->operands.front() : e;
      if (base->kind != Expr::Kind::is) {
        refuse(f,
               "a nested AND/OR/NOT antecedent (FIS rules are one AND or one OR of "
               "propositions)");
        ok = false;
        break;
      }
      std::size_t i = 0;
      while (i < d.inputs.size() && d.inputs[i].name != base->variable) ++i;
      if (i == d.inputs.size()) {
        ok = false;
        refuse(f, std::string("no input '") + base->variable + "'");
        break;
      }
      if (in[i] != 0) {
        refuse(f, "an input named twice in one rule (FIS has one index per input)");
        ok = false;
        break;
      }
      int t = 0;
      while (t < static_cast<int>(d.inputs[i].terms.size()) &&
             d.inputs[i].terms[static_cast<std::size_t>(t)].name != base->term) {
        ++t;
      }
      in[i] = neg ? -(t + 1) : t + 1;
    }
    for (const Conclusion& c : r.conclusions) {
      std::size_t j = 0;
      while (j < d.outputs.size() && d.outputs[j].name != c.variable) ++j;
      if (j == d.outputs.size()) continue;
      if (outs[j] != 0) {
        refuse(f, "an output concluded twice in one rule");
        ok = false;
        break;
      }
      int t = 0;
      while (t < static_cast<int>(d.outputs[j].terms.size()) &&
             d.outputs[j].terms[static_cast<std::size_t>(t)].name != c.term) {
        ++t;
      }
      outs[j] = t + 1;
    }
    if (!ok) continue;
    std::string line;
    for (std::size_t i = 0; i < in.size(); ++i) {
      line += i ? " " : "";
      line += std::to_string(in[i]);
    }
    line += ",";
    for (int o : outs) line += std::string(" ") + std::to_string(o);
    line += std::string(" (") + fis_number(r.weight) + ") : " + std::to_string(connection);
    rule_lines.push_back(line);
  }
  if (!problems.empty()) return problems;

  std::ostringstream o;
  o << "[System]\nName='" << d.name << "'\nType='" << (sugeno ? "sugeno" : "mamdani")
    << "'\nVersion=2.0\nNumInputs=" << d.inputs.size() << "\nNumOutputs=" << d.outputs.size()
    << "\nNumRules=" << rule_lines.size() << "\nAndMethod='"
    << (d.operators.and_op == AndOp::min ? "min" : "prod") << "'\nOrMethod='"
    << (d.operators.or_op == OrOp::max ? "max" : "probor") << "'\nImpMethod='"
    << (d.operators.implication == Implication::min ? "min" : "prod") << "'\nAggMethod='"
    << (sugeno ? "sum" : "max") << "'\nDefuzzMethod='" << fis_defuzz(defuzz) << "'\n";
  auto variable = [&](const Variable& v, const char* kind, std::size_t n) {
    o << "\n[" << kind << n << "]\nName='" << v.name << "'\nRange=" << fis_vector({v.min, v.max})
      << "\nNumMFs=" << v.terms.size() << "\n";
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const Term& t = v.terms[k];
      const auto& p = t.params;
      o << "MF" << k + 1 << "='" << t.name << "':";
      switch (t.shape) {
        case Shape::triangle:
          o << "'trimf'," << fis_vector(p);
          break;
        case Shape::trapezoid:
          o << "'trapmf'," << fis_vector(p);
          break;
        case Shape::gaussian:
          o << "'gaussmf'," << fis_vector({p[1], p[0]});
          break;
        case Shape::bell:
          o << "'gbellmf'," << fis_vector({p[1], p[2], p[0]});
          break;
        case Shape::sigmoid:
          o << "'sigmf'," << fis_vector({p[1], p[0]});
          break;
        case Shape::singleton:
          o << "'constant'," << fis_vector(p);
          break;
      }
      o << "\n";
    }
  };
  for (std::size_t i = 0; i < d.inputs.size(); ++i) variable(d.inputs[i], "Input", i + 1);
  for (std::size_t j = 0; j < d.outputs.size(); ++j) variable(d.outputs[j], "Output", j + 1);
  o << "\n[Rules]\n";
  for (const std::string& l : rule_lines) o << l << "\n";
  out.text = o.str();
  out.notes.push_back(
      "when no rule fires MATLAB returns the middle of the output range where Vireo returns nan");
  if (!d.description.empty()) out.notes.push_back("FIS has no place for the description");
  detail::lost_on_export(original, "FIS", out.notes);
  return out;
}

}  // namespace vireo::fuzzy_io
