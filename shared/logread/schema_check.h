/// @file
/// A JSON value checked against a JSON Schema structurally: type (and type lists), properties
/// (no field the schema does not name), required, items, enum, minimum/maximum, maxItems and
/// maxLength, the keywords logjson's schemas and foxglove.CompressedImage use. Not a full
/// 2020-12 validator ($ref, combinators and formats are not followed).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vireo::logread {

/// Every way `value` breaks `schema`, each naming the field ("field 'loops[2].name' is
/// missing", "field 'u_px' is a string, the schema says number"); empty when it matches.
std::vector<std::string> schema_problems(const nlohmann::ordered_json& value,
                                         const nlohmann::ordered_json& schema);

}  // namespace vireo::logread
