/// @file
/// Reading YAML configuration with errors that name the file, the line and the field
/// (design.md §2 rule 6): "manual.yaml:14: field 'pilot.roll_amplitude_deg': expected a number,
/// got 'x'". Unknown keys are errors too, so a typo does not silently fall back to a default.
/// Used by the scenario parser (sim/) and the sensor.yaml reader (io/).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace vireo::text::yaml {

/// The one error type of these readers; `what()` is the full message.
class FieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "source:line: field 'path': reason" (line 1-based; 0 = unknown, then left out).
std::string field_message(const std::string& source, int line, const std::string& path,
                          const std::string& reason);

/// Parses a whole YAML document; syntax errors become a FieldError with the line.
YAML::Node load_document(const std::string& text, const std::string& source);

/// A YAML mapping being read. Every key read is remembered; `finish()` rejects the others.
class Map {
 public:
  /// Throws FieldError when `node` is not a mapping (a null node is an empty mapping).
  Map(const YAML::Node& node, std::string source, std::string path);

  bool has(const std::string& key) const;
  int line() const { return line_; }
  int line(const std::string& key) const;
  const std::string& source() const { return source_; }
  std::string path(const std::string& key) const;

  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  /// A finite number in [lo, hi].
  double number_in(const std::string& key, double fallback, double lo, double hi);
  long integer(const std::string& key);
  long integer(const std::string& key, long fallback);
  std::string text(const std::string& key);
  std::string text(const std::string& key, const std::string& fallback);
  bool boolean(const std::string& key, bool fallback);
  /// A flow or block list of numbers; `count` >= 0 demands exactly that many.
  std::vector<double> numbers(const std::string& key, int count = -1);
  std::optional<std::vector<double>> numbers_if(const std::string& key, int count = -1);
  Map map(const std::string& key);
  std::optional<Map> map_if(const std::string& key);
  /// The raw node (marked as read).
  YAML::Node node(const std::string& key);
  /// Throws for the first key that was never read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  [[noreturn]] void fail_here(const std::string& reason) const;

 private:
  YAML::Node get(const std::string& key);

  YAML::Node node_;
  std::string source_;
  std::string path_;
  int line_;
  std::set<std::string> used_;
};

/// Element `i` of a sequence as a Map (path "key[i]").
Map element(const YAML::Node& seq, std::size_t i, const std::string& source,
            const std::string& path);
/// A number out of a scalar node, or FieldError at its line.
double as_number(const YAML::Node& n, const std::string& source, const std::string& path);

}  // namespace vireo::text::yaml
