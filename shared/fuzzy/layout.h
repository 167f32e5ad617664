/// @file
/// Term layouts: a whole partition of a variable's range described by a few numbers, so an editor
/// changes one of them (the "more important sector" of MOFS, paper §5.3.1) and gets a consistent
/// set of terms back.
///
/// A layout places `count` (odd) term peaks symmetrically about the middle of the range
/// [min, max], half-range R. The `sector_terms` peaks on each side of the middle lie inside the
/// *important sector*, the middle ±sector·R, evenly spaced; the remaining peaks are spaced evenly
/// over the rest, the outermost at min and max. With sector = sector_terms / ((count - 1) / 2) the
/// peaks are uniform; a smaller sector packs the terms near the middle, which makes a controller
/// gentle and precise for small values and quick for large ones.
///
/// Each term rises from its neighbour's peak region to its own and falls to the next, so the
/// memberships of every x sum to 1 (a Ruspini partition). Triangles peak at a point; trapezoids
/// have a flat top reaching `plateau` of the way towards each neighbouring peak, the middle term
/// `zero_plateau` of the way (a flat zero region). The outermost terms are shoulders: flat to the
/// end of the range.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy/problem.h"
#include "fuzzy/terms.h"

namespace vireo::fuzzy {

struct Term;

struct Layout {
  Shape shape = Shape::triangle;  ///< triangle or trapezoid
  int count = 7;                  ///< odd, >= 3
  double sector = 1.0 / 3.0;      ///< the important sector's half-width / half-range, in (0, 1)
  int sector_terms = 1;           ///< peaks per side inside the sector: 1 .. (count-1)/2 - 1
  double plateau = 0.0;           ///< trapezoids: in [0, 0.5)
  std::optional<double> zero_plateau;  ///< trapezoids: the middle term's; plateau + it < 1
  std::vector<std::string> names;      ///< `count` names, or empty for default_term_names()
  bool operator==(const Layout&) const = default;
};

/// NB NM NS ZE PS PM PB for 7 (NB NS ZE PS PB for 5, N ZE P for 3, N<k>..ZE..P<k> otherwise).
std::vector<std::string> default_term_names(int count);

/// The sector that spaces the peaks uniformly: sector_terms / ((count - 1) / 2).
double uniform_sector(int count, int sector_terms);

/// The peak positions, lowest first. Precondition: validate_layout() finds no problem.
std::vector<double> layout_peaks(const Layout& layout, double min, double max);

/// The terms of a layout over [min, max]. Precondition: validate_layout() finds no problem.
std::vector<Term> expand_layout(const Layout& layout, double min, double max);

/// Problems with a layout; `field` prefixes each problem's field ("inputs[0].layout").
Problems validate_layout(const Layout& layout, std::string_view field);

}  // namespace vireo::fuzzy
