#include "logread/schema_check.h"

#include <algorithm>

namespace vireo::logread {
namespace {

using Json = nlohmann::ordered_json;

std::string type_name(const Json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "boolean";
  if (v.is_number_integer()) return "integer";
  if (v.is_number()) return "number";
  if (v.is_string()) return "string";
  if (v.is_array()) return "array";
  return "object";
}

bool has_type(const Json& v, const std::string& type) {
  const std::string t = type_name(v);
  return t == type || (type == "number" && t == "integer");
}

std::string field(const std::string& path) {
  return "field '" + (path.empty() ? std::string("(the message)") : path) + "'";
}

void check(const Json& v, const Json& schema, const std::string& path,
           std::vector<std::string>& out) {
  if (!schema.is_object()) return;
  if (const auto t = schema.find("type"); t != schema.end()) {
    const std::vector<std::string> types =
        t->is_array() ? t->get<std::vector<std::string>>()
                      : std::vector<std::string>{t->is_string() ? t->get<std::string>() : ""};
    if (std::none_of(types.begin(), types.end(), [&](const auto& ty) { return has_type(v, ty); })) {
      out.push_back(field(path) + " is " + type_name(v) + ", the schema says " + t->dump());
      return;
    }
  }
  if (const auto e = schema.find("enum"); e != schema.end() && e->is_array()) {
    if (std::find(e->begin(), e->end(), v) == e->end()) {
      out.push_back(field(path) + ": " + v.dump() + " is not one of " + e->dump());
    }
  }
  if (v.is_number()) {
    const auto lo = schema.find("minimum"), hi = schema.find("maximum");
    // Compared as the JSON numbers they are: 64-bit limits must not go through double.
    if (lo != schema.end() && lo->is_number() && v < *lo) {
      out.push_back(field(path) + ": " + v.dump() + " is below the minimum " + lo->dump());
    }
    if (hi != schema.end() && hi->is_number() && v > *hi) {
      out.push_back(field(path) + ": " + v.dump() + " is above the maximum " + hi->dump());
    }
  }
  if (v.is_string()) {
    const auto n = schema.find("maxLength");
    // maxLength counts characters; logjson's bound is bytes, which is never fewer.
    if (n != schema.end() && n->is_number_unsigned() &&
        v.get_ref<const std::string&>().size() > n->get<std::size_t>()) {
      std::size_t chars = 0;
      for (unsigned char c : v.get_ref<const std::string&>()) chars += (c & 0xC0) != 0x80;
      if (chars > n->get<std::size_t>()) {
        out.push_back(field(path) + " is longer than " + n->dump() + " characters");
      }
    }
  }
  if (v.is_array()) {
    const auto n = schema.find("maxItems");
    if (n != schema.end() && n->is_number_unsigned() && v.size() > n->get<std::size_t>()) {
      out.push_back(field(path) + " has more than " + n->dump() + " entries");
    }
    if (const auto items = schema.find("items"); items != schema.end()) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        check(v[i], *items, path + "[" + std::to_string(i) + "]", out);
      }
    }
  }
  if (v.is_object()) {
    const std::string prefix = path.empty() ? "" : path + ".";
    const auto props = schema.find("properties");
    if (const auto req = schema.find("required"); req != schema.end() && req->is_array()) {
      for (const auto& name : *req) {
        if (name.is_string() && !v.contains(name.get<std::string>())) {
          out.push_back(field(prefix + name.get<std::string>()) + " is missing");
        }
      }
    }
    if (props != schema.end() && props->is_object()) {
      for (const auto& [key, value] : v.items()) {
        const auto p = props->find(key);
        if (p == props->end()) {
          out.push_back(field(prefix + key) + " is not in the schema");
        } else {
          check(value, *p, prefix + key, out);
        }
      }
    }
  }
}

}  // namespace

std::vector<std::string> schema_problems(const Json& value, const Json& schema) {
  std::vector<std::string> out;
  check(value, schema, "", out);
  return out;
}

}  // namespace vireo::logread
