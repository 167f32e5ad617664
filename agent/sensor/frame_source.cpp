#include "sensor/frame_source.h"

namespace vireo::sensor {

std::int64_t stamp_ns(const Event& e) {
  return std::visit([](const auto& v) -> std::int64_t { return v.stamp_ns; }, e);
}

}  // namespace vireo::sensor
