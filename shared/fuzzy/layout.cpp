#include "fuzzy/layout.h"

#include <cmath>

#include "fuzzy/definition.h"
#include "fuzzy/rule_text.h"

namespace vireo::fuzzy {

std::vector<std::string> default_term_names(int count) {
  switch (count) {
    case 3:
      return {"N", "ZE", "P"};
    case 5:
      return {"NB", "NS", "ZE", "PS", "PB"};
    case 7:
      return {"NB", "NM", "NS", "ZE", "PS", "PM", "PB"};
    default:
      break;
  }
  std::vector<std::string> names;
  const int m = (count - 1) / 2;
  for (int k = m; k >= 1; --k) names.push_back(std::string("N") + std::to_string(k));
  names.emplace_back("ZE");
  for (int k = 1; k <= m; ++k) names.push_back(std::string("P") + std::to_string(k));
  return names;
}

double uniform_sector(int count, int sector_terms) {
  const int m = (count - 1) / 2;
  return m > 0 ? static_cast<double>(sector_terms) / m : 1.0;
}

std::vector<double> layout_peaks(const Layout& layout, double min, double max) {
  const int m = (layout.count - 1) / 2;
  const double centre = 0.5 * (min + max);
  const double half = 0.5 * (max - min);
  // Offsets from the middle, k = 0..m.
  std::vector<double> offset(static_cast<std::size_t>(m) + 1, 0.0);
  if (m == 1) {
    offset[1] = half;
  } else {
    const int s = layout.sector_terms;
    for (int k = 1; k <= m; ++k) {
      offset[static_cast<std::size_t>(k)] =
          k <= s ? half * layout.sector * k / s
                 : half * (layout.sector + (1.0 - layout.sector) * (k - s) / (m - s));
    }
  }
  std::vector<double> peaks;
  peaks.reserve(static_cast<std::size_t>(layout.count));
  peaks.push_back(min);
  for (int k = m - 1; k >= 1; --k) peaks.push_back(centre - offset[static_cast<std::size_t>(k)]);
  if (m >= 1) peaks.push_back(centre);
  for (int k = 1; k <= m - 1; ++k) peaks.push_back(centre + offset[static_cast<std::size_t>(k)]);
  peaks.push_back(max);
  return peaks;
}

std::vector<Term> expand_layout(const Layout& layout, double min, double max) {
  const std::vector<double> p = layout_peaks(layout, min, max);
  const std::vector<std::string> names =
      layout.names.empty() ? default_term_names(layout.count) : layout.names;
  const int n = layout.count;
  const int mid = (n - 1) / 2;
  const bool trapezoid = layout.shape == Shape::trapezoid;
  auto q = [&](int k) {
    if (!trapezoid) return 0.0;
    return k == mid ? layout.zero_plateau.value_or(layout.plateau) : layout.plateau;
  };
  std::vector<Term> terms;
  terms.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto at = [&](int i) { return p[static_cast<std::size_t>(i)]; };
    // Where this term starts rising, is 1 from, is 1 until, and has fallen to 0.
    const double a = k == 0 ? min : at(k - 1) + q(k - 1) * (at(k) - at(k - 1));
    const double b = k == 0 ? min : at(k) - q(k) * (at(k) - at(k - 1));
    const double c = k == n - 1 ? max : at(k) + q(k) * (at(k + 1) - at(k));
    const double d = k == n - 1 ? max : at(k + 1) - q(k + 1) * (at(k + 1) - at(k));
    Term t;
    t.name = names[static_cast<std::size_t>(k)];
    t.shape = layout.shape;
    if (trapezoid) {
      t.params = {a, b, c, d};
    } else {
      t.params = {a, at(k), d};
    }
    terms.push_back(std::move(t));
  }
  return terms;
}

Problems validate_layout(const Layout& layout, std::string_view field) {
  Problems out;
  const std::string f(field);
  auto bad = [&](const std::string& sub, std::string message) {
    out.push_back({ProblemCode::layout_invalid, f + "." + sub, std::move(message)});
  };
  if (layout.shape != Shape::triangle && layout.shape != Shape::trapezoid) {
    bad("shape",
        "a layout makes triangles or trapezoids, not " + std::string(shape_name(layout.shape)));
  }
  if (layout.count < 3 || layout.count % 2 == 0 || layout.count > 31) {
    bad("count", std::string("needs an odd number of terms from 3 to 31, got ") +
                     std::to_string(layout.count));
    return out;
  }
  const int m = (layout.count - 1) / 2;
  if (m >= 2) {
    if (layout.sector_terms < 1 || layout.sector_terms > m - 1) {
      bad("sector_terms", std::string("needs 1 .. ") + std::to_string(m - 1) +
                              " peaks per side, got " + std::to_string(layout.sector_terms));
    }
    if (!(layout.sector > 0.0 && layout.sector < 1.0)) {
      bad("sector",
          "needs a fraction of the half-range in (0, 1), got " + format_number(layout.sector));
    }
  }
  if (layout.shape == Shape::trapezoid) {
    if (!(layout.plateau >= 0.0 && layout.plateau < 0.5)) {
      bad("plateau",
          std::string("needs a fraction in [0, 0.5), got ") + format_number(layout.plateau));
    }
    if (layout.zero_plateau &&
        !(*layout.zero_plateau >= 0.0 && *layout.zero_plateau + layout.plateau < 1.0)) {
      bad("zero_plateau", "needs a fraction >= 0 with plateau + zero_plateau < 1, got " +
                              format_number(*layout.zero_plateau));
    }
  } else {
    if (layout.plateau != 0.0) bad("plateau", "applies to trapezoid layouts only");
    if (layout.zero_plateau) bad("zero_plateau", "applies to trapezoid layouts only");
  }
  if (!layout.names.empty() && layout.names.size() != static_cast<std::size_t>(layout.count)) {
    bad("names", std::string("needs ") + std::to_string(layout.count) + " names, got " +
                     std::to_string(layout.names.size()));
  }
  return out;
}

}  // namespace vireo::fuzzy
