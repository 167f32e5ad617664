/// @file
/// The simulator as the agent's source (`--source sim`). The simulator is one source among the
/// dataset and the cameras, and an optional part of the agent: built with VIREO_WITH_SIM=OFF, the
/// same call says so instead (simulator_source_none.cpp), and datasets and cameras still fly.
///
/// Thread-safety: called on the agent's main thread before the source thread starts; the factory
/// it returns runs on the source thread.
#pragma once

#include <string>

#include "base/result.h"
#include "runtime/options.h"
#include "runtime/source_pump.h"

namespace vireo::runtime {

/// Loads `options.scenario` now (a bad scenario is an error before anything starts) and returns
/// the factory that builds the simulator on the source thread.
base::Result<SourcePump::Factory, std::string> simulator_source(const AgentOptions& options);

}  // namespace vireo::runtime
