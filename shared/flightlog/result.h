/// @file
/// Failures as values: every reader entry point returns one of these instead of throwing.
#pragma once

#include <string>

#include "base/result.h"

namespace vireo::flightlog {

/// Why input was refused, naming the byte offset, the record and the field.
struct Error {
  std::string message;
};

/// The project's Result (base/result.h) with the flight log's Error.
template <class T>
using Result = base::Result<T, Error>;

}  // namespace vireo::flightlog
