#include "text/yaml_fields.h"

#include <sstream>

#include "text/number.h"

namespace vireo::text::yaml {

namespace {

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;  // a missing key: Mark() would throw
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string quoted(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// YAML allows .inf/.nan; a configuration never means them.
std::optional<double> parse_double(const std::string& s) {
  auto v = text::parse_double(s, NanPolicy::reject);
  if (!v) return std::nullopt;
  return *v;
}

}  // namespace

std::string field_message(const std::string& source, int line, const std::string& path,
                          const std::string& reason) {
  std::ostringstream s;
  s << source;
  if (line > 0) s << ':' << line;
  s << ": ";
  if (!path.empty()) s << "field '" << path << "': ";
  s << reason;
  return s.str();
}

YAML::Node load_document(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FieldError(field_message(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                                   "not valid YAML: " + e.msg));
  }
}

double as_number(const YAML::Node& n, const std::string& source, const std::string& path) {
  if (!n.IsScalar()) {
    throw FieldError(
        field_message(source, line_of(n), path, "expected a number, got " + quoted(n)));
  }
  const auto v = parse_double(n.Scalar());
  if (!v) {
    throw FieldError(
        field_message(source, line_of(n), path, "expected a number, got " + quoted(n)));
  }
  return *v;
}

Map::Map(const YAML::Node& node, std::string source, std::string path)
    : node_(node), source_(std::move(source)), path_(std::move(path)), line_(line_of(node)) {
  if (!node_.IsDefined() || node_.IsNull()) {
    node_ = YAML::Node(YAML::NodeType::Map);
    return;
  }
  if (!node_.IsMap()) {
    throw FieldError(
        field_message(source_, line_, path_, "expected a mapping, got " + quoted(node_)));
  }
}

std::string Map::path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool Map::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

int Map::line(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() ? line_of(n) : line_;
}

void Map::fail(const std::string& key, const std::string& reason) const {
  throw FieldError(field_message(source_, line(key), path(key), reason));
}

void Map::fail_here(const std::string& reason) const {
  throw FieldError(field_message(source_, line_, path_, reason));
}

YAML::Node Map::get(const std::string& key) {
  used_.insert(key);
  const YAML::Node& view = node_;  // const: never inserts a key
  const YAML::Node n = view[key];
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing");
  return n;
}

YAML::Node Map::node(const std::string& key) {
  used_.insert(key);
  const YAML::Node& view = node_;
  return view[key];
}

double Map::number(const std::string& key) {
  return as_number(get(key), source_, path(key));
}

double Map::number(const std::string& key, double fallback) {
  used_.insert(key);
  return has(key) ? number(key) : fallback;
}

double Map::number_in(const std::string& key, double fallback, double lo, double hi) {
  const double v = number(key, fallback);
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "must be within " << lo << ".." << hi << ", got " << v;
    fail(key, s.str());
  }
  return v;
}

long Map::integer(const std::string& key) {
  const YAML::Node n = get(key);
  const base::Result<std::int64_t, std::string> v =
      n.IsScalar() ? parse_int64(n.Scalar()) : std::string("not a scalar");
  if (!v) fail(key, "expected an integer, got " + quoted(n));
  return *v;
}

long Map::integer(const std::string& key, long fallback) {
  used_.insert(key);
  return has(key) ? integer(key) : fallback;
}

std::string Map::text(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "expected text, got " + quoted(n));
  return n.Scalar();
}

std::string Map::text(const std::string& key, const std::string& fallback) {
  used_.insert(key);
  return has(key) ? text(key) : fallback;
}

bool Map::boolean(const std::string& key, bool fallback) {
  used_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = get(key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  fail(key, "expected true or false, got " + quoted(n));
}

std::vector<double> Map::numbers(const std::string& key, int count) {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + quoted(n));
  if (count >= 0 && static_cast<int>(n.size()) != count) {
    fail(key, "expected " + std::to_string(count) + " numbers, got " + std::to_string(n.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(as_number(n[i], source_, path(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::optional<std::vector<double>> Map::numbers_if(const std::string& key, int count) {
  used_.insert(key);
  if (!has(key)) return std::nullopt;
  return numbers(key, count);
}

Map Map::map(const std::string& key) {
  used_.insert(key);
  const YAML::Node& view = node_;
  return Map(view[key], source_, path(key));
}

std::optional<Map> Map::map_if(const std::string& key) {
  used_.insert(key);
  if (!has(key)) return std::nullopt;
  const YAML::Node& view = node_;
  return Map(view[key], source_, path(key));
}

void Map::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (!used_.count(key)) {
      throw FieldError(field_message(source_, line_of(it->first), path(key), "unknown field"));
    }
  }
}

Map element(const YAML::Node& seq, std::size_t i, const std::string& source,
            const std::string& path) {
  return Map(seq[i], source, path + "[" + std::to_string(i) + "]");
}

}  // namespace vireo::text::yaml
