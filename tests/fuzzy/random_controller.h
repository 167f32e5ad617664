/// @file
/// Random valid controller definitions, for tests against fuzzylite.
#pragma once

#include <cstdint>
#include <random>

#include "fuzzy/definition.h"

namespace vireo::fuzzy::testing {

/// A valid definition using every shape fuzzylite shares with Vireo, every operator and every
/// defuzzifier, with general AND/OR/NOT rules and weights. Names avoid fuzzylite's keywords.
Definition random_controller(std::mt19937_64& rng);

}  // namespace vireo::fuzzy::testing
