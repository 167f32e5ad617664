#include <fstream>

#include "fuzzy_io/formats.h"
#include "fuzzy_io/text_util.h"

namespace vireo::fuzzy_io {

std::optional<Format> format_of(const std::filesystem::path& path) {
  const std::string ext = detail::lower(path.extension().string());
  if (ext == ".json") return Format::json;
  if (ext == ".fll") return Format::fll;
  if (ext == ".fis") return Format::fis;
  return std::nullopt;
}

Result<Imported> read_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  const auto format = format_of(path);
  if (!format) {
    return Problem{ProblemCode::unsupported_feature, name,
                   "unknown extension: controllers are .json, .fll or .fis files"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Problem{ProblemCode::missing_field, name, "cannot open the file"};
  // One byte more than the bound tells a file that is too large, without reading all of it (it
  // may be /dev/zero).
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) {
    return Problem{ProblemCode::limit_exceeded, name,
                   std::string("more than ") + std::to_string(kMaxFileBytes) +
                       " bytes: a controller file is at most 1 MiB"};
  }
  Result<Imported> r = [&]() -> Result<Imported> {
    switch (*format) {
      case Format::json: {
        auto d = from_json(text);
        if (!d) return d.problems();
        return Imported{std::move(*d), {}};
      }
      case Format::fll:
        return from_fll(text);
      case Format::fis:
        return from_fis(text);
    }
    return Problem{ProblemCode::syntax, "", "unreachable"};
  }();
  if (r) return r;
  Problems named = r.problems();
  for (Problem& p : named) p.field = p.field.empty() ? name : name + ": " + p.field;
  return named;
}

Result<Exported> write_text(const Definition& definition, Format format,
                            const FllOptions& options) {
  switch (format) {
    case Format::json:
      return Exported{to_json(definition), {}};
    case Format::fll:
      return to_fll(definition, options);
    case Format::fis:
      return to_fis(definition);
  }
  return Problem{ProblemCode::syntax, "", "unreachable"};
}

Result<std::vector<std::string>> write_file(const Definition& definition,
                                            const std::filesystem::path& path,
                                            const FllOptions& options) {
  const auto format = format_of(path);
  if (!format) {
    return Problem{ProblemCode::unsupported_feature, path.string(),
                   "unknown extension: controllers are .json, .fll or .fis files"};
  }
  auto text = write_text(definition, *format, options);
  if (!text) return text.problems();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text->text;
  out.close();
  if (!out) return Problem{ProblemCode::missing_field, path.string(), "cannot write the file"};
  return std::move(text->notes);
}

}  // namespace vireo::fuzzy_io
