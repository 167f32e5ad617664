// Vireo's JSON controller files: reading with every problem by field, writing in a stable,
// diffable layout.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fuzzy/rule_text.h"
#include "fuzzy_io/formats.h"
#include "fuzzy_io/text_util.h"

namespace vireo::fuzzy_io {

namespace {

using nlohmann::json;
using namespace vireo::fuzzy;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string at(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string at(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const char* type_name(const json& j) {
  return j.type_name();
}

/// Whether an integer JSON value lies in [lo, hi], compared without converting it: nlohmann::json
/// holds integers >= 0 as unsigned, and get<std::int64_t>() of 2^64 - 1 would be -1.
bool in_range(const json& j, std::int64_t lo, std::int64_t hi) {
  if (!j.is_number_unsigned()) return j.get<std::int64_t>() >= lo && j.get<std::int64_t>() <= hi;
  const auto u = j.get<std::uint64_t>();
  return hi >= 0 && u <= static_cast<std::uint64_t>(hi) &&
         (lo <= 0 || u >= static_cast<std::uint64_t>(lo));
}

class Reader {
 public:
  Problems problems;

  void add(ProblemCode code, std::string field, std::string message) {
    problems.push_back({code, std::move(field), std::move(message)});
  }

  void only(const json& obj, const std::string& path,
            std::initializer_list<std::string_view> keys) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      for (std::string_view k : keys) known = known || k == it.key();
      if (!known) add(ProblemCode::unknown_field, at(path, it.key()), "not a field here");
    }
  }

  const json* field(const json& obj, const std::string& path, const char* key, bool required) {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) add(ProblemCode::missing_field, at(path, key), "required");
      return nullptr;
    }
    return &*it;
  }

  std::optional<std::string> string(const json& obj, const std::string& path, const char* key,
                                    bool required) {
    const json* j = field(obj, path, key, required);
    if (!j) return std::nullopt;
    if (!j->is_string()) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs a string, got ") + type_name(*j));
      return std::nullopt;
    }
    return j->get<std::string>();
  }

  /// A number; JSON null reads as NaN (JSON has no NaN).
  std::optional<double> number(const json& j, const std::string& path) {
    if (j.is_null()) return kNaN;
    if (!j.is_number()) {
      add(ProblemCode::wrong_type, path, std::string("needs a number, got ") + type_name(j));
      return std::nullopt;
    }
    return j.get<double>();
  }

  std::optional<double> number(const json& obj, const std::string& path, const char* key,
                               bool required) {
    const json* j = field(obj, path, key, required);
    if (!j) return std::nullopt;
    return number(*j, at(path, key));
  }

  /// An integer JSON value, or nullopt and a wrong_type problem.
  const json* integral(const json& obj, const std::string& path, const char* key, bool required) {
    const json* j = field(obj, path, key, required);
    if (j && !j->is_number_integer()) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs an integer, got ") + type_name(*j));
      return nullptr;
    }
    return j;
  }

  /// An integer in [lo, hi], checked before anything narrows it (get<int>() of 4294967299 is 3);
  /// beyond, a problem naming the field and the value.
  std::optional<std::int64_t> integer(const json& obj, const std::string& path, const char* key,
                                      bool required, std::int64_t lo, std::int64_t hi) {
    const json* j = integral(obj, path, key, required);
    if (!j) return std::nullopt;
    if (!in_range(*j, lo, hi)) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs an integer from ") + std::to_string(lo) + " to " + std::to_string(hi) +
              ", got " + j->dump());
      return std::nullopt;
    }
    return j->get<std::int64_t>();
  }

  /// An int field (a layout's count): its whole range; the validator checks the meaning.
  std::optional<int> int_field(const json& obj, const std::string& path, const char* key) {
    const auto n = integer(obj, path, key, false, std::numeric_limits<int>::min(),
                           std::numeric_limits<int>::max());
    if (!n) return std::nullopt;
    return static_cast<int>(*n);
  }

  /// A non-negative 64-bit integer (the definition's version): 0 .. 2^64 - 1.
  std::optional<std::uint64_t> unsigned_integer(const json& obj, const std::string& path,
                                                const char* key, bool required) {
    const json* j = integral(obj, path, key, required);
    if (!j) return std::nullopt;
    if (!j->is_number_unsigned()) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs a non-negative integer, got ") + j->dump());
      return std::nullopt;
    }
    return j->get<std::uint64_t>();
  }

  std::optional<std::vector<double>> numbers(const json& obj, const std::string& path,
                                             const char* key, bool required) {
    const json* j = field(obj, path, key, required);
    if (!j) return std::nullopt;
    if (!j->is_array()) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs an array of numbers, got ") + type_name(*j));
      return std::nullopt;
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < j->size(); ++i) {
      auto v = number((*j)[i], at(at(path, key), i));
      if (!v) return std::nullopt;
      out.push_back(*v);
    }
    return out;
  }

  const json* array(const json& obj, const std::string& path, const char* key, bool required) {
    const json* j = field(obj, path, key, required);
    if (j && !j->is_array()) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs an array, got ") + type_name(*j));
      return nullptr;
    }
    return j;
  }

  const json* object(const json& obj, const std::string& path, const char* key, bool required) {
    const json* j = field(obj, path, key, required);
    if (j && !j->is_object()) {
      add(ProblemCode::wrong_type, at(path, key),
          std::string("needs an object, got ") + type_name(*j));
      return nullptr;
    }
    return j;
  }

  template <class E>
  std::optional<E> choice(const json& obj, const std::string& path, const char* key,
                          std::optional<E> (*from)(std::string_view), const char* options) {
    auto s = string(obj, path, key, false);
    if (!s) return std::nullopt;
    auto e = from(*s);
    if (!e) {
      add(ProblemCode::unsupported_feature, at(path, key),
          std::string("'") + *s + "' is not one of " + options);
    }
    return e;
  }

  void layout(const json& j, const std::string& path, Layout& l) {
    only(j, path, {"shape", "count", "sector", "sector_terms", "plateau", "zero_plateau", "names"});
    if (auto s = string(j, path, "shape", false)) {
      auto shape = shape_from_name(*s);
      if (!shape) {
        add(ProblemCode::shape_unknown, at(path, "shape"), std::string("no shape '") + *s + "'");
      } else {
        l.shape = *shape;
      }
    }
    if (auto n = int_field(j, path, "count")) l.count = *n;
    if (auto n = int_field(j, path, "sector_terms")) l.sector_terms = *n;
    if (auto x = number(j, path, "sector", false)) l.sector = *x;
    if (auto x = number(j, path, "plateau", false)) l.plateau = *x;
    if (auto x = number(j, path, "zero_plateau", false)) l.zero_plateau = *x;
    if (const json* names = array(j, path, "names", false)) {
      for (std::size_t i = 0; i < names->size(); ++i) {
        if (!(*names)[i].is_string()) {
          add(ProblemCode::wrong_type, at(at(path, "names"), i), "needs a string");
        } else {
          l.names.push_back((*names)[i].get<std::string>());
        }
      }
    }
  }

  void variable(const json& j, const std::string& path, Variable& v, bool is_output) {
    if (!j.is_object()) {
      add(ProblemCode::wrong_type, path, std::string("needs an object, got ") + type_name(j));
      return;
    }
    if (is_output) {
      only(j, path,
           {"name", "unit", "description", "range", "layout", "terms", "defuzzifier", "default"});
    } else {
      only(j, path, {"name", "unit", "description", "range", "layout", "terms"});
    }
    if (auto s = string(j, path, "name", true)) v.name = *s;
    if (auto s = string(j, path, "unit", false)) v.unit = *s;
    if (auto s = string(j, path, "description", false)) v.description = *s;
    if (auto r = numbers(j, path, "range", true)) {
      if (r->size() != 2) {
        add(ProblemCode::wrong_type, at(path, "range"), "needs [min, max]");
      } else {
        v.min = (*r)[0];
        v.max = (*r)[1];
      }
    }
    if (const json* l = object(j, path, "layout", false)) {
      v.layout.emplace();
      layout(*l, at(path, "layout"), *v.layout);
    }
    if (const json* ts = array(j, path, "terms", false)) {
      for (std::size_t k = 0; k < ts->size(); ++k) {
        const json& t = (*ts)[k];
        const std::string tp = at(at(path, "terms"), k);
        if (!t.is_object()) {
          add(ProblemCode::wrong_type, tp, "needs an object");
          continue;
        }
        only(t, tp, {"name", "shape", "params"});
        Term term;
        if (auto s = string(t, tp, "name", true)) term.name = *s;
        if (auto s = string(t, tp, "shape", true)) {
          auto shape = shape_from_name(*s);
          if (!shape) {
            add(ProblemCode::shape_unknown, at(tp, "shape"),
                std::string("no shape '") + *s +
                    "' (triangle, trapezoid, gaussian, bell, sigmoid, singleton)");
          } else {
            term.shape = *shape;
          }
        }
        if (auto p = numbers(t, tp, "params", true)) term.params = *p;
        v.terms.push_back(std::move(term));
      }
    }
  }
};

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// ---- Writing
// --------------------------------------------------------------------------------------

std::string quoted(const std::string& s) {
  return json(s).dump();
}

std::string num(double v) {
  return std::isfinite(v) ? format_number(v) : "null";
}

std::string numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += i ? ", " : "";
    s += num(v[i]);
  }
  return s + "]";
}

void write_variable(std::ostringstream& o, const Variable& v, const OutputVariable* out,
                    bool last) {
  o << "    {\n      \"name\": " << quoted(v.name) << ",\n";
  if (!v.unit.empty()) o << "      \"unit\": " << quoted(v.unit) << ",\n";
  if (!v.description.empty()) o << "      \"description\": " << quoted(v.description) << ",\n";
  o << "      \"range\": " << numbers({v.min, v.max});
  if (out) {
    o << ",\n      \"defuzzifier\": " << quoted(std::string(name_of(out->defuzzifier)));
    if (!std::isnan(out->default_value)) o << ",\n      \"default\": " << num(out->default_value);
  }
  if (v.layout) {
    const Layout& l = *v.layout;
    o << ",\n      \"layout\": {\"shape\": " << quoted(std::string(shape_name(l.shape)))
      << ", \"count\": " << l.count << ", \"sector\": " << num(l.sector)
      << ", \"sector_terms\": " << l.sector_terms;
    if (l.shape == Shape::trapezoid || l.plateau != 0) o << ", \"plateau\": " << num(l.plateau);
    if (l.zero_plateau) o << ", \"zero_plateau\": " << num(*l.zero_plateau);
    if (!l.names.empty()) {
      o << ", \"names\": [";
      for (std::size_t i = 0; i < l.names.size(); ++i) o << (i ? ", " : "") << quoted(l.names[i]);
      o << "]";
    }
    o << "}";
  }
  if (!v.terms.empty() || !v.layout) {
    o << ",\n      \"terms\": [\n";
    std::size_t width = 0;
    for (const Term& t : v.terms) width = std::max(width, quoted(t.name).size());
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const Term& t = v.terms[k];
      const std::string name = quoted(t.name) + ",";
      o << "        {\"name\": " << name << std::string(width + 1 - name.size() + 1, ' ')
        << "\"shape\": " << quoted(std::string(shape_name(t.shape)))
        << ", \"params\": " << numbers(t.params) << "}" << (k + 1 < v.terms.size() ? "," : "")
        << "\n";
    }
    o << "      ]";
  }
  o << "\n    }" << (last ? "" : ",") << "\n";
}

}  // namespace

Result<Definition> from_json(std::string_view text) {
  // nlohmann::json refuses invalid UTF-8 too, but its message quotes the bad bytes, and a
  // problem's message must itself be text that JSON (a flight log, an ack) can carry.
  if (const std::size_t bad = detail::invalid_utf8_at(text); bad != std::string_view::npos) {
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
    return Problem{ProblemCode::syntax, "",
                   std::string("line ") + std::to_string(line) + ": " +
                       detail::invalid_utf8_message(bad, static_cast<unsigned char>(text[bad]))};
  }
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    // e.what(): "[json.exception.parse_error.101] parse error at line 3, column 5: ...", or
    // out_of_range.406 for a number beyond a double ("number overflow parsing '1e999'").
    std::string what = e.what();
    const auto p = what.find("] ");
    return Problem{ProblemCode::syntax, "", p == std::string::npos ? what : what.substr(p + 2)};
  }
  if (!j.is_object()) return Problem{ProblemCode::wrong_type, "", "a controller is a JSON object"};
  Reader r;
  Definition d;
  const auto schema =
      r.integer(j, "", "schema_version", true, std::numeric_limits<std::int64_t>::min(),
                std::numeric_limits<std::int64_t>::max());
  if (schema && (*schema < 1 || *schema > kSchemaVersion)) {
    return Problem{ProblemCode::schema_version, "schema_version",
                   std::string("schema version ") + std::to_string(*schema) +
                       " is not supported (this build " + "reads 1.." +
                       std::to_string(kSchemaVersion) + ")"};
  }
  r.only(j, "",
         {"schema_version", "name", "version", "description", "operators", "inputs", "outputs",
          "table", "rules"});
  if (auto s = r.string(j, "", "name", true)) d.name = *s;
  if (auto s = r.string(j, "", "description", false)) d.description = *s;
  if (auto v = r.unsigned_integer(j, "", "version", true)) d.version = *v;
  if (const json* ops = r.object(j, "", "operators", false)) {
    r.only(*ops, "operators", {"and", "or", "implication", "aggregation"});
    if (auto e = r.choice<AndOp>(*ops, "operators", "and", and_op_from_name, "min, product")) {
      d.operators.and_op = *e;
    }
    if (auto e =
            r.choice<OrOp>(*ops, "operators", "or", or_op_from_name, "max, probabilistic_sum")) {
      d.operators.or_op = *e;
    }
    if (auto e = r.choice<Implication>(*ops, "operators", "implication", implication_from_name,
                                       "min, product")) {
      d.operators.implication = *e;
    }
    if (auto e = r.choice<Aggregation>(*ops, "operators", "aggregation", aggregation_from_name,
                                       "max, bounded_sum")) {
      d.operators.aggregation = *e;
    }
  }
  if (const json* ins = r.array(j, "", "inputs", true)) {
    for (std::size_t i = 0; i < ins->size(); ++i) {
      Variable v;
      r.variable((*ins)[i], at("inputs", i), v, false);
      d.inputs.push_back(std::move(v));
    }
  }
  if (const json* outs = r.array(j, "", "outputs", true)) {
    for (std::size_t i = 0; i < outs->size(); ++i) {
      OutputVariable v;
      const json& o = (*outs)[i];
      r.variable(o, at("outputs", i), v, true);
      if (o.is_object()) {
        if (auto e = r.choice<Defuzzifier>(
                o, at("outputs", i), "defuzzifier", defuzzifier_from_name,
                "centroid, bisector, mean_of_maximum, smallest_of_maximum, largest_of_maximum, "
                "weighted_average")) {
          v.defuzzifier = *e;
        }
        if (auto x = r.number(o, at("outputs", i), "default", false)) v.default_value = *x;
      }
      d.outputs.push_back(std::move(v));
    }
  }
  if (const json* t = r.object(j, "", "table", false)) {
    r.only(*t, "table", {"rows", "columns", "output", "cells"});
    Table table;
    if (auto s = r.string(*t, "table", "rows", true)) table.rows = *s;
    if (auto s = r.string(*t, "table", "columns", true)) table.columns = *s;
    if (auto s = r.string(*t, "table", "output", true)) table.output = *s;
    if (const json* cells = r.array(*t, "table", "cells", true)) {
      for (std::size_t k = 0; k < cells->size(); ++k) {
        const json& row = (*cells)[k];
        if (row.is_string()) {
          table.cells.push_back(split_words(row.get<std::string>()));
        } else if (row.is_array() && std::all_of(row.begin(), row.end(),
                                                 [](const json& c) { return c.is_string(); })) {
          table.cells.push_back(row.get<std::vector<std::string>>());
        } else {
          r.add(ProblemCode::wrong_type, at("table.cells", k),
                "a row is a string of term names or an array of them");
          table.cells.emplace_back();
        }
      }
    }
    d.table = std::move(table);
  }
  if (const json* rules = r.array(j, "", "rules", false)) {
    for (std::size_t k = 0; k < rules->size(); ++k) {
      const json& rj = (*rules)[k];
      if (!rj.is_string()) {
        r.add(ProblemCode::wrong_type, at("rules", k), "a rule is a string: if ... then ...");
        continue;
      }
      auto rule = parse_rule(rj.get<std::string>());
      if (!rule) {
        r.add(rule.problems().front().code, at("rules", k), rule.problems().front().message);
        continue;
      }
      d.rules.push_back(std::move(*rule));
    }
  }
  if (!r.problems.empty()) return std::move(r.problems);
  return d;
}

std::string to_json(const Definition& d) {
  std::ostringstream o;
  o << "{\n  \"schema_version\": " << kSchemaVersion << ",\n  \"name\": " << quoted(d.name)
    << ",\n  \"version\": " << d.version << ",\n";
  if (!d.description.empty()) o << "  \"description\": " << quoted(d.description) << ",\n";
  o << "  \"operators\": {\"and\": " << quoted(std::string(name_of(d.operators.and_op)))
    << ", \"or\": " << quoted(std::string(name_of(d.operators.or_op)))
    << ", \"implication\": " << quoted(std::string(name_of(d.operators.implication)))
    << ", \"aggregation\": " << quoted(std::string(name_of(d.operators.aggregation))) << "},\n";
  o << "  \"inputs\": [\n";
  for (std::size_t i = 0; i < d.inputs.size(); ++i) {
    write_variable(o, d.inputs[i], nullptr, i + 1 == d.inputs.size());
  }
  o << "  ],\n  \"outputs\": [\n";
  for (std::size_t i = 0; i < d.outputs.size(); ++i) {
    write_variable(o, d.outputs[i], &d.outputs[i], i + 1 == d.outputs.size());
  }
  o << "  ]";
  if (d.table) {
    const Table& t = *d.table;
    o << ",\n  \"table\": {\n    \"rows\": " << quoted(t.rows)
      << ",\n    \"columns\": " << quoted(t.columns) << ",\n    \"output\": " << quoted(t.output)
      << ",\n    \"cells\": [\n";
    std::size_t width = 0;
    for (const auto& row : t.cells) {
      for (const auto& c : row) width = std::max(width, c.size());
    }
    for (std::size_t r = 0; r < t.cells.size(); ++r) {
      std::string line;
      for (std::size_t c = 0; c < t.cells[r].size(); ++c) {
        std::string cell = t.cells[r][c];
        if (c + 1 < t.cells[r].size()) cell.resize(width + 1, ' ');
        line += cell;
      }
      o << "      " << quoted(line) << (r + 1 < t.cells.size() ? "," : "") << "\n";
    }
    o << "    ]\n  }";
  }
  if (!d.rules.empty()) {
    o << ",\n  \"rules\": [\n";
    for (std::size_t k = 0; k < d.rules.size(); ++k) {
      o << "    " << quoted(format_rule(d.rules[k])) << (k + 1 < d.rules.size() ? "," : "") << "\n";
    }
    o << "  ]";
  }
  o << "\n}\n";
  return o.str();
}

}  // namespace vireo::fuzzy_io
