#include "runtime/controller_files.h"

#include <fstream>
#include <map>
#include <sstream>

namespace vireo::runtime {

protocol::Result<std::unique_ptr<control::ControllerSet>, std::string> load_controllers(
    const std::filesystem::path& dir) {
  std::map<std::string, std::string> texts, origins;
  std::string errors;
  for (std::string_view name : control::kSlotNames) {
    const std::filesystem::path path = dir / (std::string(name) + ".json");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (!in || !(text << in.rdbuf())) {
      errors += (errors.empty() ? "" : "; ") + path.string() + ": cannot read";
      continue;
    }
    texts[std::string(name)] = text.str();
    origins[std::string(name)] = path.string();
  }
  if (!errors.empty()) return errors;
  return control::ControllerSet::create(texts, origins);
}

}  // namespace vireo::runtime
