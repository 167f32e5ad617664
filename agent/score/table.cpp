#include "score/table.h"

#include <fstream>

namespace vireo::score {

base::Result<Table, std::string> read_table(const std::string& path,
                                            const std::vector<std::string>& needed) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return path + ": cannot read";
  auto t = text::read_csv(in, path);
  if (!t) return t.error();
  for (const std::string& n : needed) {
    if (auto c = t->columns.require(n); !c) return c.error();
  }
  return t;
}

base::Result<std::int64_t, std::string> Columns::stamp_ns(std::size_t r,
                                                          const std::string& name) const {
  const std::size_t c = *t_.columns.find(name);
  const text::CsvRow& row = t_.rows[r];
  if (c >= row.fields.size()) return t_.columns.message(row.line, c, "missing");
  auto v = text::parse_int64(row.fields[c], 0);
  if (!v) {
    return t_.columns.message(
        row.line, c, "'" + row.fields[c] + "' is not a time (an integer of ns, 0 or more)");
  }
  return *v;
}

base::Result<double, std::string> Columns::number(std::size_t r, const std::string& name) const {
  return t_.columns.number(t_.rows[r], *t_.columns.find(name), text::NanPolicy::allow_nan);
}

}  // namespace vireo::score
