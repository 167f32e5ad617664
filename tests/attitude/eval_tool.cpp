// vireo-attitude-eval: the attitude estimators on simulated `manual` flights against truth, per
// condition; the 30 s bar of issue 4 (roll/pitch RMSE <= 0.5 deg, yaw <= 1.0 deg, >= 95% valid).
//   vireo-attitude-eval [--seconds S] [--seed N] [--csv FILE] [--chart PNG] [--overlay PNG T_S]
//                       [--set KEY VALUE] [CONDITION...]
// Conditions: default clear cloudy lowsun hills strongroll recoloured.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attitude/conditions.h"
#include "attitude/flight.h"

using namespace vireo::attitude;

namespace {

// Estimate against truth over the flight: roll, pitch, yaw panels and an error panel (deg).
void chart(const test::Figures& f, const std::string& title, const std::string& path) {
  const int w = 1200, ph = 170, left = 70, right = 20, top = 40;
  cv::Mat img(top + 4 * (ph + 30), w, CV_8UC3, cv::Scalar::all(255));
  cv::putText(img, title, {left, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar::all(0), 1,
              cv::LINE_AA);
  const double t1 = f.records.empty() ? 1 : f.records.back().t_s;
  auto x_of = [&](double t) { return left + static_cast<int>((w - left - right) * t / t1); };
  struct Panel {
    const char* name;
    double lo, hi;
  };
  double ylo = 0, yhi = 0;
  for (const auto& r : f.records) {
    ylo = std::min(ylo, vireo::geometry::deg(r.true_yaw_rad));
    yhi = std::max(yhi, vireo::geometry::deg(r.true_yaw_rad));
  }
  const Panel panels[4] = {{"roll (deg)", -30, 30},
                           {"pitch (deg)", -20, 20},
                           {"yaw (deg, from first frame)", ylo - 20, yhi + 20},
                           {"error (deg): roll red, pitch green, yaw blue", -1, 1}};
  for (int p = 0; p < 4; ++p) {
    const int y0 = top + p * (ph + 30);
    const Panel& pn = panels[p];
    auto y_of = [&](double v) {
      return y0 + ph -
             static_cast<int>(ph * (std::clamp(v, pn.lo, pn.hi) - pn.lo) / (pn.hi - pn.lo));
    };
    cv::rectangle(img, {left, y0}, {w - right, y0 + ph}, cv::Scalar::all(160));
    cv::line(img, {left, y_of(0)}, {w - right, y_of(0)}, cv::Scalar::all(215));
    cv::putText(img, pn.name, {left + 6, y0 + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar::all(60), 1, cv::LINE_AA);
    for (double v : {pn.lo, pn.hi}) {
      char b[32];
      std::snprintf(b, sizeof b, "%.0f", v);
      cv::putText(img, b, {8, y_of(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar::all(60));
    }
    cv::Point prev_t, prev_e[3];
    bool have_e[3] = {};
    for (std::size_t i = 0; i < f.records.size(); ++i) {
      const auto& r = f.records[i];
      const int x = x_of(r.t_s);
      const double truth[3] = {r.true_roll_rad, r.true_pitch_rad, r.true_yaw_rad};
      const double est[3] = {r.skyline.roll_rad, r.skyline.pitch_rad, r.compass.yaw_rad};
      const bool ok[3] = {r.skyline.valid, r.skyline.valid, r.compass.valid};
      const cv::Scalar colours[3] = {{40, 40, 220}, {40, 160, 40}, {220, 80, 40}};
      if (p < 3) {
        const cv::Point pt(x, y_of(vireo::geometry::deg(truth[p])));
        if (i) cv::line(img, prev_t, pt, cv::Scalar::all(150), 4, cv::LINE_AA);
        prev_t = pt;
        if (ok[p])
          cv::circle(img, {x, y_of(vireo::geometry::deg(est[p]))}, 1, colours[0], -1, cv::LINE_AA);
      } else {
        for (int k = 0; k < 3; ++k) {
          if (!ok[k]) {
            have_e[k] = false;
            continue;
          }
          const double e = vireo::geometry::deg(vireo::geometry::wrap_pi(est[k] - truth[k]));
          const cv::Point pt(x, y_of(e));
          if (have_e[k]) cv::line(img, prev_e[k], pt, colours[k], 1, cv::LINE_AA);
          prev_e[k] = pt;
          have_e[k] = true;
        }
      }
    }
  }
  cv::putText(img,
              "grey: truth   red: estimate (valid frames)   x: 0.." +
                  std::to_string(static_cast<int>(t1 + 0.5)) + " s",
              {left, top + 4 * (ph + 30) - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar::all(60),
              1, cv::LINE_AA);
  cv::imwrite(path, img);
}

// A frame with the skyline overlay the ground station draws: ellipse and skyline points.
void overlay(const cv::Mat& frame, const SkylineEstimate& s, const std::string& path) {
  cv::Mat img = frame.clone();
  if (s.has_ellipse)
    cv::ellipse(
        img,
        cv::RotatedRect({static_cast<float>(s.ellipse_cx_px), static_cast<float>(s.ellipse_cy_px)},
                        {static_cast<float>(s.ellipse_a_px), static_cast<float>(s.ellipse_b_px)},
                        static_cast<float>(s.ellipse_angle_deg)),
        {0, 0, 255}, 1, cv::LINE_AA);
  for (const auto& p : s.skyline_px)
    cv::circle(img, {int(p.x() + 0.5f), int(p.y() + 0.5f)}, 2, {0, 255, 255}, -1);
  char b[128];
  std::snprintf(b, sizeof b, "roll %.2f pitch %.2f deg, %d points, residual %.3f deg",
                vireo::geometry::deg(s.roll_rad), vireo::geometry::deg(s.pitch_rad), s.points_used,
                vireo::geometry::deg(s.residual_rad));
  cv::putText(img, b, {8, 470}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(255), 1,
              cv::LINE_AA);
  cv::imwrite(path, img);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 30;
  std::string csv;
  CompassConfig cc;
  std::string dump;
  std::uint64_t seed = 1;
  std::string chart_path, overlay_path;
  double overlay_t = 0;
  cv::Mat overlay_frame;
  SkylineEstimate overlay_est;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--set" && i + 2 < argc) {
      const std::string k = argv[++i];
      const double v = std::atof(argv[++i]);
      if (k == "whitening")
        cc.whitening = v;
      else if (k == "kscore")
        cc.keyframe_score_ratio = v;
      else if (k == "kangle")
        cc.keyframe_angle_deg = v;
      else if (k == "emin")
        cc.panorama.min_elevation_deg = v;
      else if (k == "emax")
        cc.panorama.max_elevation_deg = v;
      else if (k == "height")
        cc.panorama.height = static_cast<int>(v);
      else if (k == "width")
        cc.panorama.width = static_cast<int>(v);
      else if (k == "minscore")
        cc.min_score = v;
      else if (k == "hp")
        cc.highpass_sigma_cols = v;
      else
        return std::fprintf(stderr, "unknown key %s\n", k.c_str()), 2;
    } else if (a == "--chart" && i + 1 < argc) {
      chart_path = argv[++i];
    } else if (a == "--overlay" && i + 1 < argc) {
      overlay_path = argv[++i];
      overlay_t = std::atof(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--dump" && i + 1 < argc) {
      dump = argv[++i];
    } else if (a == "--help") {
      std::printf(
          "usage: vireo-attitude-eval [--seconds S] [--seed N] [--csv FILE] [--set KEY VALUE] "
          "[CONDITION...]\n");
      return 0;
    } else {
      names.push_back(a);
    }
  }
  if (names.empty()) names = {"default"};
  bool pass = true;
  for (const auto& n : names) {
    auto c = test::condition(n);
    if (!c) {
      std::fprintf(stderr, "unknown condition '%s'\n", n.c_str());
      return 2;
    }
    c->duration_s = seconds;
    c->seed = seed;
    if (!overlay_path.empty()) {
      c->observe = [&](const cv::Mat& img, const test::FrameRecord& r, const VisualCompass&) {
        if (overlay_frame.empty() && r.t_s >= overlay_t) {
          overlay_frame = img.clone();
          overlay_est = r.skyline;
        }
      };
    }
    if (!dump.empty()) {
      int k = 0;
      c->observe = [&dump, &k](const cv::Mat& img, const test::FrameRecord&,
                               const VisualCompass& vc) {
        if (k++ % 15) return;
        cv::imwrite(dump + "/frame" + std::to_string(k / 15) + ".png", img);
        cv::Mat p;
        cv::normalize(vc.panorama(), p, 0, 255, cv::NORM_MINMAX, CV_8U);
        cv::resize(p, p, {}, 2, 4, cv::INTER_NEAREST);
        cv::imwrite(dump + "/pano" + std::to_string(k / 15) + ".png", p);
      };
    }
    const test::Figures f = test::run_flight(*c, VIREO_SCENARIO_DIR, {}, cc);
    std::printf("%s\n", test::summary(*c, f).c_str());
    // The unlevelled compass is there to show why levelling matters, not for the bar.
    if (c->level_compass)
      pass = pass && f.roll_rmse_deg <= 0.5 && f.pitch_rmse_deg <= 0.5 && f.yaw_rmse_deg <= 1.0 &&
             f.skyline_valid >= 0.95 * f.frames && f.compass_valid >= 0.95 * f.frames;
    if (!chart_path.empty())
      chart(f, "vireo attitude, manual flight, condition '" + n + "': estimate vs truth",
            names.size() > 1 ? n + "-" + chart_path : chart_path);
    if (!overlay_frame.empty()) overlay(overlay_frame, overlay_est, overlay_path);
    if (!csv.empty()) {
      std::ofstream out(names.size() > 1 ? csv + "." + n : csv);
      out << "t_s,true_roll_rad,true_pitch_rad,true_yaw_rad,roll_rad,pitch_rad,sky_valid,points,"
             "residual_rad,yaw_rad,compass_valid,score\n";
      for (const auto& r : f.records) {
        out << r.t_s << ',' << r.true_roll_rad << ',' << r.true_pitch_rad << ',' << r.true_yaw_rad
            << ',' << r.skyline.roll_rad << ',' << r.skyline.pitch_rad << ',' << r.skyline.valid
            << ',' << r.skyline.points_used << ',' << r.skyline.residual_rad << ','
            << r.compass.yaw_rad << ',' << r.compass.valid << ',' << r.compass.score << '\n';
      }
    }
  }
  std::printf("bar (RMSE roll/pitch <= 0.5 deg, yaw <= 1.0 deg, >= 95%% valid): %s\n",
              pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
