#include "logread/csv_export.h"

#include <algorithm>
#include <charconv>

namespace vireo::logread {
namespace {

// A scanner of one JSON value along the column tree: tokens land in cells, unknown or mistyped
// values are skipped. Returns false on text that is not JSON.
template <class Cell>
class Scanner {
 public:
  Scanner(const char* p, const char* end, std::vector<Cell>* cells)
      : p_(p), end_(end), cells_(cells) {}

  bool value(ColumnNode* node, std::size_t col) {
    ws();
    if (p_ == end_) return false;
    switch (*p_) {
      case '{':
        return object(node && node->kind == ColumnNode::Kind::object ? node : nullptr, col);
      case '[':
        return array(node && node->kind == ColumnNode::Kind::array ? node : nullptr, col);
      case '"': {
        const char* begin = ++p_;
        if (!string_end()) return false;
        put(node, col, begin, p_ - 1, 2);
        return true;
      }
      default: {
        const char* begin = p_;
        while (p_ != end_ && *p_ != ',' && *p_ != '}' && *p_ != ']' && !is_ws(*p_)) ++p_;
        if (p_ == begin) return false;
        const bool null = p_ - begin == 4 && std::equal(begin, p_, "null");
        put(node, col, begin, p_, null ? 0 : 1);
        return true;
      }
    }
  }
  bool at_end() {
    ws();
    return p_ == end_;
  }

 private:
  static bool is_ws(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
  void ws() {
    while (p_ != end_ && is_ws(*p_)) ++p_;
  }
  // p_ just past the opening quote; leaves it past the closing one.
  bool string_end() {
    while (p_ != end_) {
      const char c = *p_++;
      if (c == '"') return true;
      if (c == '\\') {
        if (p_ == end_) return false;
        ++p_;
      }
    }
    return false;
  }
  void put(ColumnNode* node, std::size_t col, const char* b, const char* e, std::uint8_t kind) {
    if (!cells_ || !node || node->kind != ColumnNode::Kind::leaf) return;
    (*cells_)[col] = Cell{b, static_cast<std::uint32_t>(e - b), kind};
  }
  bool object(ColumnNode* node, std::size_t col) {
    ++p_;
    ws();
    if (p_ != end_ && *p_ == '}') return ++p_, true;
    std::size_t next = 0;  // fields come in the schema's order: try the next one first
    for (;;) {
      ws();
      if (p_ == end_ || *p_ != '"') return false;
      const char* key = ++p_;
      if (!string_end()) return false;
      const std::string_view name(key, static_cast<std::size_t>(p_ - 1 - key));
      ws();
      if (p_ == end_ || *p_++ != ':') return false;
      ColumnNode* child = nullptr;
      if (node) {
        auto& kids = node->children;
        if (next < kids.size() && kids[next].name == name) {
          child = &kids[next];
        } else {
          const auto it = std::find_if(kids.begin(), kids.end(),
                                       [&](const ColumnNode& k) { return k.name == name; });
          if (it != kids.end()) child = &*it;
        }
        if (child) next = static_cast<std::size_t>(child - kids.data()) + 1;
      }
      if (!value(child, child ? col + child->offset : 0)) return false;
      ws();
      if (p_ == end_) return false;
      if (*p_ == '}') return ++p_, true;
      if (*p_++ != ',') return false;
    }
  }
  bool array(ColumnNode* node, std::size_t col) {
    ++p_;
    ws();
    if (p_ != end_ && *p_ == ']') return ++p_, true;
    ColumnNode* item = node ? &node->children[0] : nullptr;
    for (std::size_t i = 0;; ++i) {
      if (!cells_ && node) {
        node->max_items = std::max(node->max_items, i + 1);  // measuring
        if (!value(item, 0)) return false;
      } else {
        const bool kept = item && i < node->max_items;
        if (!value(kept ? item : nullptr, kept ? col + i * item->width : 0)) return false;
      }
      ws();
      if (p_ == end_) return false;
      if (*p_ == ']') return ++p_, true;
      if (*p_++ != ',') return false;
    }
  }

  const char* p_;
  const char* end_;
  std::vector<Cell>* cells_;  // null: measuring array lengths only
};

const char* chars(std::span<const std::uint8_t> json) {
  return reinterpret_cast<const char*>(json.data());
}

void append_utf8(std::uint32_t cp, std::string& out) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | cp >> 6);
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | cp >> 12);
    out += static_cast<char>(0x80 | (cp >> 6 & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | cp >> 18);
    out += static_cast<char>(0x80 | (cp >> 12 & 0x3F));
    out += static_cast<char>(0x80 | (cp >> 6 & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::uint32_t hex4(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  if (at + 4 > s.size()) return 0xFFFD;
  const auto [end, ec] = std::from_chars(s.data() + at, s.data() + at + 4, v, 16);
  return ec == std::errc() && end == s.data() + at + 4 ? v : 0xFFFD;
}

}  // namespace

void append_csv_string(std::string_view s, std::string& out) {
  out += '"';
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"') {
      out += "\"\"";
    } else if (c != '\\' || i + 1 == s.size()) {
      out += c;
    } else {
      const char e = s[++i];
      switch (e) {
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          std::uint32_t cp = hex4(s, i + 1);
          i += 4;
          // A surrogate pair: \uD83D\uDE00.
          if (cp >= 0xD800 && cp < 0xDC00 && i + 6 < s.size() && s[i + 1] == '\\' &&
              s[i + 2] == 'u') {
            const std::uint32_t low = hex4(s, i + 3);
            if (low >= 0xDC00 && low < 0xE000) {
              cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
              i += 6;
            }
          }
          append_utf8(cp, out);
          break;
        }
        case '"':
          out += "\"\"";
          break;
        default:
          out += e;  // \\ and \/
      }
    }
  }
  out += '"';
}

base::Result<CsvRows, std::string> CsvRows::for_schema(std::string_view schema_json) {
  auto tree = column_tree(schema_json);
  if (!tree) return tree.error();
  CsvRows rows;
  rows.root_ = std::move(*tree);
  rows.has_arrays_ = has_arrays(rows.root_);
  return rows;
}

bool CsvRows::measure(std::span<const std::uint8_t> json) {
  Scanner<Cell> s(chars(json), chars(json) + json.size(), nullptr);
  return s.value(&root_, 0) && s.at_end();
}

std::string CsvRows::header() {
  layout(root_);
  cells_.assign(root_.width, Cell{});
  std::string out = "log_time_ns";
  for (const std::string& name : column_names(root_)) {
    out += ',';
    if (name.find_first_of(",\"\n") == std::string::npos) {
      out += name;
    } else {
      append_csv_string(name, out);
    }
  }
  out += '\n';
  return out;
}

bool CsvRows::append_row(std::uint64_t log_time_ns, std::span<const std::uint8_t> json,
                         std::string& out) {
  std::fill(cells_.begin(), cells_.end(), Cell{});
  Scanner<Cell> s(chars(json), chars(json) + json.size(), &cells_);
  if (!s.value(&root_, 0) || !s.at_end()) return false;
  char digits[24];
  const auto [end, ec] = std::to_chars(digits, digits + sizeof(digits), log_time_ns);
  out.append(digits, end);
  for (const Cell& c : cells_) {
    out += ',';
    if (c.kind == 1) out.append(c.begin, c.size);
    if (c.kind == 2) append_csv_string({c.begin, c.size}, out);
  }
  out += '\n';
  return true;
}

base::Result<ExportStats, std::string> export_csv(
    const Log& log, std::string_view topic, const std::function<void(std::string_view)>& sink) {
  const flightlog::Channel* channel = log.channel(topic);
  if (!channel) {
    std::string known;
    for (const auto& c : log.channels()) known += (known.empty() ? "" : ", ") + c.topic;
    return log.name() + ": no channel '" + std::string(topic) + "' (channels: " + known + ")";
  }
  const flightlog::Schema* schema = log.schema_of(*channel);
  if (!schema || schema->encoding != "jsonschema") {
    return log.name() + ": channel '" + std::string(topic) + "' has no JSON Schema";
  }
  const std::string_view schema_text(reinterpret_cast<const char*>(schema->data.data()),
                                     schema->data.size());
  auto rows = CsvRows::for_schema(schema_text);
  if (!rows) return log.name() + ": channel '" + std::string(topic) + "': " + rows.error();
  ExportStats stats;
  if (rows->needs_measuring()) {
    stats.problems = log.for_each_message(
        channel->id, [&](const flightlog::MessageView& m) { rows->measure(m.data); });
  }
  sink(rows->header());
  std::string out;
  out.reserve(1 << 20);
  auto problems = log.for_each_message(channel->id, [&](const flightlog::MessageView& m) {
    if (rows->append_row(m.log_time_ns, m.data, out)) {
      ++stats.rows;
    } else {
      stats.problems.push_back(log.name() + ": " + std::string(topic) + " sequence " +
                               std::to_string(m.sequence) + ": not JSON");
    }
    if (out.size() >= (1 << 20) - 4096) {
      sink(out);
      out.clear();
    }
  });
  if (!out.empty()) sink(out);
  if (!rows->needs_measuring()) stats.problems = std::move(problems);
  return stats;
}

}  // namespace vireo::logread
