/// @file
/// Polling with deadlines for GUI tests: process Qt events until a condition holds.
#pragma once

#include <functional>

namespace vireo::gstest {

/// Processes Qt events (in ~10 ms steps) until `condition` is true or `timeout_ms` has passed.
/// Returns whether it became true.
bool wait_until(const std::function<bool()>& condition, int timeout_ms);

/// Processes Qt events for `ms` (for checks that something does NOT happen within a time).
void pump_for(int ms);

}  // namespace vireo::gstest
