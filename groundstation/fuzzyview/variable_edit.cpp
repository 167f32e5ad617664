#include "fuzzyview/variable_edit.h"

#include <algorithm>
#include <cmath>

#include "fuzzy/layout.h"

namespace vireo::gsfuzzyview {
namespace {

using fuzzy::Shape;

// Layout fractions (sector, plateau, zero_plateau) live in [0, 1].
const double kFractionStep = rounding_step(1.0);

double centre_of(const fuzzy::Variable& v) {
  return 0.5 * (v.min + v.max);
}

// The peak above the middle and the middle one: the plateau handles sit between them.
struct MiddlePeaks {
  double mid = 0.0;
  double next = 0.0;
};

MiddlePeaks middle_peaks(const fuzzy::Variable& v) {
  const std::vector<double> p = fuzzy::layout_peaks(*v.layout, v.min, v.max);
  const std::size_t mid = p.size() / 2;
  return {p[mid], p[mid + 1]};
}

// layout_peaks() needs a valid layout; the view draws invalid ones without handles.
bool layout_ok(const fuzzy::Variable& v) {
  return fuzzy::validate_layout(*v.layout, "layout").empty() && v.max > v.min;
}

bool has_sector(const fuzzy::Layout& layout) {
  return layout.count >= 5;
}

void add_layout_handles(const fuzzy::Variable& v, std::vector<Handle>& out) {
  const fuzzy::Layout& l = *v.layout;
  const double centre = centre_of(v);
  const double half = 0.5 * (v.max - v.min);
  if (has_sector(l)) {
    out.push_back({HandleKind::sector_low, -1, -1, centre - l.sector * half, 0.0, true});
    out.push_back({HandleKind::sector_high, -1, -1, centre + l.sector * half, 0.0, true});
  }
  if (l.shape != Shape::trapezoid) return;
  const int mid = l.count / 2;
  const MiddlePeaks p = middle_peaks(v);
  const double zero = l.zero_plateau.value_or(l.plateau);
  out.push_back(
      {HandleKind::plateau, mid + 1, -1, p.next - l.plateau * (p.next - p.mid), 1.0, true});
  out.push_back({HandleKind::zero_plateau, mid, -1, p.mid + zero * (p.next - p.mid), 1.0, true});
}

void add_term_handles(const fuzzy::Variable& v, int index, const fuzzy::Term& t,
                      std::vector<Handle>& out) {
  const std::vector<double>& p = t.params;
  auto add = [&](int param, double x, double mu, bool draggable) {
    out.push_back({HandleKind::param, index, param, x, mu, draggable});
  };
  switch (t.shape) {
    case Shape::triangle:
      add(0, p[0], 0.0, true);
      add(1, p[1], 1.0, true);
      add(2, p[2], 0.0, true);
      break;
    case Shape::trapezoid:
      add(0, p[0], 0.0, true);
      add(1, p[1], 1.0, true);
      add(2, p[2], 1.0, true);
      add(3, p[3], 0.0, true);
      break;
    case Shape::gaussian:
      add(0, p[0], 1.0, true);
      // On the side that is on the plot, so it can be reached.
      add(1, p[0] + p[1] <= v.max ? p[0] + p[1] : p[0] - p[1], std::exp(-0.5), true);
      break;
    case Shape::bell:
      add(0, p[0], 1.0, false);
      add(1, p[0] + p[1], 0.5, false);
      break;
    case Shape::sigmoid:
      add(0, p[0], 0.5, false);
      break;
    case Shape::singleton:
      add(0, p[0], 1.0, false);
      break;
  }
}

// Explicit parameter `i` of a vertex shape moved to x: between its neighbours and in the range.
double ordered(const std::vector<double>& p, int i, double x, const fuzzy::Variable& v) {
  double lo = v.min;
  double hi = v.max;
  if (i > 0) lo = std::max(lo, p[static_cast<std::size_t>(i) - 1]);
  if (static_cast<std::size_t>(i) + 1 < p.size())
    hi = std::min(hi, p[static_cast<std::size_t>(i) + 1]);
  if (lo > hi) return p[static_cast<std::size_t>(i)];  // neighbours beyond the range: stay
  return std::clamp(x, lo, hi);
}

bool set(double& target, double value) {
  if (target == value) return false;
  target = value;
  return true;
}

bool drag_param(fuzzy::Variable& v, const Handle& h, double x) {
  if (h.term < 0 || static_cast<std::size_t>(h.term) >= v.terms.size()) return false;
  fuzzy::Term& t = v.terms[static_cast<std::size_t>(h.term)];
  if (static_cast<int>(t.params.size()) != fuzzy::param_count(t.shape)) return false;
  if (h.param < 0 || static_cast<std::size_t>(h.param) >= t.params.size()) return false;
  const double step = rounding_step(v.max - v.min);
  const double rounded = round_to_step(std::clamp(x, v.min, v.max), step);
  std::vector<double>& p = t.params;
  switch (t.shape) {
    case Shape::triangle:
    case Shape::trapezoid:
      return set(p[static_cast<std::size_t>(h.param)], ordered(p, h.param, rounded, v));
    case Shape::gaussian: {
      if (h.param == 0) return set(p[0], rounded);
      // The side the handle was on when the drag began; sigma stays at least one step.
      const double side = h.x >= p[0] ? 1.0 : -1.0;
      return set(p[1], std::max(step, round_to_step(side * (rounded - p[0]), step)));
    }
    default:
      return false;  // shown, not draggable
  }
}

bool drag_layout(fuzzy::Variable& v, const Handle& h, double x) {
  fuzzy::Layout& l = *v.layout;
  const double half = 0.5 * (v.max - v.min);
  const double centre = centre_of(v);
  const double s = kFractionStep;
  switch (h.kind) {
    case HandleKind::sector_low:
    case HandleKind::sector_high: {
      if (!has_sector(l) || !(half > 0.0)) return false;
      const double offset = h.kind == HandleKind::sector_high ? x - centre : centre - x;
      // validate_layout wants the open interval (0, 1).
      return set(l.sector, std::clamp(round_to_step(offset / half, s), s, 1.0 - s));
    }
    case HandleKind::plateau: {
      if (l.shape != Shape::trapezoid) return false;
      const MiddlePeaks p = middle_peaks(v);
      if (!(p.next > p.mid)) return false;
      double hi = 0.5 - s;
      if (l.zero_plateau) hi = std::min(hi, 1.0 - *l.zero_plateau - s);
      const double q = round_to_step((p.next - x) / (p.next - p.mid), s);
      return set(l.plateau, std::clamp(q, 0.0, std::max(0.0, hi)));
    }
    case HandleKind::zero_plateau: {
      if (l.shape != Shape::trapezoid) return false;
      const MiddlePeaks p = middle_peaks(v);
      if (!(p.next > p.mid)) return false;
      const double q = round_to_step((x - p.mid) / (p.next - p.mid), s);
      const double clamped = std::clamp(q, 0.0, std::max(0.0, 1.0 - l.plateau - s));
      if (l.zero_plateau && *l.zero_plateau == clamped) return false;
      l.zero_plateau = clamped;
      return true;
    }
    case HandleKind::param:
      break;
  }
  return false;
}

}  // namespace

double rounding_step(double span) {
  if (!(span > 0.0) || !std::isfinite(span)) return 0.0;
  return std::pow(10.0, std::floor(std::log10(span)) - 3.0);
}

double round_to_step(double value, double step) {
  if (!(step > 0.0)) return value;
  return std::round(value / step) * step;
}

std::vector<Handle> handles_of(const fuzzy::Variable& v, const std::vector<fuzzy::Term>& terms) {
  std::vector<Handle> out;
  if (v.layout) {
    if (layout_ok(v)) add_layout_handles(v, out);
    return out;
  }
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const fuzzy::Term& t = terms[i];
    if (static_cast<int>(t.params.size()) != fuzzy::param_count(t.shape)) continue;
    add_term_handles(v, static_cast<int>(i), t, out);
  }
  return out;
}

bool drag_handle(fuzzy::Variable& v, const Handle& handle, double x) {
  if (!std::isfinite(x)) return false;
  if (handle.kind == HandleKind::param) return !v.layout && drag_param(v, handle, x);
  return v.layout && layout_ok(v) && drag_layout(v, handle, x);
}

}  // namespace vireo::gsfuzzyview
