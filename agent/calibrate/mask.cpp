#include "calibrate/mask.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "calibrate/board.h"
#include "geometry/frames.h"
#include "text/number.h"

namespace vireo::calibrate {

namespace {

constexpr double kStepPx = 0.5;  // radial sampling step

double sample(const cv::Mat& f, double x, double y) {
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, f.cols - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, f.rows - 2);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = f.ptr<float>(y0);
  const float* r1 = f.ptr<float>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) +
         (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double mean_of(const std::vector<double>& s, int from, int to) {
  from = std::clamp(from, 0, static_cast<int>(s.size()) - 1);
  to = std::clamp(to, 0, static_cast<int>(s.size()) - 1);
  if (from > to) std::swap(from, to);
  double sum = 0;
  for (int i = from; i <= to; ++i) sum += s[i];
  return sum / (to - from + 1);
}

// Radius (px) where the profile crosses `level`, between index `lit` (>= level side) and its
// neighbour `lit + dir` towards the dark side; moves along the profile to the nearest crossing.
double crossing(const std::vector<double>& s, int lit, int dir, double level) {
  const int n = static_cast<int>(s.size());
  int j = lit;
  while (j - dir >= 0 && j - dir < n && s[j] < level) j -= dir;  // back into the bright part
  while (j + dir >= 0 && j + dir < n && s[j + dir] >= level) j += dir;
  if (j + dir < 0 || j + dir >= n) return j * kStepPx;
  const double a = s[j], b = s[j + dir];
  const double t = a != b ? (a - level) / (a - b) : 0.5;
  return (j + dir * t) * kStepPx;
}

struct Point {
  double x, y;
};

// Least-squares circle (Kasa) through the points, then points beyond 3 MAD of the residuals
// dropped and the fit repeated.
std::optional<Circle> robust_circle(const std::vector<Point>& all) {
  std::vector<Point> pts = all;
  Circle c;
  for (int round = 0; round < 6; ++round) {
    if (pts.size() < 8) return std::nullopt;
    cv::Mat A(static_cast<int>(pts.size()), 3, CV_64F), b(static_cast<int>(pts.size()), 1, CV_64F);
    for (int i = 0; i < A.rows; ++i) {
      A.at<double>(i, 0) = pts[i].x;
      A.at<double>(i, 1) = pts[i].y;
      A.at<double>(i, 2) = 1;
      b.at<double>(i) = -(pts[i].x * pts[i].x + pts[i].y * pts[i].y);
    }
    cv::Mat x;
    if (!cv::solve(A, b, x, cv::DECOMP_SVD)) return std::nullopt;
    c.cu = -x.at<double>(0) / 2;
    c.cv = -x.at<double>(1) / 2;
    const double r2 = c.cu * c.cu + c.cv * c.cv - x.at<double>(2);
    if (!(r2 > 0)) return std::nullopt;
    c.radius_px = std::sqrt(r2);
    std::vector<double> res;
    for (const Point& p : all)
      res.push_back(std::abs(std::hypot(p.x - c.cu, p.y - c.cv) - c.radius_px));
    const double mad = 1.4826 * median(res);
    const double keep = std::max(3 * mad, 0.5);
    std::vector<Point> next;
    double sum2 = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (res[i] <= keep) {
        next.push_back(all[i]);
        sum2 += res[i] * res[i];
      }
    }
    c.points = static_cast<int>(next.size());
    c.residual_px = next.empty() ? 0 : std::sqrt(sum2 / next.size());
    if (next.size() == pts.size()) break;
    pts = std::move(next);
  }
  return c;
}

}  // namespace

base::Result<MirrorCircles, std::string> find_mirror_circles(const cv::Mat& image,
                                                             const MaskOptions& o) {
  if (image.empty() || image.cols < 16 || image.rows < 16) {
    return std::string("omni-mask: image empty or smaller than 16x16");
  }
  const auto grey = grey_of(image);
  if (!grey.ok()) return std::string("omni-mask: ") + grey.error();
  cv::Mat f;
  grey.value().convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(), o.blur_sigma_px);

  // Dark level: the 2nd percentile; bright level: the median of what is clearly brighter.
  std::vector<double> values;
  values.reserve(f.total() / 4);
  for (int v = 0; v < f.rows; v += 2) {
    const float* row = f.ptr<float>(v);
    for (int u = 0; u < f.cols; u += 2) values.push_back(row[u]);
  }
  std::sort(values.begin(), values.end());
  const double dark = values[values.size() / 50];
  std::vector<double> brighter;
  for (double x : values) {
    if (x > dark + o.min_contrast / 2) brighter.push_back(x);
  }
  const double bright = median(brighter);
  if (brighter.empty() || bright - dark < o.min_contrast) {
    return "omni-mask: no dark rim against a bright ring (contrast " +
           std::to_string(static_cast<int>(bright - dark)) + " grey levels, need " +
           std::to_string(static_cast<int>(o.min_contrast)) + ")";
  }
  const double lit = dark + 0.25 * (bright - dark);

  // First centre: centroid of the bright pixels.
  double su = 0, sv = 0, sn = 0;
  for (int v = 0; v < f.rows; ++v) {
    const float* row = f.ptr<float>(v);
    for (int u = 0; u < f.cols; ++u) {
      if (row[u] > lit) {
        su += u;
        sv += v;
        sn += 1;
      }
    }
  }
  double cu = su / sn, cv = sv / sn;

  MirrorCircles out;
  const int need = std::max(8, o.azimuths / 8);
  for (int round = 0; round < 3; ++round) {
    std::vector<Point> rim, centre;
    std::vector<double> s;
    for (int a = 0; a < o.azimuths; ++a) {
      const double az = 2 * geometry::kPi * a / o.azimuths;
      const double dx = std::cos(az), dy = std::sin(az);
      // The ray up to the image border.
      double r_max = 1e9;
      if (dx > 1e-9) r_max = std::min(r_max, (f.cols - 1 - cu) / dx);
      if (dx < -1e-9) r_max = std::min(r_max, -cu / dx);
      if (dy > 1e-9) r_max = std::min(r_max, (f.rows - 1 - cv) / dy);
      if (dy < -1e-9) r_max = std::min(r_max, -cv / dy);
      if (!(r_max > 8)) continue;
      const int n = static_cast<int>(r_max / kStepPx);
      s.resize(n + 1);
      for (int k = 0; k <= n; ++k) s[k] = sample(f, cu + k * kStepPx * dx, cv + k * kStepPx * dy);
      // Rim: the outermost bright sample, unless the ring reaches the image border here; the
      // local brightness is the mean 3..8 px inside it (indices 6..16 at 0.5 px).
      int k = n;
      while (k >= 0 && s[k] <= lit) --k;
      if (k >= 0 && k < n - 2) {
        const double level = (dark + mean_of(s, k - 16, k - 6)) / 2;
        const double r = crossing(s, k, +1, level);
        rim.push_back({cu + r * dx, cv + r * dy});
      }
      // Centre: the innermost bright sample, when the ray starts dark.
      if (s[0] <= lit) {
        k = 0;
        while (k <= n && s[k] <= lit) ++k;
        if (k <= n) {
          const double level = (dark + mean_of(s, k + 6, k + 16)) / 2;
          const double r = crossing(s, k, -1, level);
          centre.push_back({cu + r * dx, cv + r * dy});
        }
      }
    }
    const auto r = rim.size() >= static_cast<std::size_t>(need) ? robust_circle(rim) : std::nullopt;
    if (!r || r->points < need) {
      return "omni-mask: rim found on " +
             std::to_string(r ? r->points : static_cast<int>(rim.size())) + " of " +
             std::to_string(o.azimuths) + " rays, need " + std::to_string(need);
    }
    out.rim = *r;
    out.centre =
        centre.size() >= static_cast<std::size_t>(need) ? robust_circle(centre) : std::nullopt;
    if (out.centre && out.centre->points < need) out.centre.reset();
    cu = out.rim.cu;
    cv = out.rim.cv;
  }
  return out;
}

base::Result<Polygon, std::string> parse_polygon(const std::string& text) {
  const std::string bad =
      "--add-polygon '" + text + "': expected x1,y1,x2,y2,x3,y3[,...] (pixels, at least 3 points)";
  const auto numbers = vireo::text::parse_doubles(text);
  if (!numbers) return bad;
  const std::vector<double>& v = *numbers;
  if (v.size() < 6 || v.size() % 2) return bad;
  Polygon poly;
  for (std::size_t i = 0; i < v.size(); i += 2) poly.emplace_back(v[i], v[i + 1]);
  return poly;
}

cv::Mat make_mask(cv::Size size, const MirrorCircles& c, const std::vector<Polygon>& remove,
                  double margin_px) {
  cv::Mat mask(size, CV_8UC1);
  const double rim = c.rim.radius_px - margin_px;
  const double centre = c.centre ? c.centre->radius_px + margin_px : -1;
  for (int v = 0; v < size.height; ++v) {
    auto* row = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < size.width; ++u) {
      const bool in_rim = std::hypot(u - c.rim.cu, v - c.rim.cv) <= rim;
      const bool off_centre = !c.centre || std::hypot(u - c.centre->cu, v - c.centre->cv) >= centre;
      row[u] = in_rim && off_centre ? 255 : 0;
    }
  }
  // Polygons with 4 fractional bits, so that vertices keep their sub-pixel place.
  constexpr int kShift = 4;
  for (const Polygon& p : remove) {
    std::vector<cv::Point> pts;
    for (const cv::Point2d& q : p) {
      pts.emplace_back(static_cast<int>(std::lround(q.x * (1 << kShift))),
                       static_cast<int>(std::lround(q.y * (1 << kShift))));
    }
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(0), cv::LINE_8, kShift);
  }
  return mask;
}

}  // namespace vireo::calibrate
