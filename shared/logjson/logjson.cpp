#include "logjson/logjson.h"

#include <charconv>

namespace vireo::logjson {

double json_number(float value) {
  // The shortest decimal that reads back to this float, read as a double: a JSON number that
  // prints as that decimal and converts back to the same float.
  // (from_chars, not strtod: the ground station runs in the user's locale.)
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  double out = 0;
  std::from_chars(text, end, out);
  return out;
}

std::string dump(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace vireo::logjson
