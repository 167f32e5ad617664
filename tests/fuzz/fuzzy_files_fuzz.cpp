// libFuzzer targets for the controller readers (one binary per format, chosen at compile time by
// VIREO_FUZZ_FORMAT): Vireo JSON, fuzzylite FLL, MATLAB FIS. Whatever a reader accepts is also
// validated, compiled and evaluated once at the centre of its input ranges, and written back out,
// so the whole path a controller file takes through the agent and the tools is exercised.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy_io/formats.h"

namespace {

using namespace vireo;

void exercise(const fuzzy::Definition& d) {
  (void)fuzzy_io::to_json(d);
  auto c = fuzzy::Controller::compile(d);
  if (!c.ok()) return;
  std::vector<double> inputs, outputs(c->output_count());
  for (const auto& v : d.inputs) inputs.push_back(0.5 * (v.min + v.max));
  (void)c->evaluate(inputs, outputs);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
#if VIREO_FUZZ_FORMAT == 0
  if (auto d = fuzzy_io::from_json(text); d.ok()) exercise(*d);
#elif VIREO_FUZZ_FORMAT == 1
  if (auto d = fuzzy_io::from_fll(text); d.ok()) exercise(d->definition);
#else
  if (auto d = fuzzy_io::from_fis(text); d.ok()) exercise(d->definition);
#endif
  return 0;
}
