#include "fuzzy/terms.h"

#include <array>

namespace vireo::fuzzy {

namespace {

constexpr std::array<std::string_view, kShapeCount> kNames = {"triangle", "trapezoid", "gaussian",
                                                              "bell",     "sigmoid",   "singleton"};

constexpr std::array<std::string_view, 3> kTriangle = {"a", "b", "c"};
constexpr std::array<std::string_view, 4> kTrapezoid = {"a", "b", "c", "d"};
constexpr std::array<std::string_view, 2> kGaussian = {"mean", "sigma"};
constexpr std::array<std::string_view, 3> kBell = {"center", "width", "slope"};
constexpr std::array<std::string_view, 2> kSigmoid = {"inflection", "slope"};
constexpr std::array<std::string_view, 1> kSingleton = {"value"};

}  // namespace

std::string_view shape_name(Shape shape) {
  return kNames[static_cast<std::size_t>(shape)];
}

std::optional<Shape> shape_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<Shape>(i);
  }
  return std::nullopt;
}

std::span<const std::string_view> param_names(Shape shape) {
  switch (shape) {
    case Shape::triangle:
      return kTriangle;
    case Shape::trapezoid:
      return kTrapezoid;
    case Shape::gaussian:
      return kGaussian;
    case Shape::bell:
      return kBell;
    case Shape::sigmoid:
      return kSigmoid;
    case Shape::singleton:
      return kSingleton;
  }
  return {};
}

int param_count(Shape shape) {
  return static_cast<int>(param_names(shape).size());
}

}  // namespace vireo::fuzzy
