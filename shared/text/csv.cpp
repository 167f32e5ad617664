#include "text/csv.h"

#include <algorithm>
#include <sstream>

namespace vireo::text {

base::Result<std::vector<std::string>, std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) return std::string("unterminated quote");
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          i += 2;
        } else if (line[i] == '"') {
          ++i;
          break;
        } else {
          field += line[i++];
        }
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',') return std::string("text after a closing quote");
    } else {
      const std::size_t comma = std::min(line.find(',', i), line.size());
      field = std::string(trim(line.substr(i, comma - i)));
      i = comma;
    }
    out.push_back(std::move(field));
    if (i >= line.size()) return out;
    ++i;  // the comma
  }
}

std::optional<std::size_t> CsvColumns::find(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<std::size_t>(it - names.begin());
}

base::Result<std::size_t, std::string> CsvColumns::require(std::string_view name) const {
  if (auto c = find(name)) return *c;
  return message(header_line, std::string::npos, "no column '" + std::string(name) + "'");
}

std::string CsvColumns::message(int line, std::size_t column, std::string_view reason) const {
  std::string s = source;
  if (line > 0) {  // appends: GCC 12 warns (-Wrestrict) on ":" + std::string&&
    s += ':';
    s += std::to_string(line);
  }
  s += ": ";
  if (column != std::string::npos) {
    s += "field '";
    if (column < names.size()) {
      s += names[column];
    } else {
      s += "column ";  // appends: GCC 12 warns (-Wrestrict) on "column " + std::string&&
      s += std::to_string(column + 1);
    }
    s += "': ";
  }
  s += reason;
  return s;
}

base::Result<double, std::string> CsvColumns::number(const CsvRow& row, std::size_t column,
                                                     NanPolicy policy) const {
  if (column >= row.fields.size()) return message(row.line, column, "missing");
  auto v = parse_double(row.fields[column], policy);
  if (!v) return message(row.line, column, v.error());
  return *v;
}

base::Result<std::int64_t, std::string> CsvColumns::integer(const CsvRow& row, std::size_t column,
                                                            std::int64_t lo,
                                                            std::int64_t hi) const {
  if (column >= row.fields.size()) return message(row.line, column, "missing");
  auto v = parse_int64(row.fields[column], lo, hi);
  if (!v) return message(row.line, column, v.error());
  return *v;
}

CsvReader::CsvReader(std::istream& in, std::string source, CsvOptions options)
    : in_(in), options_(options) {
  columns_.source = std::move(source);
}

base::Result<std::optional<CsvRow>, std::string> CsvReader::next() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    const std::string_view content = trim(line);
    if (content.empty()) continue;
    if (options_.comment != 0 && content.front() == options_.comment) continue;
    auto fields = split_csv_line(content);
    if (!fields) return columns_.message(line_, std::string::npos, fields.error());
    return std::optional<CsvRow>(CsvRow{line_, std::move(*fields)});
  }
  return std::optional<CsvRow>();
}

std::optional<std::string> CsvReader::start() {
  if (!options_.header) return std::nullopt;
  auto row = next();
  if (!row) return row.error();
  if (!*row) return columns_.message(0, std::string::npos, "empty");
  columns_.header_line = (*row)->line;
  columns_.names = std::move((*row)->fields);
  return std::nullopt;
}

base::Result<CsvTable, std::string> read_csv(std::istream& in, std::string source,
                                             CsvOptions options) {
  CsvReader reader(in, std::move(source), options);
  if (auto error = reader.start()) return *error;
  CsvTable table;
  for (;;) {
    auto row = reader.next();
    if (!row) return row.error();
    if (!*row) break;
    table.rows.push_back(std::move(**row));
  }
  table.columns = reader.columns();
  return table;
}

base::Result<CsvTable, std::string> parse_csv(std::string_view text, std::string source,
                                              CsvOptions options) {
  std::istringstream in{std::string(text)};
  return read_csv(in, std::move(source), options);
}

}  // namespace vireo::text
