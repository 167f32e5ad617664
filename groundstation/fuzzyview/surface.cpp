#include "fuzzyview/surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vireo::gsfuzzyview {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void set_z_range(Surface& s) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : s.z) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) lo = hi = 0;  // nothing finite
  s.z_min = lo;
  s.z_max = hi;
}

}  // namespace

double Surface::grid(double lo, double hi, int j) const {
  if (j <= 0) return lo;
  if (j >= n - 1) return hi;
  // (n-1-j) lo + j hi is exact for the integer-valued ranges controllers use, so a symmetric
  // range yields exactly negated coordinates on mirrored samples.
  return ((n - 1 - j) * lo + j * hi) / (n - 1);
}

bool Surface::same_grid(const Surface& o) const {
  return n == o.n && x_input == o.x_input && y_input == o.y_input && output == o.output &&
         x_min == o.x_min && x_max == o.x_max && y_min == o.y_min && y_max == o.y_max &&
         z.size() == o.z.size();
}

Surface compute_surface(const fuzzy::Controller& c, int n, std::size_t x_input, std::size_t y_input,
                        std::size_t output) {
  Surface s;
  if (n < 2 || x_input >= c.input_count() || y_input >= c.input_count() || x_input == y_input ||
      output >= c.output_count()) {
    return s;
  }
  s.n = n;
  s.x_input = x_input;
  s.y_input = y_input;
  s.output = output;
  s.x_min = c.input(x_input).min;
  s.x_max = c.input(x_input).max;
  s.y_min = c.input(y_input).min;
  s.y_max = c.input(y_input).max;

  std::vector<double> in(c.input_count()), out(c.output_count());
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.5 * (c.input(i).min + c.input(i).max);
  s.z.resize(static_cast<std::size_t>(n) * n);
  for (int k = 0; k < n; ++k) {
    in[y_input] = s.y_at(k);
    for (int i = 0; i < n; ++i) {
      in[x_input] = s.x_at(i);
      c.evaluate(in, out);
      s.z[static_cast<std::size_t>(k) * n + i] = out[output];
    }
  }
  set_z_range(s);
  return s;
}

std::optional<SurfaceChange> difference(const Surface& edited, const Surface& running) {
  if (edited.n == 0 || !edited.same_grid(running)) return std::nullopt;
  SurfaceChange change;
  change.diff = edited;
  change.at_x = change.at_y = kNaN;
  const int n = edited.n;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      const std::size_t j = static_cast<std::size_t>(k) * n + i;
      const double d = edited.z[j] - running.z[j];
      change.diff.z[j] = d;
      if (std::isfinite(d) && std::abs(d) > change.max_abs_change) {
        change.max_abs_change = std::abs(d);
        change.at_x = edited.x_at(i);
        change.at_y = edited.y_at(k);
      }
    }
  }
  set_z_range(change.diff);
  return change;
}

}  // namespace vireo::gsfuzzyview
