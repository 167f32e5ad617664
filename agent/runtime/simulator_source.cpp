#include "runtime/simulator_source.h"

#include <memory>

#include "sim/source.h"

namespace vireo::runtime {

base::Result<SourcePump::Factory, std::string> simulator_source(const AgentOptions& options) {
  auto scenario = sim::load_scenario(options.scenario, options.scenarios_dir);
  if (!scenario) return scenario.error();
  sim::SimulatorOptions so;
  so.seed = options.seed.value_or(scenario->seed);
  so.duration_s = options.duration_s;
  auto s = std::make_shared<sim::Scenario>(std::move(*scenario));
  // Building the world takes a fraction of a second: on the source thread.
  return SourcePump::Factory(
      [s, so]() -> base::Result<std::unique_ptr<sensor::FrameSource>, std::string> {
        return std::unique_ptr<sensor::FrameSource>(std::make_unique<sim::SimulatorSource>(*s, so));
      });
}

}  // namespace vireo::runtime
