#include "runtime/guarded.h"

#include <exception>

namespace vireo::runtime {

std::optional<std::string> run_guarded(const std::function<void()>& body) {
  try {
    body();
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string(e.what());
  } catch (...) {
    return std::string("unknown exception");
  }
}

}  // namespace vireo::runtime
