/// @file
/// Several controllers evaluated together, in parallel (pan, tilt and heading on the same
/// tracker signals) or in series (one controller's output feeding the next one's input).
///
/// Signals are named values: the externals the caller provides, then each stage's outputs as
/// "stage.output". Stages run in order; each input of a stage reads the signal it is bound to
/// (by default the external of the input's own name), which may be an earlier stage's output, so
/// a series is a binding and there can be no cycle.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy/problem.h"

namespace vireo::fuzzy {

struct Stage {
  std::string name;
  std::shared_ptr<const Controller> controller;
  /// input variable -> signal; inputs not listed read the signal named like themselves.
  std::vector<std::pair<std::string, std::string>> bindings;
};

class System {
 public:
  static Result<System> build(std::vector<std::string> externals, std::vector<Stage> stages);

  const std::vector<std::string>& signal_names() const { return signals_; }
  std::size_t signal_count() const { return signals_.size(); }
  std::optional<std::size_t> signal_index(std::string_view name) const;
  const std::vector<Stage>& stages() const { return stages_; }

  /// Reads the externals from `signals` (size signal_count()) and writes every stage's outputs
  /// into it. `reports`, when not empty, gets one report per stage.
  /// Real-time: no allocation, no exceptions. Thread safety: const, like Controller.
  void evaluate(std::span<double> signals, std::span<EvaluationReport> reports = {}) const noexcept;

 private:
  struct Wiring {
    std::vector<std::size_t> inputs;  ///< signal index per controller input
    std::size_t first_output = 0;     ///< signal index of the controller's output 0
  };
  std::vector<std::string> signals_;
  std::vector<Stage> stages_;
  std::vector<Wiring> wiring_;
};

}  // namespace vireo::fuzzy
