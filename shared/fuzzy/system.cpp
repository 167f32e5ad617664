#include "fuzzy/system.h"

#include <array>
#include <set>

#include "fuzzy/validate.h"

namespace vireo::fuzzy {

std::optional<std::size_t> System::signal_index(std::string_view name) const {
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    if (signals_[i] == name) return i;
  }
  return std::nullopt;
}

Result<System> System::build(std::vector<std::string> externals, std::vector<Stage> stages) {
  System s;
  Problems problems;
  s.signals_ = std::move(externals);
  std::set<std::string> seen(s.signals_.begin(), s.signals_.end());
  if (seen.size() != s.signals_.size()) {
    problems.push_back({ProblemCode::name_duplicate, "externals", "two externals share a name"});
  }
  std::set<std::string> stage_names;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& st = stages[k];
    const std::string f = std::string("stages[") + std::to_string(k) + "]";
    if (!st.controller) {
      problems.push_back({ProblemCode::missing_field, f + ".controller", "no controller"});
      continue;
    }
    if (st.name.empty() || !stage_names.insert(st.name).second) {
      problems.push_back(
          {ProblemCode::name_duplicate, f + ".name",
           std::string("stage names must be unique and non-empty: '") + st.name + "'"});
    }
    Wiring w;
    for (std::size_t i = 0; i < st.controller->input_count(); ++i) {
      const std::string& in = st.controller->input(i).name;
      std::string signal = in;
      for (const auto& [var, sig] : st.bindings) {
        if (var == in) signal = sig;
      }
      const auto index = s.signal_index(signal);
      if (!index) {
        problems.push_back({ProblemCode::signal_unknown, f + ".bindings",
                            std::string("input '") + in + "' reads '" + signal +
                                "', which is neither an external nor an earlier stage's output"});
        continue;
      }
      w.inputs.push_back(*index);
    }
    for (const auto& [var, sig] : st.bindings) {
      if (!st.controller->input_index(var)) {
        problems.push_back({ProblemCode::rule_unknown_variable, f + ".bindings",
                            std::string("'") + st.name + "' has no input '" + var + "'"});
      }
    }
    w.first_output = s.signals_.size();
    for (std::size_t j = 0; j < st.controller->output_count(); ++j) {
      s.signals_.push_back(st.name + "." + st.controller->output(j).name);
    }
    s.wiring_.push_back(std::move(w));
  }
  if (!problems.empty()) return problems;
  s.stages_ = std::move(stages);
  return s;
}

void System::evaluate(std::span<double> signals,
                      std::span<EvaluationReport> reports) const noexcept {
  std::array<double, kMaxInputs> in;
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    const Controller& c = *stages_[k].controller;
    const Wiring& w = wiring_[k];
    for (std::size_t i = 0; i < w.inputs.size(); ++i) in[i] = signals[w.inputs[i]];
    const EvaluationReport r = c.evaluate(std::span<const double>(in.data(), w.inputs.size()),
                                          signals.subspan(w.first_output, c.output_count()));
    if (!reports.empty()) reports[k] = r;
  }
}

}  // namespace vireo::fuzzy
