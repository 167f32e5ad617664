/// @file
/// Reading the servoing controllers from a directory (--controllers DIR) at start-up.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "base/result.h"
#include "control/controller_set.h"

namespace vireo::runtime {

/// DIR/pan.json, DIR/tilt.json, DIR/heading.json, or every reason they cannot run
/// ("DIR/tilt.json: cannot read", "DIR/pan.json: inputs[0].range: ...").
base::Result<std::unique_ptr<control::ControllerSet>, std::string> load_controllers(
    const std::filesystem::path& dir);

}  // namespace vireo::runtime
