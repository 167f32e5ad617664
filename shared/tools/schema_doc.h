/// @file
/// Prints the link schema as Markdown tables by walking the same visit() functions as the codec,
/// so docs/protocol.md cannot drift from the code.
#pragma once

#include <string>

namespace vireo::tools {

std::string schema_markdown();

}  // namespace vireo::tools
