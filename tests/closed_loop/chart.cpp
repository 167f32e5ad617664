#include "closed_loop/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include <opencv2/imgproc.hpp>

#include "geometry/frames.h"

namespace vireo::closed_loop {
namespace {

const cv::Scalar kBlue(200, 90, 30), kRed(40, 40, 210), kGreen(60, 150, 40), kGrey(150, 150, 150);

struct Panel {
  cv::Mat img;
  double t0, t1, y0, y1;
  int left = 70, right = 20, top = 24, bottom = 26;
  cv::Point at(double t, double y) const {
    const double x = left + (t - t0) / (t1 - t0) * (img.cols - left - right);
    const double yy = top + (y1 - std::clamp(y, y0, y1)) / (y1 - y0) * (img.rows - top - bottom);
    return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(yy))};
  }
};

void text(cv::Mat& img, const std::string& s, cv::Point p, const cv::Scalar& c,
          double scale = 0.45) {
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void axes(Panel& p, const std::string& title, double tick_y) {
  const cv::Scalar black(0, 0, 0);
  for (double y = std::ceil(p.y0 / tick_y) * tick_y; y <= p.y1 + 1e-9; y += tick_y) {
    cv::line(p.img, p.at(p.t0, y), p.at(p.t1, y),
             std::abs(y) < 1e-9 ? kGrey : cv::Scalar(225, 225, 225));
    text(p.img, num(y), p.at(p.t0, y) + cv::Point(-60, 4), black, 0.4);
  }
  const double step = p.t1 - p.t0 > 100 ? 20 : p.t1 - p.t0 > 30 ? 10 : 2;
  for (double t = 0; t <= p.t1 + 1e-9; t += step) {
    text(p.img, num(t), p.at(t, p.y0) + cv::Point(-6, 16), black, 0.4);
  }
  cv::rectangle(p.img, p.at(p.t0, p.y1), p.at(p.t1, p.y0), black);
  text(p.img, title, {p.left, 16}, black, 0.5);
}

void series(Panel& p, const std::vector<FrameRecord>& f,
            const std::function<std::optional<double>(const FrameRecord&)>& y,
            const cv::Scalar& c) {
  std::optional<cv::Point> last;
  for (const FrameRecord& r : f) {
    const auto v = y(r);
    if (!v || !std::isfinite(*v)) {
      last.reset();
      continue;
    }
    const cv::Point q = p.at(r.t_s, *v);
    if (last) cv::line(p.img, *last, q, c, 1, cv::LINE_AA);
    last = q;
  }
}

// Shades the frames where `on` holds, from the panel's top.
void shade(Panel& p, const std::vector<FrameRecord>& f,
           const std::function<bool(const FrameRecord&)>& on, const cv::Scalar& c, int height) {
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    if (!on(f[i])) continue;
    const cv::Point a = p.at(f[i].t_s, p.y1), b = p.at(f[i + 1].t_s, p.y1);
    cv::rectangle(p.img, a, {std::max(b.x, a.x + 1), a.y + height}, c, cv::FILLED);
  }
}

}  // namespace

cv::Mat chart(const RunResult& r, int width_px, int panel_height_px) {
  const double t1 = r.frames.empty() ? 1 : r.frames.back().t_s;
  cv::Mat out(3 * panel_height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  auto panel = [&](int k, double y0, double y1) {
    return Panel{out.rowRange(k * panel_height_px, (k + 1) * panel_height_px), 0, t1, y0, y1};
  };
  const auto& f = r.frames;
  auto held = [](const FrameRecord& x) { return x.selected; };
  double emax = 60;
  for (const FrameRecord& x : f) {
    if (x.selected && x.truth_valid)
      emax = std::max({emax, std::abs(x.err_u_px), std::abs(x.err_v_px)});
  }
  emax = std::min(320.0, std::ceil(emax / 20) * 20);

  Panel e = panel(0, -emax, emax);
  shade(
      e, f,
      [](const FrameRecord& x) { return x.selected && x.state != tracking::TrackState::tracking; },
      cv::Scalar(200, 200, 255), panel_height_px - e.top - e.bottom);
  axes(e, r.scenario + ": true pixel error (px): u blue, v red; +-60 px grey; not tracking shaded",
       emax > 150 ? 50 : 20);
  cv::line(e.img, e.at(0, 60), e.at(t1, 60), kGrey);
  cv::line(e.img, e.at(0, -60), e.at(t1, -60), kGrey);
  series(
      e, f,
      [&](const FrameRecord& x) {
        return held(x) && x.truth_valid ? std::optional(x.err_u_px) : std::nullopt;
      },
      kBlue);
  series(
      e, f,
      [&](const FrameRecord& x) {
        return held(x) && x.truth_valid ? std::optional(x.err_v_px) : std::nullopt;
      },
      kRed);

  double cmax = 2;
  for (const FrameRecord& x : f)
    cmax = std::max({cmax, std::abs(x.tick.pan_move_cnt), std::abs(x.tick.tilt_move_cnt)});
  cmax = std::ceil(cmax);
  Panel c = panel(1, -cmax, cmax);
  axes(c, "platform controllers (count/frame): pan blue, tilt red", cmax > 10 ? 5 : 1);
  series(
      c, f,
      [&](const FrameRecord& x) {
        return held(x) ? std::optional(x.tick.pan_move_cnt) : std::nullopt;
      },
      kBlue);
  series(
      c, f,
      [&](const FrameRecord& x) {
        return held(x) ? std::optional(x.tick.tilt_move_cnt) : std::nullopt;
      },
      kRed);

  Panel h = panel(2, -0.5, 0.5);
  shade(
      h, f, [](const FrameRecord& x) { return x.tick.heading_engaged; }, cv::Scalar(210, 240, 210),
      8);
  axes(h, "heading controller (rad, green; band on top: engaged); pan angle / pi (grey)", 0.25);
  series(
      h, f, [](const FrameRecord& x) { return std::optional(x.pan_rad / geometry::kPi); }, kGrey);
  series(
      h, f,
      [&](const FrameRecord& x) {
        return held(x) ? std::optional(x.tick.heading_change_rad) : std::nullopt;
      },
      kGreen);
  text(out, "time (s)", {width_px / 2, out.rows - 4}, cv::Scalar(0, 0, 0), 0.4);
  return out;
}

}  // namespace vireo::closed_loop
