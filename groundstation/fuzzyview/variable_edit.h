/// @file
/// What VariableView lets the operator drag, in the variable's own units and without Qt: the
/// handles of a variable (term vertices, a gaussian's mean and width, a layout's important sector
/// and plateaus) and how moving one to a new x changes the variable, keeping parameter order,
/// the range and the layout's valid bounds. A plain value; any thread (VariableView: GUI only).
#pragma once

#include <cstdint>
#include <vector>

#include "fuzzy/definition.h"

namespace vireo::gsfuzzyview {

enum class HandleKind : std::uint8_t {
  param,         ///< an explicit term's parameter: terms[term].params[param]
  sector_low,    ///< a layout's important sector, its lower edge (centre - sector R)
  sector_high,   ///< its upper edge (centre + sector R)
  plateau,       ///< a trapezoid layout's plateau: the top-left corner of the term above the middle
  zero_plateau,  ///< a trapezoid layout's zero_plateau: the middle term's top-right corner
};

struct Handle {
  HandleKind kind = HandleKind::param;
  int term = -1;    ///< the term it belongs to; -1 for the sector edges
  int param = -1;   ///< kind == param: the parameter's index
  double x = 0.0;   ///< where, in the variable's units
  double mu = 0.0;  ///< at which membership (its height on the plot)
  bool draggable = true;
};

/// The step that keeps 4 significant digits of `span`: 10^(floor(log10 span) - 3); 640 -> 0.1.
double rounding_step(double span);
/// `value` on the grid of `step` (exactly 0 near 0, so numbers stay readable).
double round_to_step(double value, double step);

/// The handles of `v`, whose terms are `terms` (fuzzy::terms_of(v): the layout expanded, or the
/// explicit terms). Explicit triangles and trapezoids: every vertex; gaussians: the mean (at the
/// peak) and the width (at mean + sigma, or mean - sigma when that is past the range's end);
/// other shapes: their positional parameters, not draggable. Layouts: the sector edges when there
/// are at least 5 terms; for trapezoids the plateau and zero_plateau. Terms whose parameter count
/// does not match their shape get none.
std::vector<Handle> handles_of(const fuzzy::Variable& v, const std::vector<fuzzy::Term>& terms);

/// Moves `handle` (as handles_of() gave it when the drag began) to `x`, clamped to the range and
/// to its neighbours' order; parameters round to rounding_step(max - min), layout fractions to
/// rounding_step(1). Returns whether `v` changed. Layout fractions stay where validate_layout()
/// accepts them; explicit parameters stay ordered, a gaussian's sigma positive.
bool drag_handle(fuzzy::Variable& v, const Handle& handle, double x);

}  // namespace vireo::gsfuzzyview
