/// @file
/// The last line of defence of the agent's threads (issue 14): an exception that escapes a
/// thread's function calls std::terminate and takes the whole agent down without a word. Each
/// thread's body runs through run_guarded(), which turns such an exception into one line for the
/// operator; the thread's owner then stops the agent cleanly (exit code 1) or carries on.
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace vireo::runtime {

/// Runs `body`; returns nullopt, or what() of an exception that escaped it ("unknown exception"
/// for one not derived from std::exception). Thread-safe (no state).
std::optional<std::string> run_guarded(const std::function<void()>& body);

}  // namespace vireo::runtime
