/// @file
/// Validation of a definition before use: every problem, by field. A definition with any problem
/// is rejected whole (Controller::compile() refuses it), so a running controller keeps running.
///
/// What is checked: names are identifiers and unique (variables across inputs and outputs, terms
/// within a variable); ranges are finite and ordered; every variable has a valid layout or terms,
/// not both; term parameters are the right number, finite, ordered (a <= b <= c, a < c for
/// triangles; a <= b <= c <= d, a < d for trapezoids), positive where they must be (sigma, width,
/// slope; a sigmoid's slope non-zero) and inside the range (vertices, means, centres, inflections,
/// singleton values); singleton output terms are not mixed with others and weighted average has
/// only singletons; the table names two different inputs and an output, has one row per term of
/// its row input and one cell per term of its column input, each naming an output term; every rule
/// has an antecedent over inputs and conclusions about outputs, naming existing terms, with a
/// weight in [0, 1]; there is at least one rule and every output is concluded by one; the engine's
/// fixed limits (below) hold.
#pragma once

#include <cstddef>

#include "fuzzy/aggregate.h"
#include "fuzzy/definition.h"
#include "fuzzy/problem.h"

namespace vireo::fuzzy {

/// The engine's fixed limits: evaluation works in fixed-size buffers on the stack.
inline constexpr std::size_t kMaxInputs = 16;
inline constexpr std::size_t kMaxOutputs = 8;
inline constexpr std::size_t kMaxTermsPerVariable = 32;
inline constexpr std::size_t kMaxRules = 512;                    ///< table cells included
inline constexpr std::size_t kMaxConclusions = kMaxActivations;  ///< over all rules
inline constexpr std::size_t kMaxRuleNodes = 64;                 ///< per antecedent
inline constexpr int kMaxRuleDepth = 16;                         ///< per antecedent

/// Every problem of the definition; empty when it is valid.
Problems validate(const Definition& definition);

}  // namespace vireo::fuzzy
