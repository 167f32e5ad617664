#include "fuzzy/aggregate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vireo::fuzzy {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Heights closer than this to the maximum count as the maximum (heights are in [0, 1]).
constexpr double kHeightTolerance = 1e-12;

double implied(Implication implication, double degree, double mu) {
  return implication == Implication::min ? std::min(degree, mu) : degree * mu;
}

// ---- Piecewise-linear aggregates, exactly ------------------------------------------------------

/// h · trapezoid(a, b, c, d); a = b or c = d are vertical edges.
struct Trap {
  double h, a, b, c, d;
};

Trap to_trap(const Activation& act, Implication implication) {
  const double* p = act.params;
  double a = p[0], b = p[1], c = p[1], d = p[2];
  if (act.shape == Shape::trapezoid) {
    c = p[2];
    d = p[3];
  }
  const double alpha = act.degree;
  if (implication == Implication::min && alpha < 1.0) {
    b = a + alpha * (b - a);
    c = d - alpha * (d - c);
  }
  return {alpha, a, b, c, d};
}

/// The linear piece of `t` that holds xm (never a vertex), evaluated at x.
inline double trap_line(const Trap& t, double xm, double x) {
  if (xm < t.b) return t.h * (x - t.a) / (t.b - t.a);
  if (xm <= t.c) return t.h;
  return t.h * (t.d - x) / (t.d - t.c);
}

/// Calls visit(x0, x1, y0, y1) for each linear piece of the aggregate over [lo, hi], left to
/// right, until it returns false.
template <class Visit>
void walk_linear(const Trap* traps, std::size_t k, Aggregation aggregation, double lo, double hi,
                 Visit&& visit) {
  std::array<double, 4 * kMaxActivations + 2> bp;
  std::size_t n = 0;
  bp[n++] = lo;
  bp[n++] = hi;
  for (std::size_t i = 0; i < k; ++i) {
    for (double v : {traps[i].a, traps[i].b, traps[i].c, traps[i].d}) {
      if (v > lo && v < hi) bp[n++] = v;
    }
  }
  std::sort(bp.begin(), bp.begin() + static_cast<std::ptrdiff_t>(n));
  n = static_cast<std::size_t>(
      std::unique(bp.begin(), bp.begin() + static_cast<std::ptrdiff_t>(n)) - bp.begin());

  std::array<double, kMaxActivations> l, r;  // the active pieces' values at x0 and x1
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double x0 = bp[i], x1 = bp[i + 1];
    const double xm = 0.5 * (x0 + x1);
    std::size_t m = 0;
    for (std::size_t j = 0; j < k; ++j) {
      const Trap& t = traps[j];
      if (xm <= t.a || xm >= t.d) continue;
      l[m] = trap_line(t, xm, x0);
      r[m] = trap_line(t, xm, x1);
      ++m;
    }
    if (m == 0) {
      if (!visit(x0, x1, 0.0, 0.0)) return;
      continue;
    }
    const double w = x1 - x0;
    if (aggregation == Aggregation::bounded_sum) {
      double sl = 0, sr = 0;
      for (std::size_t j = 0; j < m; ++j) {
        sl += l[j];
        sr += r[j];
      }
      if (sl <= 1.0 && sr <= 1.0) {
        if (!visit(x0, x1, sl, sr)) return;
      } else if (sl >= 1.0 && sr >= 1.0) {
        if (!visit(x0, x1, 1.0, 1.0)) return;
      } else {
        const double xs = x0 + (1.0 - sl) / (sr - sl) * w;
        if (sl < 1.0) {
          if (!visit(x0, xs, sl, 1.0) || !visit(xs, x1, 1.0, 1.0)) return;
        } else {
          if (!visit(x0, xs, 1.0, 1.0) || !visit(xs, x1, 1.0, sr)) return;
        }
      }
      continue;
    }
    // Max: the upper envelope of m lines over u in [0, 1] (convex; each switch raises the slope).
    std::size_t cur = 0;
    for (std::size_t j = 1; j < m; ++j) {
      if (l[j] > l[cur] || (l[j] == l[cur] && r[j] - l[j] > r[cur] - l[cur])) cur = j;
    }
    double u = 0.0, yu = l[cur], xu = x0;
    for (;;) {
      const double sc = r[cur] - l[cur];
      double best = 1.0;
      std::size_t next = m;
      for (std::size_t j = 0; j < m; ++j) {
        const double sj = r[j] - l[j];
        if (j == cur || sj <= sc) continue;
        double uj = (l[cur] - l[j]) / (sj - sc);
        if (uj < u) uj = u;
        if (uj >= 1.0) continue;
        if (uj < best || (uj == best && next < m && sj > r[next] - l[next])) {
          best = uj;
          next = j;
        }
      }
      const double xb = next == m ? x1 : x0 + best * w;
      const double yb = next == m ? r[cur] : l[cur] + sc * best;
      if (xb > xu && !visit(xu, xb, yu, yb)) return;
      if (next == m) break;
      u = best;
      xu = xb;
      yu = yb;
      cur = next;
    }
  }
}

struct Moments {
  double area = 0;    // ∫ A
  double moment = 0;  // ∫ (x - lo) A
};

double centroid_linear(const Trap* traps, std::size_t k, Aggregation agg, double lo, double hi) {
  Moments m;
  walk_linear(traps, k, agg, lo, hi, [&](double x0, double x1, double y0, double y1) {
    const double w = x1 - x0;
    m.area += 0.5 * w * (y0 + y1);
    m.moment += w / 6.0 * ((x0 - lo) * (2 * y0 + y1) + (x1 - lo) * (y0 + 2 * y1));
    return true;
  });
  return m.area > 0 ? lo + m.moment / m.area : kNaN;
}

/// Where ∫ from x0 of the line (y0 at x0, y1 at x1) reaches `target` (0 <= target <= its area).
double linear_crossing(double x0, double x1, double y0, double y1, double target) {
  const double w = x1 - x0;
  const double slope = (y1 - y0) / w;
  // y0 t + slope t^2 / 2 = target, in the form that does not cancel.
  const double disc = std::max(0.0, y0 * y0 + 2.0 * slope * target);
  const double denom = y0 + std::sqrt(disc);
  const double t = denom > 0 ? 2.0 * target / denom : 0.0;
  return std::clamp(x0 + t, x0, x1);
}

double bisector_linear(const Trap* traps, std::size_t k, Aggregation agg, double lo, double hi) {
  double total = 0;
  walk_linear(traps, k, agg, lo, hi, [&](double x0, double x1, double y0, double y1) {
    total += 0.5 * (x1 - x0) * (y0 + y1);
    return true;
  });
  if (!(total > 0)) return kNaN;
  const double half = 0.5 * total;
  const double eps = 1e-12 * total;
  double acc = 0;
  double first = kNaN, last = kNaN;
  bool in_gap = false;  // half reached at the end of a piece: extend over the zero-mass gap
  walk_linear(traps, k, agg, lo, hi, [&](double x0, double x1, double y0, double y1) {
    const double area = 0.5 * (x1 - x0) * (y0 + y1);
    if (in_gap) {
      if (area > eps) return false;
      last = x1;
      return true;
    }
    if (acc + area < half - eps) {
      acc += area;
      return true;
    }
    if (acc + area <= half + eps) {  // reached at the end of this piece
      first = last = x1;
      in_gap = true;
      return true;
    }
    first = last = linear_crossing(x0, x1, y0, y1, half - acc);
    return false;
  });
  if (std::isnan(first)) return hi;  // not reached: only by rounding, at the very end
  return 0.5 * (first + last);
}

struct MaxSet {
  double smallest = kNaN, largest = kNaN, mean = kNaN;
};

MaxSet max_set_linear(const Trap* traps, std::size_t k, Aggregation agg, double lo, double hi) {
  double height = 0;
  walk_linear(traps, k, agg, lo, hi, [&](double, double, double y0, double y1) {
    height = std::max(height, std::max(y0, y1));
    return true;
  });
  MaxSet s;
  if (!(height > 0)) return s;
  const double floor = height - kHeightTolerance;
  double length = 0, moment = 0, points = 0, point_sum = 0;
  double last_point = kNaN;
  auto point = [&](double x) {
    if (x == last_point) return;
    last_point = x;
    points += 1;
    point_sum += x;
    if (std::isnan(s.smallest)) s.smallest = x;  // the walk goes left to right
    s.largest = x;
  };
  walk_linear(traps, k, agg, lo, hi, [&](double x0, double x1, double y0, double y1) {
    const bool top0 = y0 >= floor, top1 = y1 >= floor;
    if (top0 && top1) {
      length += x1 - x0;
      moment += 0.5 * (x0 + x1) * (x1 - x0);
      point(x0);
      point(x1);
    } else if (top0) {
      point(x0);
    } else if (top1) {
      point(x1);
    }
    return true;
  });
  s.mean = length > 0 ? moment / length : point_sum / points;
  return s;
}

// ---- Singletons: point masses -------------------------------------------------------------------

double defuzzify_singletons(std::span<const Activation> acts, Aggregation agg, Defuzzifier d) {
  if (d == Defuzzifier::weighted_average) {
    double sw = 0, swz = 0;
    for (const Activation& a : acts) {
      sw += a.degree;
      swz += a.degree * a.params[0];
    }
    return sw > 0 ? swz / sw : kNaN;
  }
  struct Point {
    double x, h;
  };
  std::array<Point, kMaxActivations> pts;
  std::size_t n = 0;
  for (const Activation& a : acts) pts[n++] = {a.params[0], a.degree};
  std::sort(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(n),
            [](const Point& p, const Point& q) { return p.x < q.x; });
  // Merge equal positions with the aggregation.
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (m > 0 && pts[m - 1].x == pts[i].x) {
      pts[m - 1].h = agg == Aggregation::max ? std::max(pts[m - 1].h, pts[i].h)
                                             : std::min(1.0, pts[m - 1].h + pts[i].h);
    } else {
      pts[m++] = pts[i];
    }
  }
  double total = 0, moment = 0, height = 0;
  for (std::size_t i = 0; i < m; ++i) {
    total += pts[i].h;
    moment += pts[i].h * pts[i].x;
    height = std::max(height, pts[i].h);
  }
  if (!(total > 0)) return kNaN;
  switch (d) {
    case Defuzzifier::centroid:
      return moment / total;
    case Defuzzifier::bisector: {
      const double half = 0.5 * total, eps = 1e-12 * total;
      double acc = 0;
      for (std::size_t i = 0; i < m; ++i) {
        acc += pts[i].h;
        if (acc >= half - eps) {
          if (acc <= half + eps && i + 1 < m) return 0.5 * (pts[i].x + pts[i + 1].x);
          return pts[i].x;
        }
      }
      return pts[m - 1].x;
    }
    default: {
      double first = kNaN, last = kNaN, sum = 0, count = 0;
      for (std::size_t i = 0; i < m; ++i) {
        if (pts[i].h < height - kHeightTolerance) continue;
        if (std::isnan(first)) first = pts[i].x;
        last = pts[i].x;
        sum += pts[i].x;
        count += 1;
      }
      if (d == Defuzzifier::smallest_of_maximum) return first;
      if (d == Defuzzifier::largest_of_maximum) return last;
      return sum / count;
    }
  }
}

// ---- Smooth aggregates: adaptive Gauss–Kronrod
// ---------------------------------------------------

constexpr std::array<double, 8> kXgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr std::array<double, 8> kWgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kWg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

constexpr int kMaxDepth = 40;
constexpr int kCrossingSamples = 32;
constexpr std::size_t kMaxKinks = 4 * kMaxActivations + 2 + 1024;
constexpr int kMaxParts = 20000;  // bounds the work of one defuzzification

class SmoothAggregate {
 public:
  SmoothAggregate(std::span<const Activation> acts, Implication imp, Aggregation agg, double lo,
                  double hi)
      : acts_(acts), imp_(imp), agg_(agg), lo_(lo), hi_(hi) {}

  double operator()(double x) const { return aggregate_membership(acts_, imp_, agg_, x); }
  double piece(std::size_t p, double x) const {
    const Activation& a = acts_[p];
    return implied(imp_, a.degree, membership(a.shape, a.params, x));
  }

  /// Sorted kinks known in closed form, lo and hi included; returns their number.
  std::size_t kinks(double* out) const {
    std::size_t n = 0;
    out[n++] = lo_;
    out[n++] = hi_;
    auto add = [&](double v) {
      if (v > lo_ && v < hi_) out[n++] = v;
    };
    for (const Activation& a : acts_) {
      const double* p = a.params;
      const double alpha = a.degree;
      const bool clip = imp_ == Implication::min && alpha < 1.0;
      switch (a.shape) {
        case Shape::triangle:
        case Shape::trapezoid: {
          const Trap t = to_trap(a, imp_);
          add(t.a);
          add(t.b);
          add(t.c);
          add(t.d);
          break;
        }
        case Shape::gaussian:
          add(p[0]);
          if (clip) {
            const double delta = p[1] * std::sqrt(-2.0 * std::log(alpha));
            add(p[0] - delta);
            add(p[0] + delta);
          }
          break;
        case Shape::bell:
          add(p[0]);
          if (clip) {
            const double delta = p[1] * std::pow((1.0 - alpha) / alpha, 1.0 / (2.0 * p[2]));
            add(p[0] - delta);
            add(p[0] + delta);
          }
          break;
        case Shape::sigmoid:
          add(p[0]);
          if (clip) add(p[0] - std::log(1.0 / alpha - 1.0) / p[1]);
          break;
        case Shape::singleton:
          break;
      }
    }
    std::sort(out, out + n);
    return static_cast<std::size_t>(std::unique(out, out + n) - out);
  }

  /// The kinks between the closed-form ones: where two pieces cross (max aggregation) or the
  /// pieces' sum reaches 1 (bounded sum). Found by sampling each part at kCrossingSamples points
  /// and bisecting each sign change to the last bit. Writes the refined, sorted list to `out`
  /// (capacity `cap`) and returns its length.
  std::size_t with_crossings(const double* base, std::size_t n, double* out,
                             std::size_t cap) const {
    std::size_t m = 0;
    std::array<double, 64> roots;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (m + 1 < cap) out[m++] = base[i];
      const double a = base[i], b = base[i + 1];
      std::size_t r = 0;
      auto scan = [&](auto&& g) {
        double x0 = a, g0 = g(a);
        for (int s = 1; s <= kCrossingSamples; ++s) {
          const double x1 = s == kCrossingSamples ? b : a + (b - a) * s / kCrossingSamples;
          const double g1 = g(x1);
          if (((g0 < 0 && g1 > 0) || (g0 > 0 && g1 < 0)) && r < roots.size()) {
            double lo = x0, hi = x1, glo = g0;
            for (int it = 0; it < 200 && hi - lo > 0; ++it) {
              const double mid = 0.5 * (lo + hi);
              if (mid <= lo || mid >= hi) break;
              const double gm = g(mid);
              if ((gm < 0) == (glo < 0)) {
                lo = mid;
                glo = gm;
              } else {
                hi = mid;
              }
            }
            roots[r++] = 0.5 * (lo + hi);
          }
          x0 = x1;
          g0 = g1;
        }
      };
      if (agg_ == Aggregation::max) {
        for (std::size_t p = 0; p < acts_.size(); ++p) {
          for (std::size_t q = p + 1; q < acts_.size(); ++q) {
            scan([&](double x) { return piece(p, x) - piece(q, x); });
          }
        }
      } else {
        scan([&](double x) {
          double sum = 0;
          for (std::size_t p = 0; p < acts_.size(); ++p) sum += piece(p, x);
          return sum - 1.0;
        });
      }
      std::sort(roots.begin(), roots.begin() + static_cast<std::ptrdiff_t>(r));
      for (std::size_t k = 0; k < r && m + 1 < cap; ++k) {
        if (roots[k] > out[m - 1]) out[m++] = roots[k];
      }
    }
    out[m++] = base[n - 1];
    return m;
  }

  /// ∫A and ∫(x - lo)A over [a, b] to the tolerance (per unit length) `tol_density`.
  Moments integrate(double a, double b, double tol_density, int* parts) const {
    Moments m;
    integrate_part(a, b, tol_density, 0, parts, m);
    return m;
  }

  double lo() const { return lo_; }
  double hi() const { return hi_; }

 private:
  void rule(double a, double b, Moments& kronrod, Moments& gauss) const {
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    const double fc = (*this)(c);
    kronrod.area = kWgk[7] * fc;
    kronrod.moment = kWgk[7] * fc * (c - lo_);
    gauss.area = kWg[3] * fc;
    gauss.moment = kWg[3] * fc * (c - lo_);
    for (int j = 0; j < 7; ++j) {
      const double dx = h * kXgk[static_cast<std::size_t>(j)];
      const double x1 = c - dx, x2 = c + dx;
      const double f1 = (*this)(x1), f2 = (*this)(x2);
      const double wk = kWgk[static_cast<std::size_t>(j)];
      kronrod.area += wk * (f1 + f2);
      kronrod.moment += wk * (f1 * (x1 - lo_) + f2 * (x2 - lo_));
      if (j % 2 == 1) {
        const double wg = kWg[static_cast<std::size_t>(j / 2)];
        gauss.area += wg * (f1 + f2);
        gauss.moment += wg * (f1 * (x1 - lo_) + f2 * (x2 - lo_));
      }
    }
    kronrod.area *= h;
    kronrod.moment *= h;
    gauss.area *= h;
    gauss.moment *= h;
  }

  void integrate_part(double a, double b, double tol_density, int depth, int* parts,
                      Moments& out) const {
    Moments k, g;
    rule(a, b, k, g);
    ++*parts;
    const double range = hi_ - lo_;
    const double tol = tol_density * (b - a);
    const bool good =
        std::abs(k.area - g.area) <= tol && std::abs(k.moment - g.moment) <= tol * range;
    if (good || depth >= kMaxDepth || *parts >= kMaxParts) {
      out.area += k.area;
      out.moment += k.moment;
      return;
    }
    const double c = 0.5 * (a + b);
    integrate_part(a, c, tol_density, depth + 1, parts, out);
    integrate_part(c, b, tol_density, depth + 1, parts, out);
  }

  std::span<const Activation> acts_;
  Implication imp_;
  Aggregation agg_;
  double lo_, hi_;
};

constexpr double kRelativeTolerance = 1e-10;

double centroid_smooth(const SmoothAggregate& s, const double* k, std::size_t n) {
  const double tol_density = kRelativeTolerance;
  int parts = 0;
  Moments total;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Moments m = s.integrate(k[i], k[i + 1], tol_density, &parts);
    total.area += m.area;
    total.moment += m.moment;
  }
  return total.area > 0 ? s.lo() + total.moment / total.area : kNaN;
}

double bisector_smooth(const SmoothAggregate& s, const double* k, std::size_t n) {
  const double tol_density = kRelativeTolerance;
  std::array<double, kMaxKinks> area;
  int parts = 0;
  double total = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    area[i] = s.integrate(k[i], k[i + 1], tol_density, &parts).area;
    total += area[i];
  }
  if (!(total > 0)) return kNaN;
  const double half = 0.5 * total;
  double acc = 0;
  std::size_t i = 0;
  while (i + 2 < n && acc + area[i] < half) acc += area[i++];
  // Newton on F(x) = ∫_{k[i]}^{x} A - (half - acc), bracketed by [k[i], k[i+1]].
  const double target = half - acc;
  double a = k[i], b = k[i + 1];
  double x = a + (b - a) * std::clamp(target / std::max(area[i], 1e-300), 0.0, 1.0);
  const double xtol = kRelativeTolerance * (s.hi() - s.lo());
  for (int iter = 0; iter < 60 && b - a > xtol; ++iter) {
    const double f = s.integrate(k[i], x, tol_density, &parts).area - target;
    if (f > 0) {
      b = x;
    } else {
      a = x;
    }
    const double slope = s(x);
    double next = slope > 0 ? x - f / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= xtol) {
      x = next;
      break;
    }
    x = next;
  }
  return x;
}

/// The maximum set of a max aggregate: the union of the maximum sets of the pieces that reach the
/// highest height.
MaxSet max_set_smooth(std::span<const Activation> acts, Implication imp, double lo, double hi) {
  struct Span {
    double v, a, b;
  };
  std::array<Span, kMaxActivations> spans;
  std::size_t n = 0;
  for (const Activation& act : acts) {
    const double* p = act.params;
    const double alpha = act.degree;
    Span s{};
    switch (act.shape) {
      case Shape::triangle:
      case Shape::trapezoid: {
        const Trap t = to_trap(act, imp);
        s = {t.h, std::clamp(t.b, lo, hi), std::clamp(t.c, lo, hi)};
        break;
      }
      case Shape::gaussian:
      case Shape::bell: {
        const double c = std::clamp(p[0], lo, hi);
        const double mu_max = membership(act.shape, p, c);
        if (imp == Implication::min && alpha < mu_max) {
          const double delta = act.shape == Shape::gaussian
                                   ? p[1] * std::sqrt(-2.0 * std::log(alpha))
                                   : p[1] * std::pow((1.0 - alpha) / alpha, 1.0 / (2.0 * p[2]));
          s = {alpha, std::max(lo, p[0] - delta), std::min(hi, p[0] + delta)};
        } else {
          s = {implied(imp, alpha, mu_max), c, c};
        }
        break;
      }
      case Shape::sigmoid: {
        const bool rising = p[1] > 0;
        const double end = rising ? hi : lo;
        const double mu_max = membership(act.shape, p, end);
        if (imp == Implication::min && alpha < mu_max) {
          const double x_alpha = p[0] - std::log(1.0 / alpha - 1.0) / p[1];
          s = rising ? Span{alpha, std::max(lo, x_alpha), hi}
                     : Span{alpha, lo, std::min(hi, x_alpha)};
        } else {
          s = {implied(imp, alpha, mu_max), end, end};
        }
        break;
      }
      case Shape::singleton:
        s = {alpha, p[0], p[0]};
        break;
    }
    spans[n++] = s;
  }
  double height = 0;
  for (std::size_t i = 0; i < n; ++i) height = std::max(height, spans[i].v);
  MaxSet out;
  if (!(height > 0)) return out;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (spans[i].v >= height - kHeightTolerance) spans[m++] = spans[i];
  }
  std::sort(spans.begin(), spans.begin() + static_cast<std::ptrdiff_t>(m),
            [](const Span& x, const Span& y) { return x.a < y.a; });
  out.smallest = spans[0].a;
  out.largest = spans[0].b;
  double length = 0, moment = 0, points = 0, point_sum = 0;
  double ca = spans[0].a, cb = spans[0].b;
  auto close = [&]() {
    length += cb - ca;
    moment += 0.5 * (ca + cb) * (cb - ca);
    points += 1;
    point_sum += 0.5 * (ca + cb);
  };
  for (std::size_t i = 1; i < m; ++i) {
    out.largest = std::max(out.largest, spans[i].b);
    if (spans[i].a <= cb) {
      cb = std::max(cb, spans[i].b);
    } else {
      close();
      ca = spans[i].a;
      cb = spans[i].b;
    }
  }
  close();
  out.mean = length > 0 ? moment / length : point_sum / points;
  return out;
}

}  // namespace

double aggregate_membership(std::span<const Activation> activations, Implication implication,
                            Aggregation aggregation, double x) noexcept {
  double mu = 0.0;
  for (const Activation& a : activations) {
    const double v = implied(implication, a.degree, membership(a.shape, a.params, x));
    mu = aggregation == Aggregation::max ? std::max(mu, v) : std::min(1.0, mu + v);
  }
  return mu;
}

double defuzzify(std::span<const Activation> acts, Implication implication, Aggregation aggregation,
                 Defuzzifier defuzzifier, double lo, double hi) noexcept {
  if (acts.empty() || acts.size() > kMaxActivations) return kNaN;
  if (acts.front().shape == Shape::singleton) {
    return defuzzify_singletons(acts, aggregation, defuzzifier);
  }
  if (defuzzifier == Defuzzifier::weighted_average) return kNaN;  // needs singletons
  bool linear = true;
  for (const Activation& a : acts) linear = linear && is_piecewise_linear(a.shape);

  if (linear) {
    std::array<Trap, kMaxActivations> traps;
    for (std::size_t i = 0; i < acts.size(); ++i) traps[i] = to_trap(acts[i], implication);
    const Trap* t = traps.data();
    const std::size_t k = acts.size();
    switch (defuzzifier) {
      case Defuzzifier::centroid:
        return centroid_linear(t, k, aggregation, lo, hi);
      case Defuzzifier::bisector:
        return bisector_linear(t, k, aggregation, lo, hi);
      case Defuzzifier::mean_of_maximum:
        return max_set_linear(t, k, aggregation, lo, hi).mean;
      case Defuzzifier::smallest_of_maximum:
        return max_set_linear(t, k, aggregation, lo, hi).smallest;
      case Defuzzifier::largest_of_maximum:
        return max_set_linear(t, k, aggregation, lo, hi).largest;
      case Defuzzifier::weighted_average:
        return kNaN;
    }
    return kNaN;
  }

  if (defuzzifier != Defuzzifier::centroid && defuzzifier != Defuzzifier::bisector) {
    if (defuzzifier == Defuzzifier::weighted_average) return kNaN;
    if (aggregation != Aggregation::max) return kNaN;  // refused by validation
    const MaxSet m = max_set_smooth(acts, implication, lo, hi);
    if (defuzzifier == Defuzzifier::smallest_of_maximum) return m.smallest;
    if (defuzzifier == Defuzzifier::largest_of_maximum) return m.largest;
    return m.mean;
  }
  const SmoothAggregate s(acts, implication, aggregation, lo, hi);
  std::array<double, 4 * kMaxActivations + 2> base;
  std::array<double, kMaxKinks> kinks;
  const std::size_t k = s.kinks(base.data());
  const std::size_t n = s.with_crossings(base.data(), k, kinks.data(), kinks.size());
  return defuzzifier == Defuzzifier::centroid ? centroid_smooth(s, kinks.data(), n)
                                              : bisector_smooth(s, kinks.data(), n);
}

}  // namespace vireo::fuzzy
