#include "logread/columns.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <utility>

namespace vireo::logread {
namespace {

using Json = nlohmann::ordered_json;

bool is_type(const Json& schema, std::string_view type) {
  const auto it = schema.find("type");
  if (it == schema.end()) return false;
  if (it->is_string()) return *it == type;
  if (it->is_array()) {
    return std::any_of(it->begin(), it->end(), [&](const Json& t) { return t == type; });
  }
  return false;
}

ColumnNode node_of(const std::string& name, const Json& schema) {
  ColumnNode node;
  node.name = name;
  if (const auto d = schema.find("description"); d != schema.end() && d->is_string()) {
    node.unit = unit_of(d->get<std::string>());
  }
  if (is_type(schema, "object") && schema.contains("properties") &&
      schema["properties"].is_object()) {
    node.kind = ColumnNode::Kind::object;
    for (const auto& [key, value] : schema["properties"].items()) {
      node.children.push_back(node_of(key, value));
    }
  } else if (is_type(schema, "array")) {
    node.kind = ColumnNode::Kind::array;
    const auto items = schema.find("items");
    node.children.push_back(node_of("", items != schema.end() ? *items : Json::object()));
  }
  return node;
}

void names_of(const ColumnNode& node, const std::string& prefix, std::vector<std::string>& out) {
  switch (node.kind) {
    case ColumnNode::Kind::leaf:
      out.push_back(prefix + with_unit(node.name, node.unit));
      break;
    case ColumnNode::Kind::object:
      for (const auto& c : node.children) {
        names_of(c, node.name.empty() ? prefix : prefix + node.name + ".", out);
      }
      break;
    case ColumnNode::Kind::array: {
      const ColumnNode& item = node.children[0];
      for (std::size_t i = 0; i < node.max_items; ++i) {
        const std::string at =
            prefix + with_unit(node.name, node.unit) + "[" + std::to_string(i) + "]";
        if (item.kind == ColumnNode::Kind::leaf) {
          out.push_back(at);  // the array's unit names its numbers
        } else {
          names_of(item, at + (item.kind == ColumnNode::Kind::object ? "." : ""), out);
        }
      }
      break;
    }
  }
}

}  // namespace

base::Result<ColumnNode, std::string> column_tree(std::string_view schema_json) {
  const Json schema = Json::parse(schema_json, nullptr, false);
  if (schema.is_discarded()) return std::string("the schema is not JSON");
  if (!is_type(schema, "object") || !schema.contains("properties")) {
    return std::string("the schema is not an object schema with properties");
  }
  ColumnNode root = node_of("", schema);
  root.unit.clear();
  return root;
}

bool has_arrays(const ColumnNode& node) {
  if (node.kind == ColumnNode::Kind::array) return true;
  return std::any_of(node.children.begin(), node.children.end(),
                     [](const ColumnNode& c) { return has_arrays(c); });
}

void layout(ColumnNode& node) {
  switch (node.kind) {
    case ColumnNode::Kind::leaf:
      node.width = 1;
      break;
    case ColumnNode::Kind::object:
      node.width = 0;
      for (auto& c : node.children) {
        layout(c);
        c.offset = node.width;
        node.width += c.width;
      }
      break;
    case ColumnNode::Kind::array:
      layout(node.children[0]);
      node.width = node.max_items * node.children[0].width;
      break;
  }
}

std::vector<std::string> column_names(const ColumnNode& root) {
  std::vector<std::string> out;
  names_of(root, "", out);
  return out;
}

std::string unit_of(std::string_view description) {
  while (!description.empty() && description.back() == ' ') description.remove_suffix(1);
  if (!description.ends_with(']')) return "";
  const auto open = description.rfind('[');
  if (open == std::string_view::npos) return "";
  const std::string_view raw = description.substr(open + 1, description.size() - open - 2);
  // The spellings Vireo's own field names use (vn_mps, pan_move_cnt, cpu_load_pct).
  static constexpr std::pair<std::string_view, std::string_view> kSpelled[] = {
      {"%", "pct"}, {"m/s", "mps"}, {"rad/s", "radps"}, {"count", "cnt"}};
  for (const auto& [unit, spelled] : kSpelled) {
    if (raw == unit) return std::string(spelled);
  }
  std::string unit;
  for (char c : raw) {
    if (c == '%') {
      unit += "pct";
    } else if (c == '/') {
      unit += "_per_";
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      unit += c;
    }
  }
  return unit;
}

std::string with_unit(const std::string& name, std::string_view unit) {
  if (unit.empty()) return name;
  auto lower = [](std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string n = lower(name), u = lower(unit);
  if (n == u || n.ends_with("_" + u)) return name;
  return name.empty() ? std::string(unit) : name + "_" + std::string(unit);
}

}  // namespace vireo::logread
