/// @file
/// The flight log's message encoding (issue 17, docs/log-format.md): each link message as one JSON
/// object, its JSON Schema, and the way back, all three walked from the schema's visit()
/// (protocol/schema.h). A field added to the link is thereby logged, described and read back with
/// no second list to keep in step. JSON with a JSON Schema per channel is what Foxglove,
/// Lichtblick and PlotJuggler decode from MCAP.
///
/// The mapping, exact both ways for finite values:
/// - integers and enums (their codes) as JSON integers;
/// - floats and doubles as JSON numbers, a float written as the shortest text that reads back to
///   the same float (0.1f is 0.1, not 0.100000001); NaN and infinities as null (JSON has none),
///   read back as NaN;
/// - strings as strings (bytes that are not UTF-8 are replaced when the text is written);
/// - byte lists (rule firing strengths, hashes, bodies) as arrays of integers 0..255;
/// - nested structs as objects (fields in the schema's order), lists of them as arrays.
/// Reading checks every field: present, of its type, in range, within the schema's bound.
///
/// Pure: no I/O. Thread-safe (no state).
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/result.h"
#include "protocol/schema.h"
#include "protocol/wire.h"

namespace vireo::logjson {

/// Objects keep the schema's field order (a log read by eye reads like the schema).
using Json = nlohmann::ordered_json;

/// `value` as the double a JSON number holds: the shortest decimal that reads back to `value`.
double json_number(float value);
/// One line of JSON text (no spaces), UTF-8 errors replaced.
std::string dump(const Json& j);

namespace detail {

class Encoder {
 public:
  explicit Encoder(Json& out) : out_(out) {}
  template <class T>
  void operator()(const char* name, const T& field, const char*, const char*) {
    out_[name] = encode(field);
  }

  template <class T>
  static Json encode(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      return v;
    } else if constexpr (std::is_enum_v<T>) {
      return static_cast<std::underlying_type_t<T>>(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) return nullptr;
      if constexpr (std::is_same_v<T, float>) return json_number(v);
      return v;
    } else if constexpr (std::is_integral_v<T>) {
      return v;
    } else if constexpr (protocol::Visitable<T>) {
      Json j = Json::object();
      Encoder e(j);
      const_cast<T&>(v).visit(e);  // visit() is shared with decoders, hence non-const
      return j;
    } else {
      return encode_bounded(v);
    }
  }

 private:
  static Json encode_bounded(const protocol::Bounded<std::string>& s) { return s.value; }
  static Json encode_bounded(const protocol::Bounded<std::vector<std::uint8_t>>& b) {
    return b.value;  // an array of integers
  }
  template <class T>
  static Json encode_bounded(const protocol::Bounded<std::vector<T>>& list) {
    Json a = Json::array();
    for (const T& item : list.value) a.push_back(encode(item));
    return a;
  }
  Json& out_;
};

class Decoder {
 public:
  Decoder(const Json& in, std::string path) : in_(in), path_(std::move(path)) {}
  const std::string& error() const { return error_; }

  template <class T>
  void operator()(const char* name, T&& field, const char*, const char*) {
    if (!error_.empty()) return;
    const std::string where = path_ + name;
    const auto it = in_.find(name);
    if (it == in_.end()) {
      error_ = "field '" + where + "' is missing";
      return;
    }
    error_ = decode(*it, field, where);
  }

  /// "" or why `j` is not a `v`.
  template <class T>
  static std::string decode(const Json& j, T& v, const std::string& where) {
    if constexpr (std::is_same_v<T, bool>) {
      if (!j.is_boolean()) return "field '" + where + "' is not true or false";
      v = j.get<bool>();
    } else if constexpr (std::is_enum_v<T>) {
      std::underlying_type_t<T> raw{};
      if (auto e = decode(j, raw, where); !e.empty()) return e;
      v = static_cast<T>(raw);
      if (!protocol::is_known(v)) return "field '" + where + "': unknown code " + j.dump();
    } else if constexpr (std::is_floating_point_v<T>) {
      if (j.is_null()) {
        v = std::numeric_limits<T>::quiet_NaN();
      } else if (j.is_number()) {
        v = static_cast<T>(j.get<double>());
      } else {
        return "field '" + where + "' is not a number";
      }
    } else if constexpr (std::is_integral_v<T>) {
      if (!j.is_number_integer()) return "field '" + where + "' is not an integer";
      // std::in_range compares across signedness without conversion surprises.
      const bool fits = j.is_number_unsigned() ? std::in_range<T>(j.get<std::uint64_t>())
                                               : std::in_range<T>(j.get<std::int64_t>());
      if (!fits) return "field '" + where + "': " + j.dump() + " is out of range";
      v = j.is_number_unsigned() ? static_cast<T>(j.get<std::uint64_t>())
                                 : static_cast<T>(j.get<std::int64_t>());
    } else if constexpr (protocol::Visitable<std::remove_cvref_t<T>>) {
      if (!j.is_object()) return "field '" + where + "' is not an object";
      Decoder d(j, where.empty() ? "" : where + ".");
      v.visit(d);
      return d.error();
    } else {
      return decode_bounded(j, v, where);
    }
    return {};
  }

 private:
  static std::string decode_bounded(const Json& j, protocol::Bounded<std::string> s,
                                    const std::string& where) {
    if (!j.is_string()) return "field '" + where + "' is not a string";
    s.value = j.get<std::string>();
    if (s.value.size() > s.bound) {
      return "field '" + where + "' is longer than " + std::to_string(s.bound) + " bytes";
    }
    return {};
  }
  template <class T>
  static std::string decode_bounded(const Json& j, protocol::Bounded<std::vector<T>> list,
                                    const std::string& where) {
    if (!j.is_array()) return "field '" + where + "' is not a list";
    if (j.size() > list.bound) {
      return "field '" + where + "' has more than " + std::to_string(list.bound) + " entries";
    }
    list.value.assign(j.size(), T{});
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string at = where + "[" + std::to_string(i) + "]";
      if (auto e = decode(j[i], list.value[i], at); !e.empty()) return e;
    }
    return {};
  }
  const Json& in_;
  std::string path_;
  std::string error_;
};

/// The JSON Schema of each field: its JSON type, range, bound, unit and description.
class SchemaWriter {
 public:
  explicit SchemaWriter(Json& object) : object_(object) {
    object_["type"] = "object";
    object_["properties"] = Json::object();
    object_["required"] = Json::array();
  }
  template <class T>
  void operator()(const char* name, const T& field, const char* unit, const char* description) {
    Json p = schema(field);
    std::string text = description;
    if (*unit) text += std::string(" [") + unit + "]";
    p["description"] = text;
    object_["properties"][name] = std::move(p);
    object_["required"].push_back(name);
  }

  template <class T>
  static Json schema(const T&) {
    if constexpr (std::is_same_v<T, bool>) {
      return {{"type", "boolean"}};
    } else if constexpr (std::is_enum_v<T>) {
      // The codes this version knows (protocol::is_known), listed.
      using U = std::underlying_type_t<T>;
      static_assert(sizeof(U) == 1, "enum codes are listed by trying all 256");
      Json codes = Json::array();
      for (int c = std::numeric_limits<U>::min(); c <= std::numeric_limits<U>::max(); ++c) {
        if (protocol::is_known(static_cast<T>(c))) codes.push_back(c);
      }
      return {{"type", "integer"}, {"enum", codes}};
    } else if constexpr (std::is_floating_point_v<T>) {
      return {{"type", Json::array({"number", "null"})}};
    } else if constexpr (std::is_integral_v<T>) {
      return {{"type", "integer"},
              {"minimum", std::numeric_limits<T>::min()},
              {"maximum", std::numeric_limits<T>::max()}};
    } else if constexpr (protocol::Visitable<T>) {
      Json j;
      SchemaWriter w(j);
      T sample{};
      sample.visit(w);
      return j;
    } else {
      static_assert(sizeof(T) == 0, "a field type the log encoding does not know");
    }
  }

  static Json schema(const protocol::Bounded<std::string>& s) {
    return {{"type", "string"}, {"maxLength", s.bound}};
  }
  template <class T>
  static Json schema(const protocol::Bounded<std::vector<T>>& list) {
    return {{"type", "array"}, {"maxItems", list.bound}, {"items", schema(T{})}};
  }

 private:
  Json& object_;
};

}  // namespace detail

/// `message` as a JSON object.
template <class T>
Json to_json(const T& message) {
  return detail::Encoder::encode(message);
}

/// A message of type T from a JSON object, or why not ("field 'loops[2].name' is missing").
template <class T>
base::Result<T, std::string> from_json(const Json& j) {
  T value{};
  if (const std::string e = detail::Decoder::decode(j, value, ""); !e.empty()) return e;
  return value;
}

/// The JSON Schema (draft 2020-12) of T's JSON object, titled and described.
template <class T>
Json json_schema(std::string_view title, std::string_view description) {
  Json j;
  detail::SchemaWriter w(j);
  T sample{};
  sample.visit(w);
  j["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  j["title"] = title;
  j["description"] = description;
  return j;
}

}  // namespace vireo::logjson
