/// @file
/// The CSV columns of a channel, from its JSON Schema: one column per leaf field, nested names
/// joined with '.', arrays as name[i] up to the longest array in the channel, and each name
/// carrying its unit (the description's "[unit]") as a suffix unless it already ends with it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"

namespace vireo::logread {

/// A property of the schema and the columns it spans.
struct ColumnNode {
  enum class Kind { leaf, object, array };
  Kind kind = Kind::leaf;
  std::string name;                  ///< the property's name ("" for an array's item)
  std::string unit;                  ///< suffix-safe ("px", "pct", "px_per_frame"); may be ""
  std::vector<ColumnNode> children;  ///< object: its properties in order; array: its item
  std::size_t max_items = 0;         ///< array: the longest seen (set by measuring)
  std::size_t width = 0;             ///< columns spanned (set by layout)
  std::size_t offset = 0;            ///< first column, relative to the parent's (set by layout)
};

/// The tree of an object schema's properties, in the schema's order; an error says what is not
/// an object schema.
base::Result<ColumnNode, std::string> column_tree(std::string_view schema_json);

bool has_arrays(const ColumnNode& node);
/// Widths and offsets, once every array's max_items is known.
void layout(ColumnNode& node);
/// The names of the columns, in order (layout first).
std::vector<std::string> column_names(const ColumnNode& root);

/// The unit at the end of a description ("target centre [px]" -> "px"), made safe for a column
/// name: "%" -> "pct", "m/s" -> "mps", "rad/s" -> "radps", "count" -> "cnt" (the spellings
/// Vireo's field names use), else '/' -> "_per_" and characters but letters, digits, '_' dropped.
std::string unit_of(std::string_view description);
/// name + "_" + unit, unless name already ends with it ("u_px" + "px" stays "u_px"; compared
/// without case, so "rate_hz" + "Hz" stays).
std::string with_unit(const std::string& name, std::string_view unit);

}  // namespace vireo::logread
