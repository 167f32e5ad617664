/// @file
/// The output surface of a fuzzy controller over a grid of two of its inputs, and the change
/// between two such surfaces (an edited controller against the running one). Pure, no Qt.
/// Thread safety: plain values; compute_surface() only reads the Controller, which may be
/// evaluated from any number of threads at once, so it may run off the GUI thread.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "fuzzy/controller.h"

namespace vireo::gsfuzzyview {

/// The output of a controller over a grid of two of its inputs (others held at the middle of
/// their range).
struct Surface {
  int n = 0;  ///< n x n samples; 0 for no surface
  std::size_t x_input = 0, y_input = 1, output = 0;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  /// n*n, row-major: z[k * n + i] is at (x_at(i), y_at(k)). NaN where no rule fired and the
  /// output has no default.
  std::vector<double> z;
  double z_min = 0, z_max = 0;  ///< over the finite values (0 when none is finite)

  double at(int i, int k) const { return z[static_cast<std::size_t>(k) * n + i]; }
  /// The grid coordinates: x_min + i (x_max - x_min) / (n - 1), computed as a weighted mean so
  /// that the ends are exact and a symmetric range gives x_at(n-1-i) == -x_at(i) bitwise.
  double x_at(int i) const { return grid(x_min, x_max, i); }
  double y_at(int k) const { return grid(y_min, y_max, k); }
  /// Same n, inputs, output and ranges: two surfaces whose samples can be subtracted.
  bool same_grid(const Surface& o) const;

 private:
  double grid(double lo, double hi, int j) const;
};

/// Evaluates with the shared engine (fuzzy::Controller::evaluate, the same code the agent runs,
/// never a copy of the engine). An empty surface (n == 0) when n < 2, an input or the output
/// index is out of range, or x_input == y_input.
Surface compute_surface(const fuzzy::Controller& c, int n = 100, std::size_t x_input = 0,
                        std::size_t y_input = 1, std::size_t output = 0);

struct SurfaceChange {
  Surface diff;               ///< edited - running; NaN where either is NaN
  double max_abs_change = 0;  ///< over the finite differences
  /// Where |diff| is largest (the first such sample, row-major); NaN when nothing changed, so
  /// SurfaceView::setMarker() hides its marker.
  double at_x = 0, at_y = 0;
};

/// edited - running, same grid; precondition: same n and ranges, and the same inputs and output
/// (Surface::same_grid; else returns nullopt).
std::optional<SurfaceChange> difference(const Surface& edited, const Surface& running);

}  // namespace vireo::gsfuzzyview
