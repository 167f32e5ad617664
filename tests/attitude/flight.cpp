#include "attitude/flight.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/sources.h"
#include "sim/source.h"

namespace vireo::attitude::test {

Figures run_flight(const Condition& c, const std::string& scenario_dir, const SkylineConfig& sky,
                   const CompassConfig& compass_cfg) {
  Figures fig;
  auto s = sim::load_scenario("manual", scenario_dir);
  if (!s.ok()) {
    fig.reasons.push_back("scenario: " + s.error());
    return fig;
  }
  for (auto& cam : s->cameras) {
    cam.enabled = cam.name == "cam_omni";
    if (cam.enabled) {
      cam.rate_hz = c.rate_hz;
      cam.omni_opencv_convention = c.opencv_convention;
    }
  }
  if (c.cloud_cover >= 0) s->world.cloud_cover = c.cloud_cover;
  if (c.sun_elevation_deg > -900) s->world.sun_elevation_rad = geometry::rad(c.sun_elevation_deg);
  if (c.hills_deg >= 0) s->world.hills_max_elevation_rad = geometry::rad(c.hills_deg);
  if (c.roll_amplitude_deg >= 0) s->manual.roll_amplitude_rad = geometry::rad(c.roll_amplitude_deg);
  if (c.recovery_s >= 0) s->manual.recovery_s = c.recovery_s;
  sim::SimulatorOptions o;
  o.seed = c.seed;
  o.duration_s = c.duration_s;
  sim::SimulatorSource src(*s, o);
  const sensor::CameraInfo& info = src.cameras().at(0);
  const camera::OmniCamera cam = info.omni();
  const SkylineAttitude skyline(cam, info.body_T_sensor, info.mask, sky);
  CompassConfig cc = compass_cfg;
  cc.level = c.level_compass;
  VisualCompass compass(cam, info.body_T_sensor, info.mask, cc);

  double yaw0 = 0, prev_true_yaw = 0, ymin = 0, ymax = 0;
  bool first = true;
  double se_r = 0, se_p = 0, se_y = 0, b_r = 0, b_p = 0, b_y = 0;
  cv::Mat img;
  while (auto e = src.next()) {
    const auto* f = std::get_if<sensor::Frame>(&*e);
    if (!f) continue;
    const sensor::StateSample truth = src.simulator().truth_at(f->stamp_ns);
    const geometry::EulerZyx te =
        geometry::euler_from_rotation(truth.world_q_body.toRotationMatrix());
    FrameRecord r;
    r.t_s = f->stamp_ns * 1e-9;
    r.true_roll_rad = te.roll_rad;
    r.true_pitch_rad = te.pitch_rad;
    if (first) yaw0 = prev_true_yaw = te.yaw_rad;
    prev_true_yaw = geometry::unwrap_near(te.yaw_rad, prev_true_yaw);
    r.true_yaw_rad = prev_true_yaw - yaw0;
    first = false;
    img = f->image;
    if (c.transform) {
      img = f->image.clone();
      c.transform(img);
    }
    r.skyline = skyline.estimate(img);
    std::optional<geometry::EulerZyx> rp;
    if (r.skyline.valid) rp = geometry::EulerZyx{r.skyline.roll_rad, r.skyline.pitch_rad, 0};
    r.compass = compass.update(img, rp);
    ++fig.frames;
    fig.true_roll_max_deg = std::max(fig.true_roll_max_deg, std::abs(geometry::deg(te.roll_rad)));
    ymin = std::min(ymin, r.true_yaw_rad);
    ymax = std::max(ymax, r.true_yaw_rad);
    fig.true_yaw_span_deg = geometry::deg(ymax - ymin);
    fig.true_pitch_max_deg =
        std::max(fig.true_pitch_max_deg, std::abs(geometry::deg(te.pitch_rad)));
    auto note = [&fig](const std::string& why) {
      if (fig.reasons.size() < 6 &&
          std::find(fig.reasons.begin(), fig.reasons.end(), why) == fig.reasons.end())
        fig.reasons.push_back(why);
    };
    if (r.skyline.valid) {
      ++fig.skyline_valid;
      const double er = geometry::deg(geometry::wrap_pi(r.skyline.roll_rad - te.roll_rad));
      const double ep = geometry::deg(r.skyline.pitch_rad - te.pitch_rad);
      se_r += er * er;
      se_p += ep * ep;
      b_r += er;
      b_p += ep;
      fig.roll_max_deg = std::max(fig.roll_max_deg, std::abs(er));
      fig.pitch_max_deg = std::max(fig.pitch_max_deg, std::abs(ep));
    } else {
      note(r.skyline.reason);
    }
    if (r.compass.valid) {
      ++fig.compass_valid;
      const double ey = geometry::deg(geometry::wrap_pi(r.compass.yaw_rad - r.true_yaw_rad));
      se_y += ey * ey;
      b_y += ey;
      fig.yaw_max_deg = std::max(fig.yaw_max_deg, std::abs(ey));
    } else {
      note(r.compass.reason);
    }
    fig.keyframe_switches = r.compass.keyframe_switches;
    if (c.observe) c.observe(img, r, compass);
    fig.records.push_back(std::move(r));
  }
  const int ns = std::max(1, fig.skyline_valid), nc = std::max(1, fig.compass_valid);
  fig.roll_rmse_deg = std::sqrt(se_r / ns);
  fig.pitch_rmse_deg = std::sqrt(se_p / ns);
  fig.yaw_rmse_deg = std::sqrt(se_y / nc);
  fig.roll_bias_deg = b_r / ns;
  fig.pitch_bias_deg = b_p / ns;
  fig.yaw_bias_deg = b_y / nc;
  return fig;
}

std::string summary(const Condition& c, const Figures& f) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%-12s %3d frames | roll/pitch valid %5.1f%% RMSE %.3f/%.3f deg (max %.2f/%.2f, "
                "bias %+.3f/%+.3f) | yaw valid %5.1f%% RMSE %.3f deg (max %.2f) keyframes %d | "
                "flight |roll| <= %.1f |pitch| <= %.1f yaw span %.0f",
                c.name.c_str(), f.frames, 100.0 * f.skyline_valid / std::max(1, f.frames),
                f.roll_rmse_deg, f.pitch_rmse_deg, f.roll_max_deg, f.pitch_max_deg, f.roll_bias_deg,
                f.pitch_bias_deg, 100.0 * f.compass_valid / std::max(1, f.frames), f.yaw_rmse_deg,
                f.yaw_max_deg, f.keyframe_switches, f.true_roll_max_deg, f.true_pitch_max_deg,
                f.true_yaw_span_deg);
  std::string s = buf;
  for (const auto& r : f.reasons) s += "\n    invalid: " + r;
  return s;
}

}  // namespace vireo::attitude::test
