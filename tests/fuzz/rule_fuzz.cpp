// libFuzzer target for the rule text parser (shared/fuzzy/rule_text.h): what it accepts must
// format back to text that parses to the same text again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fuzzy/rule_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto rule = vireo::fuzzy::parse_rule(text);
  if (!rule.ok()) return 0;
  const std::string formatted = vireo::fuzzy::format_rule(*rule);
  auto again = vireo::fuzzy::parse_rule(formatted);
  if (!again.ok() || vireo::fuzzy::format_rule(*again) != formatted) std::abort();
  return 0;
}
