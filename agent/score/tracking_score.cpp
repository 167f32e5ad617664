#include "score/tracking_score.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "score/table.h"
#include "text/number.h"

namespace vireo::score {

base::Result<std::vector<BenchmarkBox>, std::string> read_boxes(const std::string& path) {
  std::ifstream in(path);
  if (!in) return path + ": cannot read";
  std::vector<BenchmarkBox> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    for (char& c : line) {
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    }
    if (line.find_first_not_of(' ') == std::string::npos) continue;
    std::istringstream fields(line);
    std::string word[4], extra;
    if (!(fields >> word[0] >> word[1] >> word[2] >> word[3]) || (fields >> extra)) {
      return path + ":" + std::to_string(number) + ": needs 4 numbers x,y,w,h";
    }
    double v[4];
    bool absent = false;
    for (int k = 0; k < 4; ++k) {
      // UAV123 marks a frame without the target by NaN,NaN,NaN,NaN.
      auto x = text::parse_double(word[k], text::NanPolicy::allow_nan);
      if (!x) return path + ":" + std::to_string(number) + ": " + x.error();
      v[k] = *x;
      absent = absent || std::isnan(v[k]);
    }
    if (!absent && (!std::isfinite(v[0] + v[1] + v[2] + v[3]) || v[2] <= 0 || v[3] <= 0)) {
      return path + ":" + std::to_string(number) + ": box " + word[2] + "x" + word[3] +
             " has no area";
    }
    out.push_back({v[0] - 1, v[1] - 1, v[2], v[3], !absent});
  }
  if (out.empty()) return path + ": no boxes";
  return out;
}

base::Result<std::vector<TrackedRow>, std::string> read_tracking_csv(const std::string& path) {
  auto t = read_table(path, {"timestamp_ns", "u_px", "v_px", "valid"});
  if (!t) return t.error();
  const Columns c(*t);
  const bool boxes = c.has("box_w_px") && c.has("box_h_px");
  std::vector<TrackedRow> out;
  for (std::size_t r = 0; r < t->rows.size(); ++r) {
    TrackedRow row;
    auto stamp = c.stamp_ns(r, "timestamp_ns");
    if (!stamp) return stamp.error();
    auto u = c.number(r, "u_px");
    auto v = c.number(r, "v_px");
    auto valid = c.number(r, "valid");
    for (const auto* x : {&u, &v, &valid}) {
      if (!*x) return x->error();
    }
    row.stamp_ns = *stamp;
    row.valid = *valid == 1;
    row.u_px = *u;
    row.v_px = *v;
    row.box_w_px = row.box_h_px = std::nan("");
    if (boxes) {
      auto w = c.number(r, "box_w_px");
      auto h = c.number(r, "box_h_px");
      if (!w) return w.error();
      if (!h) return h.error();
      row.box_w_px = *w;
      row.box_h_px = *h;
    }
    out.push_back(row);
  }
  return out;
}

namespace {

double iou(const BenchmarkBox& b, const TrackedRow& r) {
  // Continuous boxes: a pixel box x .. x + w - 1 covers [x - 0.5, x + w - 0.5).
  const double ax0 = r.u_px - r.box_w_px / 2, ax1 = r.u_px + r.box_w_px / 2;
  const double ay0 = r.v_px - r.box_h_px / 2, ay1 = r.v_px + r.box_h_px / 2;
  const double bx0 = b.x_px - 0.5, bx1 = bx0 + b.width_px;
  const double by0 = b.y_px - 0.5, by1 = by0 + b.height_px;
  const double iw = std::max(0.0, std::min(ax1, bx1) - std::max(ax0, bx0));
  const double ih = std::max(0.0, std::min(ay1, by1) - std::max(ay0, by0));
  const double inter = iw * ih;
  const double uni = r.box_w_px * r.box_h_px + b.width_px * b.height_px - inter;
  return uni > 0 ? inter / uni : 0;
}

}  // namespace

TrackingScore score_tracking(const std::vector<std::int64_t>& stamps,
                             const std::vector<BenchmarkBox>& boxes,
                             const std::vector<TrackedRow>& rows, double precision_px) {
  assert(stamps.size() == boxes.size());
  std::unordered_map<std::int64_t, const TrackedRow*> by_stamp;
  for (const TrackedRow& r : rows) by_stamp[r.stamp_ns] = &r;
  constexpr int kThresholds = 21;  // 0, 0.05, ..., 1
  int success[kThresholds] = {};
  int within = 0, tracked = 0;
  bool sizes = true;
  double error_sum = 0;
  TrackingScore s;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const BenchmarkBox& b = boxes[k];
    if (!b.present) continue;
    ++s.frames;
    const auto it = by_stamp.find(stamps[k]);
    if (it == by_stamp.end()) ++s.missing_rows;
    const TrackedRow* r = it == by_stamp.end() ? nullptr : it->second;
    if (r == nullptr || !r->valid || !std::isfinite(r->u_px) || !std::isfinite(r->v_px)) {
      ++s.lost;
      continue;
    }
    ++tracked;
    const double e = std::hypot(r->u_px - (b.x_px + (b.width_px - 1) / 2),
                                r->v_px - (b.y_px + (b.height_px - 1) / 2));
    error_sum += e;
    if (e <= precision_px) ++within;
    if (!std::isfinite(r->box_w_px) || !std::isfinite(r->box_h_px)) {
      sizes = false;
      continue;
    }
    const double o = iou(b, *r);
    for (int t = 0; t < kThresholds; ++t) {
      if (o > t / 20.0) ++success[t];
    }
  }
  if (s.frames == 0) return s;
  s.precision_20 = static_cast<double>(within) / s.frames;
  s.mean_centre_error_px = tracked ? error_sum / tracked : std::nan("");
  double auc = 0;
  for (int t = 0; t < kThresholds; ++t) auc += static_cast<double>(success[t]) / s.frames;
  s.success_auc = sizes ? auc / kThresholds : std::nan("");
  return s;
}

}  // namespace vireo::score
