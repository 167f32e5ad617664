/// @file
/// Membership-function shapes: names, parameters and formulas. Every formula returns a value in
/// [0, 1] for valid parameters (see validate.h for what "valid" means per shape).
///
/// Adding a shape: add it to `Shape`, give it a name and parameter names in terms.cpp, its
/// formula in `membership()`, its parameter rules in validate.cpp, and either its vertices
/// (piecewise-linear shapes, aggregate.cpp `to_trapezoid`) or its kinks and maximum (smooth shapes,
/// aggregate.cpp `smooth_kinks` / `smooth_argmax`); then its FLL and FIS names in fuzzy_io.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace vireo::fuzzy {

enum class Shape : std::uint8_t {
  triangle,   ///< a b c: 0 at a, 1 at b, 0 at c (a = b or b = c gives a shoulder)
  trapezoid,  ///< a b c d: 0 at a, 1 on [b, c], 0 at d
  gaussian,   ///< mean sigma: exp(-(x - mean)^2 / (2 sigma^2))
  bell,       ///< center width slope: 1 / (1 + |(x - center) / width|^(2 slope))
  sigmoid,    ///< inflection slope: 1 / (1 + exp(-slope (x - inflection)))
  singleton,  ///< value: 1 at x = value, 0 elsewhere
};

inline constexpr int kShapeCount = 6;
inline constexpr int kMaxParams = 4;

std::string_view shape_name(Shape shape);
std::optional<Shape> shape_from_name(std::string_view name);
/// The number of parameters of a shape and their names ("a", "b", "c"; "mean", "sigma"; ...).
int param_count(Shape shape);
std::span<const std::string_view> param_names(Shape shape);
/// Triangles, trapezoids and singletons: aggregates of these are integrated exactly.
inline bool is_piecewise_linear(Shape shape) {
  return shape == Shape::triangle || shape == Shape::trapezoid || shape == Shape::singleton;
}

/// The membership of x. Precondition: `p` holds param_count(shape) valid parameters; x not NaN.
inline double membership(Shape shape, const double* p, double x) noexcept {
  switch (shape) {
    case Shape::triangle:
      if (x < p[0] || x > p[2]) return 0.0;
      if (x == p[1]) return 1.0;
      return x < p[1] ? (x - p[0]) / (p[1] - p[0]) : (p[2] - x) / (p[2] - p[1]);
    case Shape::trapezoid:
      if (x < p[0] || x > p[3]) return 0.0;
      if (x < p[1]) return (x - p[0]) / (p[1] - p[0]);
      if (x <= p[2]) return 1.0;
      return (p[3] - x) / (p[3] - p[2]);
    case Shape::gaussian: {
      const double z = (x - p[0]) / p[1];
      return std::exp(-0.5 * z * z);
    }
    case Shape::bell:
      return 1.0 / (1.0 + std::pow(std::abs((x - p[0]) / p[1]), 2.0 * p[2]));
    case Shape::sigmoid:
      return 1.0 / (1.0 + std::exp(-p[1] * (x - p[0])));
    case Shape::singleton:
      return x == p[0] ? 1.0 : 0.0;
  }
  return 0.0;
}

}  // namespace vireo::fuzzy
