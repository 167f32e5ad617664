#include "runtime/controller_files.h"

#include <fstream>
#include <map>

#include "fuzzy_io/formats.h"

namespace vireo::runtime {

base::Result<std::unique_ptr<control::ControllerSet>, std::string> load_controllers(
    const std::filesystem::path& dir) {
  std::map<std::string, std::string> texts, origins;
  std::string errors;
  for (std::string_view name : control::kSlotNames) {
    const std::filesystem::path path = dir / (std::string(name) + ".json");
    std::ifstream in(path, std::ios::binary);
    // The readers' bound (1 MiB); one byte more tells a larger file without reading all of it.
    std::string text(fuzzy_io::kMaxFileBytes + 1, '\0');
    if (in) in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (!in.is_open() || in.bad()) {
      errors += (errors.empty() ? "" : "; ") + path.string() + ": cannot read";
      continue;
    }
    text.resize(static_cast<std::size_t>(in.gcount()));
    if (text.size() > fuzzy_io::kMaxFileBytes) {
      errors += (errors.empty() ? "" : "; ") + path.string() + ": more than " +
                std::to_string(fuzzy_io::kMaxFileBytes) +
                " bytes: a controller file is at most 1 MiB";
      continue;
    }
    texts[std::string(name)] = std::move(text);
    origins[std::string(name)] = path.string();
  }
  if (!errors.empty()) return errors;
  return control::ControllerSet::create(texts, origins);
}

}  // namespace vireo::runtime
