#include "stereo/match.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vireo::stereo {

namespace {

/// Indices of the features sorted by row, and where each row starts (rows + 1 entries).
void bucket_rows(const Features& f, int rows, std::vector<int>& by_row, std::vector<int>& start) {
  auto row = [&](std::size_t i) { return std::clamp(cvRound(f.px[i].y), 0, rows - 1); };
  start.assign(rows + 1, 0);
  for (std::size_t i = 0; i < f.size(); ++i) ++start[row(i) + 1];
  for (int r = 0; r < rows; ++r) start[r + 1] += start[r];
  by_row.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) by_row[start[row(i)]++] = static_cast<int>(i);
  // The cursors advanced each row's start to the next row's: shift them back.
  for (int r = rows; r > 0; --r) start[r] = start[r - 1];
  start[0] = 0;
}

/// Best partner of each feature of `a` among the features of `b` in the band, by ZNCC;
/// sign = +1 when a is the left image (disparity = u_a - u_b), -1 when a is the right one.
void best_partners(const Features& a, const Features& b, const std::vector<int>& b_by_row,
                   const std::vector<int>& b_start, int rows, const MatchConfig& c, int sign,
                   std::vector<int>& best) {
  const int n = patch_size(a.radius);
  best.assign(a.size(), -1);
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a.valid[i]) continue;
    const int v = cvRound(a.px[i].y);
    const int r0 = std::max(0, v - c.band_rows), r1 = std::min(rows - 1, v + c.band_rows);
    float best_s = c.min_zncc;
    for (int k = b_start[r0]; k < b_start[r1 + 1]; ++k) {
      const int j = b_by_row[k];
      if (!b.valid[j]) continue;
      const double d = sign * (a.px[i].x - b.px[j].x);
      if (d < c.min_disparity_px - 1 || d > c.max_disparity_px + 1) continue;
      const float s = zncc(a.patch(i), b.patch(j), n);
      if (s > best_s) {
        best_s = s;
        best[i] = j;
      }
    }
  }
}

}  // namespace

std::optional<double> refine_disparity(const cv::Mat& L, const cv::Mat& R, int u, int v, int vr,
                                       double d0, int r, int iterations) {
  const int side = 2 * r + 1, n = side * side;
  if (u - r < 0 || u + r >= L.cols || v - r < 0 || v + r >= L.rows || vr - r < 0 ||
      vr + r >= R.rows)
    return std::nullopt;
  float lp[41 * 41], rs[41 * 41], gs[41 * 41];
  if (side > 41) return std::nullopt;
  float lm = 0;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      lm += lp[y * side + x] = L.at<unsigned char>(v - r + y, u - r + x);
  lm /= n;
  float lss = 0;
  for (int i = 0; i < n; ++i) {
    lp[i] -= lm;
    lss += lp[i] * lp[i];
  }
  if (lss <= 0) return std::nullopt;
  const float ln = 1.0f / std::sqrt(lss);
  for (int i = 0; i < n; ++i) lp[i] *= ln;
  double d = d0;
  for (int it = 0; it < iterations; ++it) {
    // Right samples at u + x - d: integer base and fraction are the same for the whole patch.
    const double pos = u - r - d;
    const int base = static_cast<int>(std::floor(pos));
    const float f = static_cast<float>(pos - base);
    if (base - 1 < 0 || base + side + 1 >= R.cols) return std::nullopt;
    float rm = 0, gm = 0;
    for (int y = 0; y < side; ++y) {
      const unsigned char* row = R.ptr<unsigned char>(vr - r + y);
      for (int x = 0; x < side; ++x) {
        const int k = base + x;
        auto at = [&](int i) { return (1 - f) * row[i] + f * row[i + 1]; };
        rs[y * side + x] = at(k);
        gs[y * side + x] = 0.5f * (at(k + 1) - at(k - 1));
        rm += rs[y * side + x];
        gm += gs[y * side + x];
      }
    }
    rm /= n;
    gm /= n;
    float rss = 0;
    for (int i = 0; i < n; ++i) {
      rs[i] -= rm;
      rss += rs[i] * rs[i];
    }
    if (rss <= 0) return std::nullopt;
    const float rn = 1.0f / std::sqrt(rss);
    // Residual e = lp - rs rn; d(rs)/d(d) = -g (the sample moves left as d grows).
    double jtj = 0, jte = 0;
    for (int i = 0; i < n; ++i) {
      const double j = -(gs[i] - gm) * rn;
      jtj += j * j;
      jte += j * (lp[i] - rs[i] * rn);
    }
    if (!(jtj > 0)) return std::nullopt;
    const double step = jte / jtj;
    d += step;
    if (std::abs(d - d0) > 1.0) return std::nullopt;
    if (std::abs(step) < 1e-3) break;
  }
  return d;
}

void match_stereo(const Features& left, const Features& right, const cv::Mat& left_grey,
                  const cv::Mat& right_grey, const MatchConfig& c, float min_sigma, MatchScratch& s,
                  std::vector<StereoMatch>& out) {
  out.clear();
  const int rows = right_grey.rows;
  if (rows <= 0 || left.size() == 0 || right.size() == 0) return;
  bucket_rows(right, rows, s.right_by_row, s.row_start);
  bucket_rows(left, rows, s.left_by_row, s.left_row_start);
  best_partners(left, right, s.right_by_row, s.row_start, rows, c, +1, s.best_right);
  best_partners(right, left, s.left_by_row, s.left_row_start, rows, c, -1, s.best_left);

  const int r = left.radius;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const int j = s.best_right[i];
    if (j < 0 || s.best_left[j] != static_cast<int>(i)) continue;  // the double check
    const int ul = cvRound(left.px[i].x), vl = cvRound(left.px[i].y);
    const int d0 = ul - cvRound(right.px[j].x);
    // Dense ZNCC around the corner match: the right corner may sit a pixel off the true point.
    float best = -2;
    int best_d = 0, best_dv = 0;
    for (int dv = -c.band_rows; dv <= c.band_rows; ++dv) {
      for (int d = d0 - c.refine_radius_px; d <= d0 + c.refine_radius_px; ++d) {
        const auto z = zncc_at(left.patch(i), right_grey, ul - d, vl + dv, r, min_sigma);
        if (z && *z > best) {
          best = *z;
          best_d = d;
          best_dv = dv;
        }
      }
    }
    if (best < c.min_zncc) continue;
    if (c.unique_margin >= 0) {
      bool unique = true;
      const int d_lo = static_cast<int>(std::ceil(c.min_disparity_px));
      const int d_hi = static_cast<int>(std::floor(c.max_disparity_px));
      for (int d = d_lo; d <= d_hi && unique; ++d) {
        if (std::abs(d - best_d) <= 2) continue;
        const auto z = zncc_at(left.patch(i), right_grey, ul - d, vl + best_dv, r, min_sigma);
        unique = !z || *z < best - c.unique_margin;
      }
      if (!unique) continue;
    }
    const auto zl = zncc_at(left.patch(i), right_grey, ul - best_d + 1, vl + best_dv, r, min_sigma);
    const auto zr = zncc_at(left.patch(i), right_grey, ul - best_d - 1, vl + best_dv, r, min_sigma);
    if (!zl || !zr) continue;
    // zl is the sample at disparity best_d - 1, zr at best_d + 1.
    const auto off = parabola_peak(*zl, best, *zr);
    if (!off) continue;
    double d = best_d + *off;
    if (c.gradient_iterations > 0) {
      const auto g = refine_disparity(left_grey, right_grey, ul, vl, vl + best_dv, d, r,
                                      c.gradient_iterations);
      if (!g) continue;
      d = *g;
    }
    if (d < c.min_disparity_px || d > c.max_disparity_px) continue;
    out.push_back({static_cast<int>(i), j, left.px[i].x, left.px[i].y, d, best});
  }
}

}  // namespace vireo::stereo
