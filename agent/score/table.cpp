#include "score/table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace vireo::score {
namespace {

// Splits one CSV line; fields keep no surrounding spaces.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream in(line);
  while (std::getline(in, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

base::Result<Table, std::string> read_table(const std::string& path,
                                            const std::vector<std::string>& needed) {
  std::ifstream in(path);
  if (!in) return path + ": cannot read";
  Table t;
  std::string line;
  if (!std::getline(in, line)) return path + ": empty";
  t.header = fields_of(line);
  for (const std::string& n : needed) {
    if (std::find(t.header.begin(), t.header.end(), n) == t.header.end()) {
      return path + ":1: no column '" + n + "'";
    }
  }
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    t.rows.push_back(fields_of(line));
    t.line_of.push_back(number);
  }
  return t;
}

base::Result<std::int64_t, std::string> Columns::stamp_ns(std::size_t r,
                                                          const std::string& name) const {
  const auto it = std::find(t_.header.begin(), t_.header.end(), name);
  const auto c = static_cast<std::size_t>(it - t_.header.begin());
  const std::string where = path_ + ":" + std::to_string(t_.line_of[r]) + ": " + name + ": ";
  if (c >= t_.rows[r].size()) return where + "missing";
  const std::string& text = t_.rows[r][c];
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc{} || p != text.data() + text.size() || v < 0) {
    return where + "'" + text + "' is not a time (an integer of ns, 0 or more)";
  }
  return v;
}

bool Columns::has(const std::string& name) const {
  return std::find(t_.header.begin(), t_.header.end(), name) != t_.header.end();
}

base::Result<double, std::string> Columns::number(std::size_t r, const std::string& name) const {
  const auto it = std::find(t_.header.begin(), t_.header.end(), name);
  const auto c = static_cast<std::size_t>(it - t_.header.begin());
  const std::string where = path_ + ":" + std::to_string(t_.line_of[r]) + ": " + name + ": ";
  if (c >= t_.rows[r].size()) return where + "missing";
  const std::string& text = t_.rows[r][c];
  if (text == "nan") return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') return where + "'" + text + "' is not a number";
  return v;
}

}  // namespace vireo::score
